# A campaign's completion rate per controller (and mode): a bar per group with its 95 % Wilson
# interval as an error bar, completed / runs above it.
# Variables: plots, out, figtitle, datafile (CSV: x,kind,controller,mode,runs,completed,rate,
#            wilson_low,wilson_high; rates as fractions), ticks (the x tics: "label" x, ...),
#            kinds (the controllers present, as 1 ASMC, 2 SMC, 3 CTC-PD), names, xmax,
#            ticklines (lines of a tick label).
load plots.'/common.gp'
set xrange [0.3 : xmax + 0.7]
set yrange [0 : 115]
set ytics 0, 20, 100
set ylabel "completed runs [%]"
eval "set xtics noenhanced (" . ticks . ")"
set grid noxtics ytics
set bmargin ticklines + 2
set style fill solid 0.45 border -1
set boxwidth 0.6 absolute
plot for [k in kinds] datafile using "x":(column("kind") == k + 0 ? 100 * column("rate") : NaN) \
       with boxes lt (k + 0) title word(names, k + 0), \
     datafile using "x":(100 * column("rate")):(100 * column("wilson_low")) \
                    :(100 * column("wilson_high")) \
       with yerrorbars lc rgb "#222222" lw 1.5 pt 7 ps 0.6 title "95 % Wilson interval", \
     datafile using "x":(100 * column("wilson_high") + 5) \
                    :(sprintf("%d / %d", column("completed"), column("runs"))) with labels notitle
load plots.'/finish.gp'

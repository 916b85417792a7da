# Box plots of one indicator over a campaign's completed runs, per controller (and mode): box
# from the first to the third quartile, a line at the median, whiskers at p5 and p95 (type-7
# quantiles, as summary.json), points at the smallest and largest value.
# Variables: plots, out, figtitle, datafile (CSV: x,kind,controller,mode,n,min,p5,q1,median,q3,
#            p95,max), ticks (the x tics: "label" x, ...), kinds (the controllers present, as
#            1 ASMC, 2 SMC, 3 CTC-PD), names, xmax, ticklines (lines of a tick label),
#            ylabeltext, empty (1: no completed run), ylo, yhi (the y range), edgelabels (the
#            gnuplot commands that write a min or max beyond it at the edge).
load plots.'/common.gp'
set xrange [0.3 : xmax + 0.7]
set ylabel ylabeltext
eval "set xtics noenhanced (" . ticks . ")"
set grid noxtics ytics
set bmargin ticklines + 2
set boxwidth 0.5 absolute
set style fill solid 0.3 border -1
set yrange [ylo : yhi]
inside(v) = v >= ylo && v <= yhi ? v : NaN
eval edgelabels
if (empty) {
  set label 1 "no completed run" at graph 0.5, 0.5 center
  plot 2 notitle
} else {
  plot for [k in kinds] datafile \
         using "x":(column("kind") == k + 0 ? column("q1") : NaN):"p5":"p95":"q3" \
         with candlesticks whiskerbars 0.5 lt (k + 0) lw 1.5 title word(names, k + 0), \
       datafile using "x":"median":"median":"median":"median" \
         with candlesticks lc rgb "#111111" lw 2.5 title "median", \
       datafile using "x":(inside(column("min"))) with points lc rgb "#444444" pt 1 ps 1.3 \
         title "min and max", \
       datafile using "x":(inside(column("max"))) with points lc rgb "#444444" pt 1 ps 1.3 notitle
}
load plots.'/finish.gp'

# Thrusts of one group of thrusters against time (paper Figures 5c, 6c–d, 8c–d, 10c–d).
# Variables: plots, out, figtitle, datafile, thrusters (names separated by spaces; the CSV columns
# are tau_<name>), group (e.g. "horizontal").
load plots.'/common.gp'
columns = "t"
do for [name in thrusters] { columns = columns." tau_".name }
load plots.'/columns.gp'
set xlabel "t [s]"
set ylabel "thrust (".group." thrusters) [N]"
plot for [i=1:words(thrusters)] $data using 1:i+1 \
       with lines lt i lw (3.4 - 0.4 * i) title "τ_{".word(thrusters,i)."}"
load plots.'/finish.gp'

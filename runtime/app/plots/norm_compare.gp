# The Euclidean norm of a group of columns (‖τ‖ over the thrusts, ‖σ‖ over the six sliding
# variables) against time, for several runs overlaid (paper Figures 14 and 15).
# Variables: plots, out, figtitle, n, file1..file<n>, title1..title<n>,
#            normcols (CSV column names separated by spaces), ylabeltext, logy (1: log y axis).
load plots.'/common.gp'
columns = "t ".normcols
waypoints = ""
load plots.'/runs.gp'
set xlabel "t [s]"
set ylabel ylabeltext
if (logy) {
  set logscale y
  set format y "10^{%L}"
}
l2norm(dummy) = sqrt(sum [j=2:words(columns)] column(j)**2)
positive(a) = a > 0 ? a : NaN
plot for [i=1:n] sprintf('$run%d', i) using 1:(logy ? positive(l2norm(0)) : l2norm(0)) \
       with lines lt i lw (3.0 - 0.5 * i) title value(sprintf("title%d", i))
load plots.'/finish.gp'

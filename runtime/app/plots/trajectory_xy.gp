# Horizontal-plane trajectories of one or more runs, seen from above as a map: north (x) up,
# east (y) to the right, on equal scales (a square box around everything drawn; paper Figure 9).
# A circle marks where each run starts, a cross where it ends.
# Variables: plots, out, figtitle, n, file1..file<n>, title1..title<n>,
#            waypoints (a CSV file with columns x,y,z,V, one waypoint a row, or "" for none),
#            radius (optional: the LOS sphere's radius R [m], drawn as a circle around each
#            waypoint, where the guidance switches to the next segment; 0 or unset: none).
load plots.'/common.gp'
columns = "x y"
load plots.'/runs.gp'
set xlabel "y (east) [m]"
set ylabel "x (north) [m]"
set format x "%.3g"
set format y "%.3g"
x_lo = 0; x_hi = 0; y_lo = 0; y_hi = 0
do for [i=1:n] {
  stats sprintf('$run%d', i) using (x_end = $1):(y_end = $2) nooutput
  x_lo = STATS_min_x < x_lo ? STATS_min_x : x_lo
  x_hi = STATS_max_x > x_hi ? STATS_max_x : x_hi
  y_lo = STATS_min_y < y_lo ? STATS_min_y : y_lo
  y_hi = STATS_max_y > y_hi ? STATS_max_y : y_hi
  set label 100 + i "" at y_end, x_end point lt i pt 2 ps 2.5 lw 2.5
}
if (strlen(waypoints) > 0) {
  stats $route using 1:2 nooutput
  x_lo = STATS_min_x < x_lo ? STATS_min_x : x_lo
  x_hi = STATS_max_x > x_hi ? STATS_max_x : x_hi
  y_lo = STATS_min_y < y_lo ? STATS_min_y : y_lo
  y_hi = STATS_max_y > y_hi ? STATS_max_y : y_hi
}
span = (x_hi - x_lo) > (y_hi - y_lo) ? (x_hi - x_lo) : (y_hi - y_lo)
span = span > 0 ? 1.1 * span : 1e-3
set yrange [(x_lo + x_hi - span) / 2 : (x_lo + x_hi + span) / 2]
set xrange [(y_lo + y_hi - span) / 2 : (y_lo + y_hi + span) / 2]
set size ratio 1
if (!exists("radius")) radius = 0
route = strlen(waypoints) > 0 ? \
  ", $route using 2:1 with linespoints lc rgb '#222222' lw 1 dt 2 pt 4 ps 1.5 title 'route (waypoints)'" : ""
if (strlen(waypoints) > 0 && radius > 0) {
  route = route . sprintf(", $route using 2:1:(%g) with circles lc rgb '#888888' dt 3 lw 1 title 'LOS sphere (R = %g m)'", radius, radius)
}
plot for [i=1:n] sprintf('$run%d', i) using 2:1 with lines lt i \
       title value(sprintf("title%d", i)), \
     for [i=1:n] sprintf('$run%d', i) using 2:1 every ::0::0 \
       with points lt i pt 6 ps 2 notitle, \
     NaN with points lc rgb "#222222" pt 6 ps 1.5 title "start", \
     NaN with points lc rgb "#222222" pt 2 ps 1.5 lw 2 title "end" @route
load plots.'/finish.gp'

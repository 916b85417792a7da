# 3-D trajectories of one or more runs, with the route's waypoints when there is one
# (paper Figures 7 and 13). NED world frame: z points down, so the z axis is drawn reversed
# (deeper is lower). A circle marks where each run starts, a cross where it ends; a dotted drop
# line joins each waypoint to the floor of the box, to read its depth.
# Variables: plots, out, figtitle, n, file1..file<n>, title1..title<n>,
#            waypoints (a CSV file with columns x,y,z,V, one waypoint a row, or "" for none).
load plots.'/common.gp'
columns = "x y z"
load plots.'/runs.gp'
set xlabel "x (north) [m]" offset 0,-0.5
set ylabel "y (east) [m]" offset 0,-0.5
set zlabel "z (down) [m]" rotate parallel offset -1.5,0
set format x "%.3g"
set format y "%.3g"
set format z "%.3g"
set xyplane 0
set view 62, 34
set key at screen 0.99, 0.93 right top vertical box opaque
# The depth range over every run and waypoint, drawn reversed.
z_lo = 0
z_hi = 0
do for [i=1:n] {
  stats sprintf('$run%d', i) using (x_end = $1, y_end = $2, z_end = $3) nooutput
  z_lo = STATS_min < z_lo ? STATS_min : z_lo
  z_hi = STATS_max > z_hi ? STATS_max : z_hi
  set label 100 + i "" at x_end, y_end, z_end point lt i pt 2 ps 2.5 lw 2.5
}
if (strlen(waypoints) > 0) {
  stats $route using 3 nooutput
  z_lo = STATS_min < z_lo ? STATS_min : z_lo
  z_hi = STATS_max > z_hi ? STATS_max : z_hi
}
z_pad = (z_hi - z_lo) > 0 ? 0.05 * (z_hi - z_lo) : 0.05
set zrange [z_hi + z_pad : z_lo - z_pad]  # reversed: deeper is lower
z_floor = z_hi + z_pad
route = strlen(waypoints) > 0 ? \
  ", $route using 1:2:3 with linespoints lc rgb '#222222' lw 1 dt 2 pt 4 ps 1.5 title 'route (waypoints)', $route using 1:2:3:(0):(0):(z_floor - $3) with vectors nohead lc rgb '#999999' lw 1 dt 3 notitle, $route using 1:2:3:(sprintf(' WP%d', $0 + 1)) with labels left offset 1,0.5 tc rgb '#222222' notitle" : ""
splot for [i=1:n] sprintf('$run%d', i) using 1:2:3 with lines lt i \
        title value(sprintf("title%d", i)), \
      for [i=1:n] sprintf('$run%d', i) using 1:2:3 every ::0::0 \
        with points lt i pt 6 ps 2 notitle, \
      NaN with points lc rgb "#222222" pt 6 ps 1.5 title "start", \
      NaN with points lc rgb "#222222" pt 2 ps 1.5 lw 2 title "end" @route
load plots.'/finish.gp'

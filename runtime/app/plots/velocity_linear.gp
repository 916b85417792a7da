# Body-frame linear velocities u, v, w with their commands u_d, v_d, w_d (dashed), against time
# (paper Figures 5a, 6a, 8a, 10a). Variables: plots, out, figtitle, datafile.
load plots.'/common.gp'
columns = "t u v w u_d v_d w_d"
load plots.'/columns.gp'
set xlabel "t [s]"
set ylabel "body linear velocity [m/s]"
plot $data using 1:2 with lines lt 1 lw 3 title "u (surge)", \
     ''    using 1:3 with lines lt 2 lw 2.2 title "v (sway)", \
     ''    using 1:4 with lines lt 3 lw 1.5 title "w (heave)", \
     ''    using 1:5 with lines lt 1 lw 1.2 dt 2 title "u_d", \
     ''    using 1:6 with lines lt 2 lw 1.2 dt 2 title "v_d", \
     ''    using 1:7 with lines lt 3 lw 1.2 dt 2 title "w_d"
load plots.'/finish.gp'

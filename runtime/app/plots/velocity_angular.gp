# Body-frame angular velocities p, q, r with their commands (dashed), against time
# (paper Figures 6b, 8b, 10b). Variables: plots, out, figtitle, datafile.
load plots.'/common.gp'
columns = "t p q r p_d q_d r_d"
load plots.'/columns.gp'
set xlabel "t [s]"
set ylabel "body angular velocity [rad/s]"
plot $data using 1:2 with lines lt 1 lw 3 title "p (roll rate)", \
     ''    using 1:3 with lines lt 2 lw 2.2 title "q (pitch rate)", \
     ''    using 1:4 with lines lt 3 lw 1.5 title "r (yaw rate)", \
     ''    using 1:5 with lines lt 1 lw 1.2 dt 2 title "p_d", \
     ''    using 1:6 with lines lt 2 lw 1.2 dt 2 title "q_d", \
     ''    using 1:7 with lines lt 3 lw 1.2 dt 2 title "r_d"
load plots.'/finish.gp'

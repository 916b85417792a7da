# Adaptive gains K_i (the diagonal of K_1 in eq. 46, adapted by eq. 47) against time
# (paper Figures 5b, 6e, 8e, 11). For SMC and CTC-PD they are constant (eqs. 80–81).
# Variables: plots, out, figtitle, datafile, adaptive (1: draw the floor K_min), K_min.
load plots.'/common.gp'
columns = "t K_1 K_2 K_3 K_4 K_5 K_6"
load plots.'/columns.gp'
set xlabel "t [s]"
set ylabel "gain K_i [m^{1/2} s^{-3/2}; rad^{1/2} s^{-3/2} for φ, θ, ψ]"
dof = "x y z φ θ ψ"
floor = adaptive ? \
  sprintf(", %.17g with lines lc rgb '#555555' lw 1 dt 3 title 'K_{min} = %g'", K_min, K_min) : ""
plot for [i=1:6] $data using 1:i+1 with lines lt i lw (3.4 - 0.4 * i) \
       title sprintf("K_{%d%d} (%s)", i, i, word(dof, i)) @floor
load plots.'/finish.gp'

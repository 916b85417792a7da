# Absolute value of each component of the sliding variable σ = ė + λ e (eq. 41) against time, on
# a logarithmic axis, with the adaptation threshold μ (paper Figures 5d, 6f, 8f, 12). A component
# that is exactly zero has no point on a log axis (the paper: "some variables might appear on the
# legend but not on the graph because of their null value").
# Variables: plots, out, figtitle, datafile, mu.
load plots.'/common.gp'
columns = "t sigma_1 sigma_2 sigma_3 sigma_4 sigma_5 sigma_6"
load plots.'/columns.gp'
set xlabel "t [s]"
set ylabel "|σ_i| [m/s for x, y, z; rad/s for φ, θ, ψ]"
set logscale y
set format y "10^{%L}"
dof = "x y z φ θ ψ"
positive(a) = a > 0 ? a : NaN
plot for [i=1:6] $data using 1:(positive(abs(column(i+1)))) \
       with lines lt i lw (3.0 - 0.3 * i) title sprintf("|σ_%d| (%s)", i, word(dof, i)), \
     mu with lines lc rgb "#555555" lw 1 dt 3 title sprintf("μ = %g (eq. 47)", mu)
load plots.'/finish.gp'

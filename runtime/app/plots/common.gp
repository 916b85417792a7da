# Shared by every figure script in this folder: how Remora draws its figures.
# Every script is run as
#   gnuplot -e "plots='<this folder>'; out='<stem>'; figtitle='...'; <its own variables>" <script>.gp
# and writes <stem>.svg, then <stem>.png (see finish.gp). The data are the run CSV files of
# `remora run` / `remora paper` (header row, comma separated), read by column name.
set encoding utf8
set datafile separator comma
set datafile columnheaders
set terminal svg size 960,560 dynamic enhanced font "DejaVu Sans,13" background rgb "white"
set output out.'.svg'
set grid lc rgb "#dddddd"
set key outside right top box opaque samplen 2.5 spacing 1.2
set border lw 1
set xtics nomirror
set ytics nomirror
# Colours in the order of the paper's figures (K_11 blue, K_22 red, §5.2.3), then more.
set linetype 1 lc rgb "#1f5fbf" lw 2 pt 7
set linetype 2 lc rgb "#d62728" lw 2 pt 5
set linetype 3 lc rgb "#2ca02c" lw 2 pt 9
set linetype 4 lc rgb "#9467bd" lw 2 pt 11
set linetype 5 lc rgb "#ff7f0e" lw 2 pt 13
set linetype 6 lc rgb "#17becf" lw 2 pt 3
set linetype 7 lc rgb "#8c564b" lw 2 pt 1
set linetype 8 lc rgb "#7f7f7f" lw 2 pt 2
set title figtitle noenhanced
# Where curves overlap (symmetric thrusters, equal gains) the scripts draw each later curve
# thinner than the one before, so that a curve under another still shows at its edges.

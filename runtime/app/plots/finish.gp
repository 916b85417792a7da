# Shared ending of every figure script: the SVG is complete, draw the same plot again as PNG
# (pngcairo when this gnuplot has it, else the libgd png terminal).
set output
if (strstrt(GPVAL_TERMINALS, "pngcairo") > 0) {
  set terminal pngcairo size 1200,700 enhanced font "DejaVu Sans,13" background rgb "white"
} else {
  set terminal png size 1200,700 enhanced font "DejaVu Sans,13" background rgb "white"
}
set output out.'.png'
replot
set output

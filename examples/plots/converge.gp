# Convergence of tau_steady with dx (converge.sh): the levels, the Richardson curve
# t0 + c dx^p through the finest level, and the extrapolated t0 with its GCI bar at dx = 0.
# Input: datadir/converge.csv (dx_mm, tau_steady); -e t0, gci, p, c, label.
name = 'converge'
f = datadir.'/converge.csv'
stats f using "dx_mm" nooutput
dxmax = STATS_max
@PNG
set title "Resolution ladder: ".label
set xlabel "dx [mm]"
set ylabel "tau (steady)"
set xrange [-0.04 * dxmax:1.1 * dxmax]
set key top left
set samples 200
plot f using "dx_mm":"tau_steady" with points ls 1 ps 1.5 title "levels (same geometry)", \
     (t0 + c * x**p) with lines ls 6 title sprintf("t0 + c dx^p, p = %.3g", p), \
     '+' using (0):(t0):(gci) every ::0::0 with yerrorbars ls 2 ps 1.5 title sprintf("Richardson t0 = %.4f +- %.4f (GCI)", t0, gci)
@SVG

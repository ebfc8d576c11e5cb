# Paper Fig. 4: 2-D in-line circle array, tau against porosity, beside Maxwell's bound
# (tau = 2 - n) and Perrins, McKenzie & McPhedran (1979) for square arrays of cylinders.
# Input: datadir/validation_2d.csv (porosity, tau, tau_steady, ... as written by validation_2d.sh).
name = 'fig4_2d_tau_n'
@PNG
set title "2-D in-line circle array (4 x 4 on a 3 mm pitch, dx = 0.1 mm)"
set xlabel "porosity n"
set ylabel "tortuosity tau"
set key top right
set samples 300
f(n) = 1 - n
pmm(n) = n / (1 - 2 * f(n) / (1 + f(n) - 0.305828 * f(n)**4 / (1 - 1.402960 * f(n)**8) - 0.013362 * f(n)**8))
nmin = 1 - pi / 4
plot [0.2:1] [1:*] 2 - x with lines ls 6 title "Maxwell bound, tau = 2 - n", \
     (x > nmin ? pmm(x) : NaN) with lines ls 7 title "Perrins-McKenzie-McPhedran (square array)", \
     datadir.'/validation_2d.csv' using "porosity":"tau" with linespoints ls 1 title "SPH transient fit", \
     '' using "porosity":"tau_steady" with points ls 2 title "SPH steady state"
@SVG

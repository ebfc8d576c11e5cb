# Paper Fig. 4: 2-D in-line circle array, tau against porosity, beside Maxwell's bound
# (tau = 2 - n) and Perrins, McKenzie & McPhedran (1979) for square arrays of cylinders
# (accurate to 1e-6 for solid fraction f <= 0.5, i.e. n >= 0.5; drawn down to touching circles).
# Input: datadir/validation_2d.csv (set = paper / sweep / fine, dx_mm, porosity, tau, tau_steady,
# tau_tv0.2, ... from validation_2d.sh).
name = 'fig4_2d_tau_n'
@PNG
set title "2-D in-line circle array (4 x 4 circles on a 3 mm pitch, 12 mm square)"
set xlabel "porosity n (voxelised)"
set ylabel "tortuosity tau"
set key top right
set samples 300
f(n) = 1 - n
pmm(n) = n / (1 - 2 * f(n) / (1 + f(n) - 0.305828 * f(n)**4 / (1 - 1.402960 * f(n)**8) - 0.013362 * f(n)**8))
nmin = 1 - pi / 4
d = datadir.'/validation_2d.csv'
sweep(c) = (strcol("set") eq "sweep" ? column(c) : NaN)
plot [0.25:1] [1:3] 2 - x with lines ls 6 title "Maxwell bound, tau = 2 - n", \
     (x > nmin ? pmm(x) : NaN) with lines ls 7 title "Perrins-McKenzie-McPhedran (square array)", \
     d using (sweep("porosity")):"tau" with linespoints ls 1 title "SPH transient, tau by the paper's rule", \
     d using (sweep("porosity")):"tau_tv0.2" with points ls 3 pt 4 title "SPH transient, tau at T_v = 0.2", \
     d using (sweep("porosity")):"tau_steady" with points ls 2 title "SPH steady state", \
     d using (strcol("set") eq "fine" ? column("porosity") : NaN):"tau_steady" with points ls 4 pt 8 ps 1.6 title "SPH steady state, finer lattice (fine rows)", \
     d using (strcol("set") eq "paper" ? column("porosity") : NaN):"tau" with points ls 5 pt 3 ps 2.5 title "the paper's case (r = 1 mm, n = 0.649)"
@SVG

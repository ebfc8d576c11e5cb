# tau_steady against dx for several media and seeds (converge.sh outputs), with each medium's
# mean Richardson t0 and its bar at dx = 0.
# Input: datadir/seeds.csv (medium, seed, dx_mm, tau_steady) and datadir/t0.csv (medium, index,
# t0_mean, t0_sd, gci_mean); -e media='plates0 plates45 ...' (the media, in t0.csv's order).
name = 'converge_seeds'
f = datadir.'/seeds.csv'
g = datadir.'/t0.csv'
@PNG
set title "Resolution ladders, three seeds per medium (steady tau between walls)"
set xlabel "dx [mm]"
set ylabel "tau (steady)"
set xrange [-0.012:0.215]
set key outside right top
set datafile separator comma
plot for [i=1:words(media)] f using (strcol("medium") eq word(media, i) ? column("dx_mm") : NaN):"tau_steady" \
       with points ls i ps 1.1 title word(media, i), \
     for [i=1:words(media)] g using (column("index") == i - 1 ? 0 : NaN):"t0_mean":"gci_mean" \
       with yerrorbars ls i ps 1.6 pt 6 notitle
@SVG

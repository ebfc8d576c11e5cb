# Paper Fig. 8: tau against the time factor for plates at 0, 45, 90 deg and the sphere column,
# one line per seed (seed 1 runs to T_v = 1, the others to 0.4 in the full sweep).
# Input: datadir/runs-series.csv (kind, angle, seed, tv, tau, r2), as angle_sweep.sh writes it.
name = 'fig8_tau_tv'
@PNG
set title "Tortuosity vs time factor (n = 0.45), one line per seed"
set xlabel "time factor T_v"
set ylabel "tau"
set key top right
kinds = "plates plates plates spheres"
angles = "0 45 90 nan"
labels = "'plates 0 deg (vertical)' 'plates 45 deg' 'plates 90 deg (horizontal)' 'sphere column'"
sel(i, s) = (strcol("kind") eq word(kinds, i) && (word(angles, i) eq "nan" || strcol("angle") eq word(angles, i)) && column("seed") == s ? column("tv") : NaN)
f = datadir.'/runs-series.csv'
set arrow from 0.2, graph 0 to 0.2, graph 1 nohead ls 6
plot for [i = 1:4] for [s = 1:3] f using (sel(i, s)):"tau" with linespoints ls i pt (s == 1 ? 7 : 6) ps 0.7 \
       title (s == 1 ? word(labels, i) : "")
@SVG

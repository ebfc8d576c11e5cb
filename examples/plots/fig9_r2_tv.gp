# Paper Fig. 9: R^2 of the profile fit against the time factor, one line per seed.
# Input: as fig8 (datadir/runs-series.csv).
name = 'fig9_r2_tv'
@PNG
set title "Goodness of fit R^2 vs time factor (n = 0.45), one line per seed"
set xlabel "time factor T_v"
set ylabel "R^2"
set key bottom left
set yrange [0.94:1]
kinds = "plates plates plates spheres"
angles = "0 45 90 nan"
labels = "'plates 0 deg (vertical)' 'plates 45 deg' 'plates 90 deg (horizontal)' 'sphere column'"
sel(i, s) = (strcol("kind") eq word(kinds, i) && (word(angles, i) eq "nan" || strcol("angle") eq word(angles, i)) && column("seed") == s ? column("tv") : NaN)
f = datadir.'/runs-series.csv'
set arrow from graph 0, first 0.95 to graph 1, first 0.95 nohead ls 6
set arrow from 0.6, graph 0 to 0.6, graph 1 nohead ls 6
plot for [i = 1:4] for [s = 1:3] f using (sel(i, s)):"r2" with linespoints ls i pt (s == 1 ? 7 : 6) ps 0.7 \
       title (s == 1 ? word(labels, i) : "")
@SVG

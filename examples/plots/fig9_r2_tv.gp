# Paper Fig. 9: R^2 of the profile fit against the time factor (mean over seeds, bars = min..max).
# Input: as fig8 (series_<group>.csv with r2_mean, r2_min, r2_max).
name = 'fig9_r2_tv'
@PNG
set title "Goodness of fit R^2 vs time factor (n = 0.45)"
set xlabel "time factor T_v"
set ylabel "R^2"
set key bottom left
groups = "plates_0 plates_45 plates_90 spheres"
labels = "'plates 0 deg (vertical)' 'plates 45 deg' 'plates 90 deg (horizontal)' 'sphere column'"
set arrow from graph 0, first 0.95 to graph 1, first 0.95 nohead ls 6
set arrow from 0.6, graph 0 to 0.6, graph 1 nohead ls 6
plot for [i = 1:4] datadir.'/series_'.word(groups, i).'.csv' using "tv":"r2_mean":"r2_min":"r2_max" \
       with yerrorlines ls i title word(labels, i)
@SVG

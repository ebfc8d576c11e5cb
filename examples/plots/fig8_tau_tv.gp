# Paper Fig. 8: tau against the time factor for plates at 0, 45, 90 deg and the sphere column
# (mean over seeds, bars = sample standard deviation).
# Input: datadir/series_<group>.csv with tv,n,tau_mean,tau_sd,... (angle_sweep.sh writes them).
name = 'fig8_tau_tv'
@PNG
set title "Tortuosity vs time factor (n = 0.45)"
set xlabel "time factor T_v"
set ylabel "tau"
set key top right
groups = "plates_0 plates_45 plates_90 spheres"
labels = "'plates 0 deg (vertical)' 'plates 45 deg' 'plates 90 deg (horizontal)' 'sphere column'"
set arrow from 0.2, graph 0 to 0.2, graph 1 nohead ls 6
plot for [i = 1:4] datadir.'/series_'.word(groups, i).'.csv' using "tv":"tau_mean":"tau_sd" \
       with yerrorlines ls i title word(labels, i)
@SVG

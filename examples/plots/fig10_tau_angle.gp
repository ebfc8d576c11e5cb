# Paper Fig. 10: tau against plate tilt (mean +- sample sd over seeds, single runs as dots), the
# steady-state estimate, and the sphere column (same porosity) as a band of mean +- sd.
# Input: datadir/angle_stats.csv (angle,n,tau_mean,tau_sd,...,tau_steady_mean,...), datadir/runs.csv,
# and sph_mean, sph_sd given on the command line.
name = 'fig10_tau_angle'
@PNG
set title "Tortuosity vs plate tilt (n = 0.45)"
set xlabel "angle between plate plane and gradient axis [deg]"
set ylabel "tau"
set xrange [-5:95]
set xtics 0, 15, 90
set key top left
if (!exists("sph_mean")) sph_mean = NaN
if (!exists("sph_sd")) sph_sd = 0
set object 1 rect from -5, sph_mean - sph_sd to 95, sph_mean + sph_sd fc rgb "#ffe0b0" fs solid 0.6 noborder behind
plot sph_mean with lines ls 5 title sprintf("sphere column: %.3f +- %.3f", sph_mean, sph_sd), \
     datadir.'/runs.csv' using (strcol("kind") eq "plates" ? column("angle") : NaN):"tau" with points ls 6 pt 1 title "single runs", \
     datadir.'/angle_stats.csv' using "angle":"tau_mean":"tau_sd" with yerrorlines ls 1 title "plates, tau by the paper's rule (mean +- sd)", \
     '' using "angle":"tau_tv0.4_mean" with linespoints ls 3 dt 2 title "plates, tau at T_v = 0.4", \
     '' using "angle":"tau_steady_mean" with linespoints ls 2 dt 3 title "plates, steady-state tau"
@SVG

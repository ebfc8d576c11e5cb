# The tortuosity tensor of the periodic plate media (examples/anisotropy_sweep.sh) against the
# requested plate tilt: the principal values (mean +- sample sd over seeds; tau_p1 <= tau_p2 in the
# plate plane, tau_perp along the normal) and, on the right axis, the measured tilt of the plates
# (90 deg - the normal's angle from z) minus the requested one (mean, bars from min to max).
# Input: datadir/anisotropy_stats.csv.
name = 'fig_anisotropy_tensor'
@PNG
set title "Periodic plate media (n = 0.45): principal tortuosities and measured tilt"
set xlabel "requested angle between plate plane and gradient axis A [deg]"
set ylabel "principal tau"
set y2label "measured tilt - requested tilt [deg]"
set xrange [-5:95]
set xtics 0, 15, 90
set yrange [0:7]
set y2range [-7:7]
set ytics nomirror
set y2tics -6, 2, 6
set key top center horizontal maxcols 2 font ",9"
f = datadir.'/anisotropy_stats.csv'
plot f using ($1 - 0.8):"tau_perp_mean":"tau_perp_sd" with yerrorlines ls 2 title "tau_perp (plate normal)", \
     f using ($1 + 0.0):"tau_p2_mean":"tau_p2_sd" with yerrorlines ls 1 pt 6 title "tau_p2 (in plane)", \
     f using ($1 + 0.8):"tau_p1_mean":"tau_p1_sd" with yerrorlines ls 1 title "tau_p1 (in plane)", \
     f using 1:"tilt_error_mean":"tilt_error_min":"tilt_error_max" axes x1y2 with yerrorbars ls 3 title "tilt error (right axis): mean, min-max", \
     0 axes x1y2 with lines ls 6 notitle
@SVG

# tau against plate tilt on periodic plate media (examples/anisotropy_sweep.sh): the measured
# readings (mean +- sample sd over seeds, points nudged apart along the angle axis) and the
# transversely isotropic model from the tensor's principal values,
#   open-sided  1 / tau_zz = cos^2 A / tau_par + sin^2 A / tau_perp   (periodic sides),
#   confined    tau_zz     = tau_par cos^2 A + tau_perp sin^2 A       (a long column between walls),
# A the plate tilt (the normal makes 90 - A with z). Solid lines: at each angle from that angle's
# mean tau_par and tau_perp; thin dashed curves: from the means over every medium of the sweep
# (tau_par_all, tau_perp_all, given on the command line).
# Input: datadir/anisotropy_stats.csv; walls_transient = 1 adds the walled transient's rule tau.
name = 'fig_anisotropy_tau_angle'
@PNG
set title "Periodic plate media (n = 0.45): tau vs plate tilt, four readings and the tensor"
set xlabel "angle between plate plane and gradient axis A [deg]"
set ylabel "tau"
set xrange [-5:95]
set yrange [1:7]
set xtics 0, 15, 90
set key top left Left reverse samplen 2 font ",9"
if (!exists("tau_par_all")) tau_par_all = NaN
if (!exists("tau_perp_all")) tau_perp_all = NaN
if (!exists("walls_transient")) walls_transient = 0
c2(a) = cos(a * pi / 180) ** 2
s2(a) = sin(a * pi / 180) ** 2
open_model(a) = 1 / (c2(a) / tau_par_all + s2(a) / tau_perp_all)
confined_model(a) = tau_par_all * c2(a) + tau_perp_all * s2(a)
set samples 200
f = datadir.'/anisotropy_stats.csv'
# the walled transient only when it ran (a macro: an all-NaN column would warn)
WALLS = walls_transient ? ", f using ($1 + 1.8):\"tau_walls_mean\":\"tau_walls_sd\" with yerrorbars ls 4 title \"tau (rule of the paper), transient, walls\"" : ", [0:1] -100 notitle"
plot f using "angle":"model_confined" with lines ls 2 title "confined model, from each angle: tau_par, tau_perp", \
     f using "angle":"model_open" with lines ls 1 title "open-sided model, from each angle: tau_par, tau_perp", \
     [0:90] confined_model(x) with lines lc rgb "#d62728" lw 1 dt 2 title sprintf("confined model, sweep means tau_par %.3f, tau_perp %.3f", tau_par_all, tau_perp_all), \
     [0:90] open_model(x) with lines lc rgb "#1f77b4" lw 1 dt 2 title "open-sided model, sweep means", \
     f using ($1 - 1.2):"confined_zz_mean":"confined_zz_sd" with yerrorbars ls 2 pt 4 title "tensor: confined (d_p^-1)_zz", \
     f using ($1 - 0.6):"tau_ss_walls_mean":"tau_ss_walls_sd" with yerrorbars ls 2 pt 5 title "tau_ss, no-flux walls", \
     f using ($1 + 0.0):"open_zz_mean":"open_zz_sd" with yerrorbars ls 1 pt 6 title "tensor: open-sided 1 / d_p,zz", \
     f using ($1 + 0.6):"tau_ss_periodic_mean":"tau_ss_periodic_sd" with yerrorbars ls 1 pt 7 title "tau_ss, periodic sides", \
     f using ($1 + 1.2):"tau_mean":"tau_sd" with yerrorbars ls 3 title "tau (rule of the paper), transient, periodic sides" @WALLS
@SVG

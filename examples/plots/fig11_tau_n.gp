# Paper Fig. 11: tau at T_v = 0.2 against porosity for the plate media (and the sphere columns),
# with the GSL fit tau = n^(1-b) (tau = (a n^(1-b))^c, a = c = 1); beside it the steady-state tau of
# the same media and its own fit.
# Input: datadir/porosity_runs.csv (kind, porosity, tau_tv0.2, tau_steady, ...), datadir/fit.gp and
# datadir/fit_steady.gp (tau_powerfit's output on tau(0.2) and on tau_ss).
name = 'fig11_tau_n'
bs = NaN; bs_se = NaN
if (strlen(system('ls '.datadir.'/fit_steady.gp 2>/dev/null')) > 0) {
  load datadir.'/fit_steady.gp'; bs = b; bs_se = b_se
}
load datadir.'/fit.gp'
@PNG
set title "Tortuosity vs porosity (plates; spheres for comparison)"
set xlabel "porosity n"
set ylabel "tau"
set key top right font ",10"
set samples 300
d = datadir.'/porosity_runs.csv'
plot d using (strcol("kind") eq "plates" ? column("porosity") : NaN):"tau_tv0.2" with points ls 1 title "plates, transient tau at T_v = 0.2", \
     d using (strcol("kind") eq "plates" ? column("porosity") : NaN):"tau_steady" with points ls 2 pt 6 title "plates, steady-state tau", \
     d using (strcol("kind") eq "spheres" ? column("porosity") : NaN):"tau_tv0.2" with points ls 5 ps 1.5 title "sphere columns, tau at T_v = 0.2", \
     [0.25:0.9] x**(1 - b) with lines ls 1 title sprintf("fit to tau(0.2): b = %.3f +- %.3f (N = %d)", b, b_se, n_points), \
     [0.25:0.9] x**(1 - bs) with lines ls 2 dt 2 title sprintf("fit to steady tau: b = %.3f +- %.3f", bs, bs_se)
@SVG

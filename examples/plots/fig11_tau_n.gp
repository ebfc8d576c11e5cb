# Paper Fig. 11: tau at T_v = 0.2 against porosity for the plate media (and the sphere columns),
# with the GSL fit tau = n^(1-b) (tau = (a n^(1-b))^c, a = c = 1).
# Input: datadir/porosity_runs.csv (kind, porosity, tau_tv0.2, ...), datadir/fit.gp (from tau_powerfit).
name = 'fig11_tau_n'
load datadir.'/fit.gp'
@PNG
set title "Tortuosity (T_v = 0.2) vs porosity"
set xlabel "porosity n"
set ylabel "tau"
set key top right
set samples 300
plot datadir.'/porosity_runs.csv' using (strcol("kind") eq "plates" ? column("porosity") : NaN):"tau_tv0.2" \
       with points ls 1 title "plate media", \
     '' using (strcol("kind") eq "spheres" ? column("porosity") : NaN):"tau_tv0.2" with points ls 5 title "sphere columns", \
     [0.2:0.95] x**(1 - b) with lines ls 2 title sprintf("fit tau = n^(1-b), b = %.3f +- %.3f (plates, N = %d)", b, b_se, n_points)
@SVG

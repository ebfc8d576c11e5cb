# Paper Fig. 3: the n = 1 control. SPH slice-averaged profiles (filled points) beside the analytic
# slab solution with tau = 1 (lines) at T_v = 0.005, 0.05, 0.1; and, as in the paper, the profiles
# of the 2-D in-line array at n = 0.65 (open points) with their fitted curves (dashed).
# Input: datadir/n1_profiles.csv and datadir/paper_profiles.csv (sphdiff's tv,X,C,C_fit,C_free,count;
# C_free is eq. 11, tau = 1, on the fitted slab).
name = 'fig3_n1_profiles'
@PNG
set title "Profiles at T_v = 0.005, 0.05, 0.1: n = 1 vs analytic (tau = 1), and the n = 0.65 array"
set xlabel "X = x / L"
set ylabel "C / C0"
set xrange [0:1]
set yrange [0:1.05]
set key below font ",9" maxrows 3
set samples 400
tvs = "0.005 0.05 0.1"
f = datadir.'/n1_profiles.csv'
g = datadir.'/paper_profiles.csv'
sel(t) = (abs(column("tv") - t) < 1e-9 ? column("X") : NaN)
plot for [i = 1:3] f using (sel(word(tvs, i) + 0)):"C" with points ls i title sprintf("n = 1 SPH, T_v = %s", word(tvs, i)), \
     for [i = 1:3] f using (sel(word(tvs, i) + 0)):"C_free" with lines ls i title sprintf("eq. 11 (tau = 1), T_v = %s", word(tvs, i)), \
     for [i = 1:3] g using (sel(word(tvs, i) + 0)):"C" with points ls i pt 6 title sprintf("n = 0.65 SPH, T_v = %s", word(tvs, i)), \
     for [i = 1:3] g using (sel(word(tvs, i) + 0)):"C_fit" with lines ls i dt 2 notitle
@SVG

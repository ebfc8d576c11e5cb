# Paper Fig. 3: the n = 1 control. SPH slice-averaged profiles (points) beside the analytic slab
# solution with tau = 1 (lines) at T_v = 0.005, 0.05, 0.1.
# Input: datadir/n1_profiles.csv with columns tv,X,C (the pipeline extracts it from sphdiff).
name = 'fig3_n1_profiles'
@PNG
set title "n = 1 control: SPH profiles vs analytic solution (tau = 1)"
set xlabel "X = x / L"
set ylabel "C / C0"
set xrange [0:1]
set yrange [0:1.05]
set key bottom center
set samples 400
f = datadir.'/n1_profiles.csv'
plot for [i = 1:3] f using (column("tv") == word("0.005 0.05 0.1", i) + 0 ? column("X") : NaN):"C" \
       with points ls i title sprintf("SPH, T_v = %s", word("0.005 0.05 0.1", i)), \
     for [i = 1:3] slab(x, word("0.005 0.05 0.1", i) + 0, 1) with lines ls i notitle
@SVG

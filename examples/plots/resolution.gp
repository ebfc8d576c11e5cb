# Resolution study: tau (transient at T_v = 0.2 where run, and steady) and the closed-pore fraction
# against dx for each medium. Input: datadir/resolution_stats.csv (medium,dx_mm,n,tau_mean,...,
# tau_steady_mean,..., closed_percent_mean,..., tau_tv0.2_mean if the runs reached T_v = 0.2),
# as resolution_study.sh writes it.
name = 'resolution'
media = "plates_0 plates_45 plates_90 spheres"
f = datadir.'/resolution_stats.csv'
has_tv = system("head -1 ".f." | grep -c tau_tv0.2_mean") + 0
do for [fmt in "png svg"] {
  eval (fmt eq "png" ? TPNG : TSVG)
  set output figdir.'/'.name.'.'.fmt
  set multiplot layout 1, 2 title "Resolution study (same plates, same packing, re-voxelised)"
  set xlabel "dx [mm]"
  set logscale x
  set xtics (0.05, 0.1, 0.2, 0.4)
  set xrange [0.07:0.28]
  set ylabel "tau"
  set key below font ",8" maxrows 4
  if (has_tv) {
    plot for [i = 1:4] f using (strcol("medium") eq word(media, i) ? column("dx_mm") : NaN):"tau_tv0.2_mean" \
           with linespoints ls i title word(media, i).' tau(T_v = 0.2)', \
         for [i = 1:4] f using (strcol("medium") eq word(media, i) ? column("dx_mm") : NaN):"tau_steady_mean" \
           with linespoints ls i dt 2 pt 6 title word(media, i).' steady'
  } else {
    plot for [i = 1:4] f using (strcol("medium") eq word(media, i) ? column("dx_mm") : NaN):"tau_steady_mean" \
           with linespoints ls i dt 2 pt 6 title word(media, i).' steady'
  }
  set ylabel "closed pores [% of pore space]"
  plot for [i = 1:4] f using (strcol("medium") eq word(media, i) ? column("dx_mm") : NaN):"closed_percent_mean" \
         with linespoints ls i title word(media, i)
  unset multiplot
  unset output
}

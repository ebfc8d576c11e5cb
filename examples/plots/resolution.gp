# Resolution study: tau (transient and steady) and the closed-pore fraction against dx for each
# medium. Input: datadir/resolution_stats.csv (medium,dx_mm,n,tau_mean,...,tau_steady_mean,...,
# closed_percent_mean,...), as resolution_study.sh writes it.
name = 'resolution'
media = "plates_0 plates_45 plates_90 spheres"
f = datadir.'/resolution_stats.csv'
do for [fmt in "png svg"] {
  eval (fmt eq "png" ? TPNG : TSVG)
  set output figdir.'/'.name.'.'.fmt
  set multiplot layout 1, 2 title "Resolution study (means over seeds)"
  set xlabel "dx [mm]"
  set logscale x
  set xtics (0.05, 0.1, 0.2, 0.4)
  set ylabel "tau"
  set key top left font ",9"
  plot for [i = 1:4] f using (strcol("medium") eq word(media, i) ? column("dx_mm") : NaN):"tau_mean" \
         with linespoints ls i title word(media, i).' transient', \
       for [i = 1:4] f using (strcol("medium") eq word(media, i) ? column("dx_mm") : NaN):"tau_steady_mean" \
         with linespoints ls i dt 2 pt 6 title word(media, i).' steady'
  set ylabel "closed pores [% of pore space]"
  plot for [i = 1:4] f using (strcol("medium") eq word(media, i) ? column("dx_mm") : NaN):"closed_percent_mean" \
         with linespoints ls i title word(media, i)
  unset multiplot
  unset output
}

# Paper Figs. 2, 5c, 7: the concentration field on the mid-plane of a column at one time factor.
# Open fluid particles coloured by C / C0, closed fluid particles (which keep C0) in red, solid
# white. Input (set on the command line): datafile (x_mm,z_mm,C,open), outbase, tv, label,
# half (half the lattice spacing in mm).
set size ratio -1
set xlabel "x [mm]"
set ylabel "z [mm] (gradient axis)"
set cblabel "C / C0"
set cbrange [0:1]
set palette defined (0 "#08306b", 0.25 "#2171b5", 0.5 "#6baed6", 0.75 "#c6dbef", 1 "#f7fbff")
set title sprintf("%s: C / C0 on the mid-plane at T_v = %s (red: closed pores)", label, tv)
unset key
unset grid
set style fill solid noborder
do for [fmt in "png svg"] {
  eval (fmt eq "png" ? "set terminal pngcairo size 520,680 font 'Sans,10' noenhanced" : \
                       "set terminal svg size 520,680 font 'Sans,10' noenhanced background rgb 'white'")
  set output outbase.'.'.fmt
  plot datafile using "x_mm":(column("open") == 1 ? column("z_mm") : NaN):(half):(half):"C" with boxxyerror fc palette, \
       '' using "x_mm":(column("open") == 0 ? column("z_mm") : NaN):(half):(half) with boxxyerror fc rgb "#e31a1c"
  unset output
}

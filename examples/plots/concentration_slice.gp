# Paper Figs. 2, 5c, 7: the concentration field on the mid-plane of a column at one time factor.
# Open fluid particles coloured by C / C0, closed fluid particles (which keep C0) in red, solid grey.
# Input (set on the command line): datafile (y_mm,z_mm,C,open), outbase, tv, label,
# half (half the lattice spacing in mm).
set size ratio -1
set xlabel "y [mm]"
set ylabel "z [mm] (gradient axis)"
set cblabel "C / C0"
set cbrange [0:1]
set palette defined (0 "#440154", 0.25 "#3b528b", 0.5 "#21918c", 0.75 "#5ec962", 1 "#fde725")
set object 1 rect from graph 0, 0 to graph 1, 1 behind fc rgb "#9a9a9a" fs solid 1.0 noborder
set title sprintf("%s, T_v = %s\nmid-plane x = const (red: closed pores, grey: solid)", label, tv)
unset key
unset grid
set style fill solid noborder
do for [fmt in "png svg"] {
  eval (fmt eq "png" ? "set terminal pngcairo size 520,680 font 'Sans,10' noenhanced" : \
                       "set terminal svg size 520,680 font 'Sans,10' noenhanced background rgb 'white'")
  set output outbase.'.'.fmt
  plot datafile using "y_mm":(column("open") == 1 ? column("z_mm") : NaN):(half):(half):"C" with boxxyerror fc palette, \
       '' using "y_mm":(column("open") == 0 ? column("z_mm") : NaN):(half):(half) with boxxyerror fc rgb "#e31a1c"
  unset output
}

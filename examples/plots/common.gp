# Loaded before every figure script: the look of the figures and the PNG + SVG outputs.
# Call:  gnuplot -e "datadir='D'; figdir='F'" common.gp figN.gp
# A figure script sets `name`, then `@PNG`, plots, then `@SVG` (which replots into the SVG).
if (!exists("datadir")) datadir = '.'
if (!exists("figdir")) figdir = '.'
set datafile separator comma
set datafile columnheaders
set datafile missing "nan"
set grid lc rgb "#dddddd"
set key box opaque
set style line 1 lc rgb "#1f77b4" lw 2 pt 7 ps 1.0
set style line 2 lc rgb "#d62728" lw 2 pt 5 ps 1.0
set style line 3 lc rgb "#2ca02c" lw 2 pt 9 ps 1.1
set style line 4 lc rgb "#9467bd" lw 2 pt 11 ps 1.1
set style line 5 lc rgb "#ff7f0e" lw 2 pt 13 ps 1.1
set style line 6 lc rgb "#555555" lw 1.5 dt 2
set style line 7 lc rgb "#8c564b" lw 1.5 dt 4
TPNG = "set terminal pngcairo size 900,620 font 'Sans,11' noenhanced"
TSVG = "set terminal svg size 900,620 font 'Sans,11' noenhanced background rgb 'white'"
PNG = "eval TPNG; set output figdir.'/'.name.'.png'"
SVG = "eval TSVG; set output figdir.'/'.name.'.svg'; replot; unset output"
# Multiplot figures cannot replot: they loop over fmt in "png svg" and eval (fmt eq "png" ? TPNG : TSVG).

# A CSV (with header) as a Markdown table of chosen columns, numbers to a few significant digits.
#   awk -F, -v cols=angle,n,tau_mean,tau_sd -f md_table.awk angle_stats.csv
# Optional -v where=col=value keeps matching rows; -v digits=4 (significant digits).
function fmt(s) {
  if (s ~ /^[-+]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?$/ && s ~ /[.eE]/) return sprintf("%." digits "g", s)
  return s
}
BEGIN { if (digits == "") digits = 4 }
NR == 1 {
  for (i = 1; i <= NF; i++) col[$i] = i
  nc = split(cols, C, ",")
  if (where != "") split(where, W, "=")
  line = "|"; sep = "|"
  for (i = 1; i <= nc; i++) { if (!(C[i] in col)) { print "md_table.awk: no column " C[i] > "/dev/stderr"; exit 2 }; line = line " " C[i] " |"; sep = sep "---|" }
  print line; print sep; next
}
where != "" && $(col[W[1]]) != W[2] { next }
{ line = "|"; for (i = 1; i <= nc; i++) line = line " " fmt($(col[C[i]])) " |"; print line }

# Group statistics of a CSV with a header line (POSIX awk; mawk is enough).
#   awk -F, -v by=kind,angle -v vals=tau,r2 -f stats.awk runs.csv
# prints  kind,angle,n,tau_mean,tau_sd,tau_min,tau_max,r2_mean,r2_sd,r2_min,r2_max
# one line per group, groups in order of first appearance. Values that are not finite numbers
# (nan, inf, empty) are left out; n counts the rows with a finite first value. sd is the sample
# standard deviation (0 for a single value). Optional -v where=col=value keeps only matching rows.
function finite(s) { return s ~ /^[-+]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?$/ }
NR == 1 {
  for (i = 1; i <= NF; i++) col[$i] = i
  nb = split(by, B, ","); nv = split(vals, V, ",")
  for (i = 1; i <= nb; i++) if (!(B[i] in col)) { print "stats.awk: no column " B[i] > "/dev/stderr"; exit 2 }
  for (i = 1; i <= nv; i++) if (!(V[i] in col)) { print "stats.awk: no column " V[i] > "/dev/stderr"; exit 2 }
  if (where != "") { split(where, W, "="); if (!(W[1] in col)) { print "stats.awk: no column " W[1] > "/dev/stderr"; exit 2 } }
  next
}
{
  if (where != "" && $(col[W[1]]) != W[2]) next
  key = $(col[B[1]]); for (i = 2; i <= nb; i++) key = key "," $(col[B[i]])
  if (!(key in seen)) { seen[key] = 1; order[++ng] = key }
  for (i = 1; i <= nv; i++) {
    x = $(col[V[i]])
    if (!finite(x)) continue
    x += 0; k = key SUBSEP i
    cnt[k]++; sum[k] += x; sq[k] += x * x
    if (!(k in mn) || x < mn[k]) mn[k] = x
    if (!(k in mx) || x > mx[k]) mx[k] = x
  }
}
END {
  if (nb == 0) exit
  h = by ",n"
  for (i = 1; i <= nv; i++) h = h "," V[i] "_mean," V[i] "_sd," V[i] "_min," V[i] "_max"
  print h
  for (g = 1; g <= ng; g++) {
    key = order[g]; line = key "," (cnt[key SUBSEP 1] + 0)
    for (i = 1; i <= nv; i++) {
      k = key SUBSEP i; c = cnt[k] + 0
      if (c == 0) { line = line ",nan,nan,nan,nan"; continue }
      m = sum[k] / c; v = c > 1 ? (sq[k] - c * m * m) / (c - 1) : 0; if (v < 0) v = 0
      line = line sprintf(",%.6g,%.6g,%.6g,%.6g", m, sqrt(v), mn[k], mx[k])
    }
    print line
  }
}

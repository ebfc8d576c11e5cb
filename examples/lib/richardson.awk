# Richardson extrapolation of one quantity over a 2x refinement ladder (converge.sh).
#   awk -f richardson.awk ladder.txt      # lines "dx value", coarsest first, dx halving
# Prints key=value lines: levels, t1, t2, t3 (the three finest values; t1 empty with two levels),
# p_observed (nan unless three levels), asymptotic (yes|no), p (the order used), fs (the safety
# factor), t0 (the extrapolated value), gci (its uncertainty), c (t(dx) = t0 + c dx^p through the
# finest point), note (one sentence for the summary).
#
# Three levels t1, t2, t3 (the finest three if more): p = log2((t1 - t2) / (t2 - t3)),
# t0 = t3 + (t3 - t2) / (2^p - 1), and Roache's grid convergence index on the finest level,
# GCI = Fs |t3 - t2| / (2^p - 1) with Fs = 1.25: the band about t3 expected to hold the converged
# value. The observed order is trusted only when the differences have one sign and
# 0.5 <= p <= 4; otherwise (and with only two levels, where p cannot be observed) the estimate
# assumes p = 1, the lattice's first-order staircase error, with the safety factor Fs = 3 that
# Roache gives for an order that is assumed, not observed.
function abs(x) { return x < 0 ? -x : x }
function num(x) { return x ~ /^[-+]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?$/ }  # a finite number (not nan, inf)
NF >= 2 { n++; dx[n] = $1 + 0; v[n] = $2; if (!num($2)) bad = 1 }
END {
  if (n < 2) { print "error=fewer than two levels"; exit 1 }
  if (bad) { print "error=a level has no finite value"; exit 1 }
  # The finest two or three levels.
  if (n >= 3) { t1 = v[n - 2]; have3 = 1 }
  t2 = v[n - 1]; t3 = v[n]; h3 = dx[n]
  p_obs = "nan"; asym = "no"
  if (have3) {
    e21 = t1 - t2; e32 = t2 - t3
    if (e21 == 0 && e32 == 0) {
      note = "the three finest levels agree exactly: converged, zero uncertainty"
      printf "levels=%d\nt1=%.10g\nt2=%.10g\nt3=%.10g\np_observed=nan\nasymptotic=yes\np=nan\nfs=1.25\nt0=%.10g\ngci=0\nc=0\nnote=%s\n", n, t1, t2, t3, t3, note
      exit 0
    }
    if (e21 * e32 > 0) {
      p_obs = log(e21 / e32) / log(2)
      if (p_obs >= 0.5 && p_obs <= 4) asym = "yes"
    }
  }
  if (asym == "yes") {
    p = p_obs; fs = 1.25
    note = sprintf("observed order p = %.3g (monotone, within [0.5, 4]); GCI with safety factor 1.25", p)
  } else {
    p = 1; fs = 3
    if (!have3)
      note = "two levels: the order cannot be observed; p = 1 assumed, GCI with safety factor 3"
    else if (p_obs == "nan")
      note = "not in the asymptotic range: the convergence is not monotone; p = 1 assumed, GCI with safety factor 3"
    else
      note = sprintf("not in the asymptotic range: observed p = %.3g is outside [0.5, 4]; p = 1 assumed, GCI with safety factor 3", p_obs)
  }
  d = 2 ^ p - 1
  t0 = t3 + (t3 - t2) / d
  gci = fs * abs(t3 - t2) / d
  c = (t3 - t0) / h3 ^ p
  printf "levels=%d\nt1=%s\nt2=%.10g\nt3=%.10g\np_observed=%s\nasymptotic=%s\np=%.10g\nfs=%g\nt0=%.10g\ngci=%.10g\nc=%.10g\nnote=%s\n", \
    n, have3 ? sprintf("%.10g", t1) : "", t2, t3, p_obs == "nan" ? "nan" : sprintf("%.10g", p_obs), asym, p, fs, t0, gci, c, note
}

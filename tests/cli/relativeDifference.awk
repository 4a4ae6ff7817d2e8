# Exit 0 when |a - b| <= tol * max(|b|, 1e-300); prints the relative difference.
BEGIN {
  d = a - b; if (d < 0) d = -d
  m = b; if (m < 0) m = -m
  if (m < 1e-300) m = 1e-300
  printf "relative difference %.3g", d / m
  exit (d / m <= tol) ? 0 : 1
}

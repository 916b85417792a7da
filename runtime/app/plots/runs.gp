# Shared by the scripts that overlay several runs: reads the CSV columns named in `columns`
# (separated by spaces) of file1..file<n> once each, into the datablocks $run1..$run<n>, and the
# waypoints file (columns x, y, z; when `waypoints` is not "") into $route. After it, data are read
# from those datablocks (plot sprintf('$run%d', i) ...): whitespace separated, no header row.
spec = ""
do for [c in columns] { spec = spec . (strlen(spec) > 0 ? ":" : "") . sprintf('"%s"', c) }
do for [i=1:n] {
  eval sprintf('set table $run%d', i)
  plot value(sprintf("file%d", i)) using @spec with table
  unset table
}
if (strlen(waypoints) > 0) {
  set table $route
  plot waypoints using "x":"y":"z" with table
  unset table
}
set datafile separator whitespace
set datafile nocolumnheaders

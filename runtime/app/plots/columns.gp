# Shared by the one-run figure scripts: reads the CSV columns named in `columns` (separated by
# spaces) from `datafile` once, into the datablock $data (column 1, 2, ... in that order), so that
# drawing the SVG and then the PNG does not read the whole CSV file once per curve and terminal.
# After it, data are read from $data: whitespace separated, no header row.
spec = ""
do for [c in columns] { spec = spec . (strlen(spec) > 0 ? ":" : "") . sprintf('"%s"', c) }
set table $data
plot datafile using @spec with table
unset table
set datafile separator whitespace
set datafile nocolumnheaders

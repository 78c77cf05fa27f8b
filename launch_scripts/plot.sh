# Sourced by the report scripts: one gnuplot PNG with a line per method.
# lfh_plot OUT TITLE XLABEL YLABEL SUFFIX USING STYLE [EXTRA]
#   plots $tmp/<method>.SUFFIX for every method of the array `methods` that has that file,
#   `using USING with STYLE`; EXTRA: more gnuplot commands before the plot (arrows, labels).
lfh_plot() {
  local out="$1" title="$2" xl="$3" yl="$4" suffix="$5" using="$6" style="$7" extra="${8:-}"
  local cmd="" sep=""
  for m in "${methods[@]}"; do
    [ -s "$tmp/$m.$suffix" ] || continue
    cmd+="$sep'$tmp/$m.$suffix' using $using with $style lw 2 title '$m'"
    sep=", "
  done
  [ -n "$cmd" ] || return 0
  gnuplot <<GP
set terminal pngcairo size 1000,600 font "DejaVu Sans,11" noenhanced
set output '$out'
set title '$title'
set xlabel '$xl'
set ylabel '$yl'
set yrange [0:1.05]
set grid
set key outside right top
$extra
plot $cmd
GP
}

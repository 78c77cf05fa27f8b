# Sourced by the report scripts: one gnuplot PNG with a line per method, and the per-task table.
# lfh_plot OUT TITLE XLABEL YLABEL SUFFIX USING STYLE [EXTRA]
#   plots $tmp/<method>.SUFFIX for every method of the array `methods` that has that file,
#   `using USING with STYLE`; EXTRA: more gnuplot commands before the plot (arrows, labels).
lfh_plot() {
  local out="$1" title="$2" xl="$3" yl="$4" suffix="$5" using="$6" style="$7" extra="${8:-}"
  local cmd="" sep="" files=() top
  for m in "${methods[@]}"; do
    [ -s "$tmp/$m.$suffix" ] || continue
    files+=("$tmp/$m.$suffix")
    cmd+="$sep'$tmp/$m.$suffix' using $using with $style lw 2 title '$m'"
    sep=", "
  done
  [ -n "$cmd" ] || return 0
  # Rates: the data's own top (at least 0.1, at most 1.05), so rates of a few percent stay
  # readable; from the files (gnuplot's own bounded autoscale warns on all-zero data).
  top=$(awk -F'\t' -v cols="$(cut -d: -f2- <<< "$using" | tr : ' ')" \
    'BEGIN { n = split(cols, c, " ") } { for (i = 1; i <= n; i++) if ($c[i] + 0 > m) m = $c[i] + 0 }
     END { t = 1.1 * m; if (t < 0.1) t = 0.1; if (t > 1.05) t = 1.05; printf "%.4f", t }' "${files[@]}")
  gnuplot <<GP
set terminal pngcairo size 1000,600 font "DejaVu Sans,11" noenhanced
set output '$out'
set title '$title'
set xlabel '$xl'
set ylabel '$yl'
set yrange [0:$top]
set grid
set key outside right top
$extra
plot $cmd
GP
}

# lfh_latest_eval METHOD FILE...: prints "METHOD<TAB>the last FILE" (the files of a glob, in its
# sorted order: step_NNNNNN names sort by step), nothing when the glob matched none.
lfh_latest_eval() {
  local m="$1" last="${*: -1}"
  if [ $# -gt 1 ] && [ -s "$last" ]; then printf '%s\t%s\n' "$m" "$last"; fi
}

# lfh_task_table WHEN: reads "METHOD<TAB>EVAL.json" lines (lfh-eval results) and prints a markdown
# table of per-task success, one row per method (the mean over its files): which goals a method
# learned, not only how many. WHEN words the table's caption.
lfh_task_table() {
  local pairs tasks m
  pairs=$(cat)
  [ -n "$pairs" ] || return 0
  tasks=$(cut -f2 <<< "$pairs" | xargs jq -r '.result.tasks | keys[]' | sort -u | tr '\n' ' ')
  echo "Success per task $1:"
  echo
  echo "| method | $(echo $tasks | sed 's/ / | /g') |"
  echo "|---|$(for t in $tasks; do printf -- '---|'; done)"
  for m in $(cut -f1 <<< "$pairs" | awk '!seen[$0]++'); do
    echo "| $m | $(awk -F'\t' -v m="$m" '$1 == m {print $2}' <<< "$pairs" | xargs jq -s -r --arg t "$tasks" '
      ($t | split(" ") | map(select(. != ""))) as $ts
      | [$ts[] as $k | ([.[].result.tasks[$k].success_rate // 0] | add / length | . * 1000 | round / 1000 | tostring)]
      | join(" | ")') |"
  done
}

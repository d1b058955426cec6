#!/usr/bin/env bash
# Time and peak memory of `rovis tracks --keys` on long texts: running_text.txt repeated to each
# size asked for (default 1 MB), the document counted through a pipe and never stored.
#     benchmarks/long_text.sh [MEGABYTES...] [-- EXTRA TRACKS OPTIONS...]
# Prints, per size: words, seconds, peak resident memory and the bytes written (/usr/bin/time).
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
rovis=${ROVIS_CLI:-$top/build/bin/rovis}
sizes=() extra=()
while (($#)); do
  if [[ $1 == -- ]]; then shift; extra=("$@"); break; fi
  sizes+=("$1"); shift
done
((${#sizes[@]})) || sizes=(1)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for megabytes in "${sizes[@]}"; do
  bytes=$(awk -v m="$megabytes" 'BEGIN { printf "%d", m * 1000000 }')
  # Whole lines only: a cut character would be a UTF-8 error, a cut word only a shorter word.
  { yes "$(cat "$top/benchmarks/running_text.txt")" || true; } | head -c "$bytes" | sed '$d' > "$work/text.txt"
  set +e
  /usr/bin/time -f "%e %M" -o "$work/time" "$rovis" tracks --keys "${extra[@]}" < "$work/text.txt" 2> "$work/err" | wc -c > "$work/written"
  set -e
  read -r seconds kilobytes < <(tail -n 1 "$work/time")
  echo "long_text: ${megabytes} MB, $(wc -w < "$work/text.txt") words: ${seconds} s, peak $((kilobytes / 1024)) MB, wrote $(cat "$work/written") bytes ${extra[*]:+(${extra[*]})}"
  [[ -s $work/err ]] && echo "long_text:   $(head -n 1 "$work/err")"
  rm -f "$work/text.txt"
done

#!/usr/bin/env bash
# Times `rovis batch` on 100 short lines (phrases of running_text.txt, cut at punctuation and
# cycled to 100), no rendering, 2 jobs: the issue allows 2 minutes on 2 cores. Then a rerun,
# which skips every clip.      benchmarks/batch_100.sh [EXTRA BATCH OPTIONS...]
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
tr ',.;?!' '\n\n\n\n\n' < "$top/benchmarks/running_text.txt" | sed 's/^ *//' | awk 'NF >= 3' |
  awk '{ line[NR] = $0 } END { for (i = 0; i < 100; i++) printf "line%03d\t%s\n", i + 1, line[i % NR + 1] }' \
  > "$work/dialogue.tsv"
echo "batch_100: $(wc -l < "$work/dialogue.tsv") lines, $(cut -f2 "$work/dialogue.tsv" | wc -w) words"
ms() { date +%s%3N; }
for run in "first run" "rerun"; do
  start=$(ms)
  "$top/build/bin/rovis" batch "$work/dialogue.tsv" --out "$work/out" --jobs 2 "$@" 2>/dev/null | tail -n 1
  took=$(( $(ms) - start ))
  echo "batch_100: $run $((took / 1000)).$(printf %03d $((took % 1000))) s"
done
echo "batch_100: $(du -sh "$work/out" | cut -f1) written"

#!/usr/bin/env bash
# The keys as `rovis tracks --keys` writes them (rounded to six decimals), read back and evaluated
# as examples/read_tracks.py does (its Bezier; the segment's time bisected for its parameter),
# against the curve the engine samples at 1 kHz (`rovis tracks --format csv --fps 1000`): the
# worst distance over every channel. About a minute for 2,000 words.
#     benchmarks/keys_as_written.sh [WORDS]      (default 2,000 words of running_text.txt)
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
rovis=${ROVIS_CLI:-$top/build/bin/rovis}
words=${1:-2000}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
awk -v n="$words" '{ for (i = 1; i <= NF; i++) w[++c] = $i } END { for (k = 0; k < n; k++) printf "%s%s", w[k % c + 1], (k % 20 == 19 ? "\n" : " ") }' \
  "$top/benchmarks/running_text.txt" > "$work/text.txt"
"$rovis" tracks --keys < "$work/text.txt" > "$work/keys.json"
"$rovis" tracks --format csv --fps 1000 < "$work/text.txt" > "$work/curve.csv"
/usr/bin/python3 - "$top/examples" "$work/keys.json" "$work/curve.csv" "$words" <<'PY'
import csv, json, sys
import numpy as np
sys.path.insert(0, sys.argv[1])
from read_tracks import bezier  # the project's reader; elementwise, so it takes numpy arrays

keys = json.load(open(sys.argv[2]))
rows = list(csv.reader(line for line in open(sys.argv[3]) if not line.startswith('#')))
names, curve = rows[0], np.array(rows[1:], dtype=float)
times = curve[:, 0]
worst, where = 0.0, None
for channel in keys['channels']:
    k = channel['keys']
    if not k:
        continue
    truth = curve[:, names.index(channel['name'])]
    key_times, key_values = np.array([[q['time'], q['value']] for q in k]).T
    left_times, left_values = np.array([q['left'] for q in k]).T
    right_times, right_values = np.array([q['right'] for q in k]).T
    after = np.searchsorted(key_times, times, side='right')
    keyed = np.where(after == 0, key_values[0], key_values[-1])
    inside = (after > 0) & (after < len(k))
    i1 = after[inside]
    i0, t = i1 - 1, times[inside]
    # As read_tracks.segment_at does, for all the times at once: bisect the segment's time.
    lo, hi = np.zeros_like(t), np.ones_like(t)
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        early = bezier(key_times[i0], right_times[i0], left_times[i1], key_times[i1], mid) < t
        lo, hi = np.where(early, mid, lo), np.where(early, hi, mid)
    keyed[inside] = bezier(key_values[i0], right_values[i0], left_values[i1], key_values[i1], 0.5 * (lo + hi))
    error = np.abs(keyed - truth)
    j = int(np.argmax(error))
    if error[j] > worst:
        worst, where = float(error[j]), (channel['name'], float(times[j]))
print(f"keys_as_written: {sys.argv[4]} words: worst distance from the curve at 1 kHz {worst:.7f} ({where[0]} at {where[1]:.3f} s)")
PY

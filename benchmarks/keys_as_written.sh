#!/usr/bin/env bash
# The keys as `rovis tracks --keys` writes them (rounded to six decimals), read back and evaluated
# as Blender does (the segment's time solved for its parameter), against the curve the engine
# samples at 1 kHz (`rovis tracks --format csv --fps 1000`): the worst distance over every channel.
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
/usr/bin/python3 - "$work/keys.json" "$work/curve.csv" "$words" <<'PY'
import csv, json, sys
import numpy as np
keys = json.load(open(sys.argv[1]))
rows = list(csv.reader(line for line in open(sys.argv[2]) if not line.startswith('#')))
names, curve = rows[0], np.array(rows[1:], dtype=float)
times = curve[:, 0]
worst, where = 0.0, None
for channel in keys['channels']:
    k = channel['keys']
    if not k:
        continue
    truth = curve[:, names.index(channel['name'])]
    x0s, y0s = np.array([[q['time'], q['value']] for q in k]).T
    lx, ly = np.array([q['left'] for q in k]).T
    rx, ry = np.array([q['right'] for q in k]).T
    after = np.searchsorted(x0s, times, side='right')
    keyed = np.where(after == 0, y0s[0], y0s[-1])
    inside = (after > 0) & (after < len(k))
    i1 = after[inside]
    i0, t = i1 - 1, times[inside]
    x0, x1, x2, x3 = x0s[i0], rx[i0], lx[i1], x0s[i1]
    u = (t - x0) / (x3 - x0)
    for _ in range(8):  # Newton: the segment's time is a cubic in its parameter
        m = 1 - u
        x = m**3 * x0 + 3 * m * m * u * x1 + 3 * m * u * u * x2 + u**3 * x3
        slope = 3 * m * m * (x1 - x0) + 6 * m * u * (x2 - x1) + 3 * u * u * (x3 - x2)
        u = np.clip(u - (x - t) / slope, 0.0, 1.0)
    m = 1 - u
    keyed[inside] = m**3 * y0s[i0] + 3 * m * m * u * ry[i0] + 3 * m * u * u * ly[i1] + u**3 * y0s[i1]
    error = np.abs(keyed - truth)
    j = int(np.argmax(error))
    if error[j] > worst:
        worst, where = float(error[j]), (channel['name'], float(times[j]))
print(f"keys_as_written: {sys.argv[3]} words: worst distance from the curve at 1 kHz {worst:.7f} ({where[0]} at {where[1]:.3f} s)")
PY

#!/usr/bin/env bash
# Speed and memory of `rovis align` on one core: a recording of about 1 minute and one of about
# 10 minutes (espeak-ng's ro+f2 at 150 wpm saying the accuracy set's sentences over and over),
# timed with the reference synthesis, features, warp and outputs included.
#   benchmarks/align_speed.sh [build/bin/rovis]
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
rovis=${1:-$top/build/bin/rovis}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for minutes in 1 10; do
  # 108 words take about 50 s at 150 wpm with the commas' pauses.
  repeats=$(( minutes == 1 ? 1 : 12 ))
  text=$(/usr/bin/python3 -c "
import sys; sys.path.insert(0, '$top/benchmarks'); import align_accuracy as a
words = ' '.join(a.SENTENCES).split()
print(' '.join(words * $repeats + (words[:24] if $minutes == 1 else [])))")
  "$rovis" speak "$text" --voice ro+f2 --wpm 150 --wav "$work/voice.wav"
  seconds=$(soxi -D "$work/voice.wav")
  /usr/bin/time -f "%e %M" -o "$work/time" taskset -c 0 "$rovis" align "$work/voice.wav" "$text" --json "$work/out.json" --tracks "$work/tracks.json"
  read -r elapsed kilobytes < "$work/time"
  printf 'align_speed: %.1f s of audio (%d words) aligned in %.2f s on one core, peak memory %d MB\n' \
    "$seconds" "$(wc -w <<<"$text")" "$elapsed" $(( kilobytes / 1024 ))
done

#!/usr/bin/env bash
# Speed and memory of `rovis align` on one core: recordings of about 1, 10 and 60 minutes
# (espeak-ng's ro+f2 at 150 wpm saying the accuracy set's sentences over and over; the hour is the
# 10 minutes six times over, joined by sox), reading the file, the acoustic model's decoder
# (loading included), the landmarks and the JSON and tracks written.
#   benchmarks/align_speed.sh [build/bin/rovis] [minutes...]    (default: 1 10 60)
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
rovis=${1:-$top/build/bin/rovis}
shift || true
lengths=("${@:-1 10 60}")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
words_for() {  # the text of about $1 minutes
  /usr/bin/python3 -c "
import sys; sys.path.insert(0, '$top/benchmarks'); import align_accuracy as a
words = ' '.join(a.SENTENCES).split()
minutes = $1
# 108 words take about 50 s at 150 wpm with the commas' pauses.
print(' '.join(words * (1 if minutes == 1 else 12 * (minutes // 10)) + (words[:24] if minutes == 1 else [])))"
}
for minutes in ${lengths[*]}; do
  text=$(words_for "$minutes")
  if (( minutes >= 10 && minutes % 10 == 0 && minutes > 10 )); then
    [[ -f "$work/voice10.wav" ]] || "$rovis" speak "$(words_for 10)" --voice ro+f2 --wpm 150 --wav "$work/voice10.wav"
    parts=()
    for ((i = 0; i < minutes / 10; ++i)); do parts+=("$work/voice10.wav"); done
    sox "${parts[@]}" "$work/voice.wav"
  else
    "$rovis" speak "$text" --voice ro+f2 --wpm 150 --wav "$work/voice.wav"
    [[ $minutes == 10 ]] && cp "$work/voice.wav" "$work/voice10.wav"
  fi
  seconds=$(soxi -D "$work/voice.wav")
  /usr/bin/time -f "%e %M" -o "$work/time" taskset -c 0 "$rovis" align "$work/voice.wav" "$text" --json "$work/out.json" --tracks "$work/tracks.json"
  read -r elapsed kilobytes < "$work/time"
  printf 'align_speed: %.1f s of audio (%d words) aligned in %.2f s on one core, peak memory %d MB\n' \
    "$seconds" "$(wc -w <<<"$text")" "$elapsed" $(( kilobytes / 1024 ))
done

"""Accuracy of `rovis align` on a test set this script makes, with known truth.

Each sentence is spoken by espeak-ng (through `rovis speak`) in a voice variant and at a speed,
then degraded with sox (white noise at 15 dB SNR, or reverb). The truth is the synthesizer's own
word events for that rendering. `rovis align` times the text to the rendering with its default
reference voice (ro, 175 wpm), so the voice, the speed and the degradation all differ from what
it synthesizes. Beside it, the baseline the issue names: the words spread over the detected
speech span in proportion to their letter counts.

    /usr/bin/python3 benchmarks/align_accuracy.py [--rovis build/bin/rovis] [--quick] [--out DIR]
        [--check]   exit 1 unless the whole set meets the goal (median <= 20 ms, p90 <= 60 ms)

Prints one line per condition and the whole set: median and 90th percentile of the absolute
word-boundary error (every word's start and end), for the aligner and the baseline.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import wave

import numpy as np

# Sentences written for this set (not taken from any corpus): diphthongs, hiatus, final -i,
# clusters, numbers, and pauses at commas.
SENTENCES = [
    "Bună ziua, copii. Astăzi învățăm lupii și ochii.",
    "Seara, bunica ne citea povești despre zmei și împărați.",
    "Foaia de hârtie a zburat pe fereastră, până în grădină.",
    "În anul două mii douăzeci, școala avea trei sute de elevi.",
    "Vreau să-mi spui ce ai văzut ieri la muzeul satului.",
    "Ploaia de toamnă udă frunzele galbene din parc.",
    "Câinele vecinului latră la fiecare mașină care trece.",
    "Trenul spre Brașov pleacă la ora opt și un sfert.",
    "Ea a cumpărat pâine, lapte, brânză și două mere roșii.",
    "Muntele era acoperit de zăpadă, iar cerul era senin.",
    "Profesorul ne-a explicat cum se formează curcubeul.",
    "Dacă plouă mâine, rămânem acasă și jucăm șah.",
]
VOICES = ["ro+m3", "ro+f2", "ro+m1"]
SPEEDS = [130, 165, 200]
DEGRADATIONS = ["clean", "noise", "reverb"]


def read_wav(path):
    with wave.open(path) as w:
        data = np.frombuffer(w.readframes(w.getnframes()), dtype=np.int16).astype(np.float64) / 32768.0
        return data, w.getframerate()


def degrade(source, kind, target, workdir):
    if kind == "clean":
        os.replace(source, target)
        return
    if kind == "noise":  # white noise 15 dB below the speech's RMS
        speech, rate = read_wav(source)
        active = speech[np.abs(speech) > 1e-4]
        rms = float(np.sqrt(np.mean(active ** 2))) if len(active) else 0.1
        noise = os.path.join(workdir, "noise.wav")
        subprocess.run(["sox", "-n", "-r", str(rate), "-b", "16", "-c", "1", noise, "synth", f"{len(speech) / rate:.3f}",
                        "whitenoise", "vol", f"{rms * 10 ** (-15 / 20) * 1.73:.5f}"], check=True)
        subprocess.run(["sox", "-m", source, noise, target], check=True)
    elif kind == "reverb":  # a medium room
        subprocess.run(["sox", source, target, "reverb", "40", "50", "60"], check=True)


def speech_span(samples, rate):
    frame = rate // 100
    n = len(samples) // frame
    energy = 10 * np.log10(np.mean(samples[: n * frame].reshape(n, frame) ** 2, axis=1) + 1e-12)
    floor, loud = np.percentile(energy, 10), np.percentile(energy, 90)
    voiced = np.nonzero(energy > max(floor + 6, floor + 0.35 * (loud - floor), loud - 45))[0]
    return voiced[0] / 100.0, (voiced[-1] + 1) / 100.0


def proportional(words, span):
    letters = [max(1, len(w["text"])) for w in words]
    total, start = sum(letters), span[0]
    out = []
    for n in letters:
        end = start + (span[1] - span[0]) * n / total
        out.append((start, end))
        start = end
    return out


def boundary_errors(truth, guess):
    errors = []
    for t, (start, end) in zip(truth, guess):
        errors += [abs(t["start"] - start), abs(t["end"] - end)]
    return errors


def summary(errors):
    ms = np.array(errors) * 1000
    return float(np.median(ms)), float(np.percentile(ms, 90))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--rovis", default=os.path.join(os.path.dirname(__file__), "..", "build", "bin", "rovis"))
    parser.add_argument("--quick", action="store_true", help="4 sentences, 2 voices, 2 speeds: for the test lane")
    parser.add_argument("--check", action="store_true", help="exit 1 unless the whole set meets the goal")
    parser.add_argument("--method", default="acoustic", choices=("acoustic", "warp"))
    parser.add_argument("--out", help="keep the set here (default: a temporary folder)")
    args = parser.parse_args()
    sentences, voices, speeds = SENTENCES, VOICES, SPEEDS
    if args.quick:
        sentences, voices, speeds = SENTENCES[:4], VOICES[:2], [130, 200]
    workdir = args.out or tempfile.mkdtemp(prefix="rovis-align-")
    os.makedirs(workdir, exist_ok=True)
    rows, everything, baseline_all, failed = [], [], [], []
    for voice in voices:
        for wpm in speeds:
            for kind in DEGRADATIONS:
                errors, baseline = [], []
                for i, text in enumerate(sentences):
                    stem = os.path.join(workdir, f"{voice.replace('+', '_')}-{wpm}-{kind}-{i}")
                    raw, truth_path = stem + ".raw.wav", stem + ".truth.json"
                    subprocess.run([args.rovis, "speak", text, "--voice", voice, "--wpm", str(wpm), "--wav", raw, "--json", truth_path], check=True)
                    degrade(raw, kind, stem + ".wav", workdir)
                    result = subprocess.run([args.rovis, "align", stem + ".wav", text, "--method", args.method], check=True, capture_output=True, text=True)
                    truth = json.load(open(truth_path))["words"]
                    aligned = json.loads(result.stdout)["words"]
                    errors += boundary_errors(truth, [(w["start"], w["end"]) for w in aligned])
                    samples, rate = read_wav(stem + ".wav")
                    baseline += boundary_errors(truth, proportional(truth, speech_span(samples, rate)))
                median, p90 = summary(errors)
                base_median, base_p90 = summary(baseline)
                ok = median <= 20 and p90 <= 60
                if not ok:
                    failed.append(f"{voice} {wpm} {kind}")
                rows.append((voice, wpm, kind, median, p90, base_median, base_p90, len(errors), ok))
                everything += errors
                baseline_all += baseline
    print(f"align_accuracy: {len(sentences)} sentences; word boundaries (start and end of every word); ms")
    print(f"{'voice':8} {'wpm':>4} {'sound':7} {'median':>7} {'p90':>6}   {'baseline median':>15} {'p90':>6}  {'n':>4}")
    for voice, wpm, kind, median, p90, base_median, base_p90, n, ok in rows:
        print(f"{voice:8} {wpm:4d} {kind:7} {median:7.1f} {p90:6.1f}   {base_median:15.1f} {base_p90:6.1f}  {n:4d}{'' if ok else '  (misses the goal)'}")
    median, p90 = summary(everything)
    base_median, base_p90 = summary(baseline_all)
    print(f"{'all':8} {'':4} {'':7} {median:7.1f} {p90:6.1f}   {base_median:15.1f} {base_p90:6.1f}  {len(everything):4d}")
    if failed:
        print("align_accuracy: these conditions miss the goal (median <= 20 ms, p90 <= 60 ms): " + ", ".join(failed))
    if args.check and not (median <= 20 and p90 <= 60):
        print(f"align_accuracy: the whole set misses the goal: median {median:.1f} ms, p90 {p90:.1f} ms")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())

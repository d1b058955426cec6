"""rovis align on human Romanian speech: the development recordings of ../shared/data/ro/speech
(not shipped; never copied into the project) scored against their hand-placed word boundaries
(the shared .ref.tsv files and RoVis's own in benchmarks/speech_refs/), beside the letter-
proportional baseline, per utterance and overall; then wrong transcripts: each recording
aligned with another recording's text of similar length must be flagged, and with its own text
must not be.

    /usr/bin/python3 benchmarks/align_human.py [--rovis build/bin/rovis] [--speech DIR] [--method acoustic|warp]

Boundaries of quality clear or approx count (ambig and NA are left out), every word's start and
end. The baseline spreads the words over the detected speech span in proportion to their letters.
"""
import argparse
import glob
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from align_accuracy import proportional, speech_span  # noqa: E402

SCORED = ("clear", "approx")
WITHIN = 20  # ms: what a word's confidence promises for both of its edges


def read_refs(path):
    rows = []
    with open(path, encoding="utf-8") as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            start, end, word, qs, qe = line.rstrip("\n").split("\t")
            rows.append({"start": float(start), "end": float(end), "text": word, "qs": qs, "qe": qe})
    return rows


def read_samples(path, rate=16000):
    raw = subprocess.run(["sox", path, "-t", "raw", "-e", "float", "-b", "32", "-c", "1", "-r", str(rate), "-"],
                         capture_output=True, check=True).stdout
    return np.frombuffer(raw, dtype=np.float32), rate


def align(rovis, audio, text, method):
    with tempfile.TemporaryDirectory() as folder:
        out = os.path.join(folder, "a.json")
        run = subprocess.run([rovis, "align", audio, text, "--json", out, "--method", method], capture_output=True, text=True)
        if run.returncode != 0:
            raise RuntimeError(run.stderr)
        with open(out, encoding="utf-8") as f:
            return json.load(f), run.stderr


def errors(refs, words):
    out = []
    for ref, (start, end) in zip(refs, words):
        if ref["qs"] in SCORED:
            out.append(abs(ref["start"] - start))
        if ref["qe"] in SCORED:
            out.append(abs(ref["end"] - end))
    return np.array(out) * 1000


def summary(ms):
    return float(np.median(ms)), float(np.percentile(ms, 90))

def edge_rates(words, within=WITHIN):
    """(edges within `within` ms + 1) / (edges + 2) per edge kind, as boundary_confidence.tsv has them."""
    counts = {}
    for w in words:
        for kind, error in zip(w["kinds"], w["errors"]):
            if error is not None:
                hit, n = counts.get(kind, (0, 0))
                counts[kind] = (hit + (error <= within), n + 1)
    return {kind: ((hit + 1) / (n + 2), hit, n) for kind, (hit, n) in counts.items()}


def table_rates():
    rates = {}
    with open(os.path.join(HERE, "..", "cpp_core", "data", "boundary_confidence.tsv"), encoding="utf-8") as f:
        for line in f:
            if line.strip() and not line.startswith("#"):
                kind, rate = line.split("\t")[:2]
                rates[kind] = float(rate)
    return rates


def confidence_report(words):
    """How well a word's confidence predicts its error. A word's confidence is meant as the chance that
    both of its edges lie within 20 ms of the hand annotation; each utterance is scored with edge
    rates measured on the other utterances only (leave one out), so the check is not of a fit to
    itself."""
    print(f"align_human: edges within {WITHIN} ms by what placed them (all utterances; "
          "boundary_confidence.tsv should say about the same):")
    shipped = table_rates()
    for kind, (rate, hit, n) in sorted(edge_rates(words).items()):
        print(f"  {kind:9} {hit:3} of {n:3}: rate {rate:.2f} (the table: {shipped.get(kind, float('nan')):.2f})")
    both = [w for w in words if None not in w["errors"]]
    predicted, worst = [], []
    for w in both:
        others = edge_rates([v for v in words if v["utterance"] != w["utterance"]])
        # The shipped confidence with the table's edge rates replaced by the other utterances'.
        ratio = 1.0
        for kind in w["kinds"]:
            ratio *= others.get(kind, (shipped[kind],))[0] / shipped[kind]
        predicted.append(min(1.0, w["confidence"] * ratio))
        worst.append(max(w["errors"]))
    predicted, worst = np.array(predicted), np.array(worst)
    hit = worst <= WITHIN
    print(f"align_human: {len(both)} words with both edges scored; confidence (leave one utterance out) against what happened:")
    print(f"  {'confidence':>12} {'words':>5} {'mean':>5} {'both within 20 ms':>18} {'worst edge median':>18} {'p90':>5}")
    for lo, hi in ((0.0, 0.7), (0.7, 0.85), (0.85, 0.93), (0.93, 1.01)):
        band = (predicted >= lo) & (predicted < hi)
        if band.any():
            print(f"  {lo:5.2f}-{min(hi, 1.0):4.2f}   {band.sum():5} {predicted[band].mean():5.2f} {hit[band].mean():18.2f} "
                  f"{np.median(worst[band]):15.0f} ms {np.percentile(worst[band], 90):5.0f}")
    ranks = lambda v: np.argsort(np.argsort(v))
    rho = float(np.corrcoef(ranks(predicted), ranks(worst))[0, 1])
    brier = float(np.mean((predicted - hit) ** 2))
    constant = float(np.mean((hit.mean() - hit) ** 2))
    print(f"align_human: confidence against the worst edge's error: Spearman {rho:.2f} (negative: lower confidence, "
          f"larger error); Brier score {brier:.3f} against {constant:.3f} for one constant confidence")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--rovis", default=os.path.join(HERE, "..", "build", "bin", "rovis"))
    parser.add_argument("--speech", default=os.path.join(HERE, "..", "..", "shared", "data", "ro", "speech"))
    parser.add_argument("--method", default="acoustic", choices=("acoustic", "warp"))
    args = parser.parse_args()
    refs = {os.path.basename(p)[:-len(".ref.tsv")]: p for p in glob.glob(os.path.join(args.speech, "*.ref.tsv"))}
    refs.update({os.path.basename(p)[:-len(".ref.tsv")]: p for p in glob.glob(os.path.join(HERE, "speech_refs", "*.ref.tsv"))})
    if not refs:
        sys.exit(f"align_human: no references in {args.speech}")

    print(f"align_human: method {args.method}; word starts and ends (clear and approx), ms")
    print(f"{'utterance':12} {'median':>7} {'p90':>6}   {'baseline median':>15} {'p90':>6}  {'n':>3}  better")
    everything, baseline_all, worse, calibration = [], [], [], []
    for name in sorted(refs):
        truth = read_refs(refs[name])
        audio = os.path.join(args.speech, name + ".flac")
        with open(os.path.join(args.speech, name + ".txt"), encoding="utf-8") as f:
            text = f.read().strip()
        result, _ = align(args.rovis, audio, text, args.method)
        words = [(w["start"], w["end"]) for w in result["words"]]
        if len(words) != len(truth):
            print(f"{name}: {len(words)} words against {len(truth)} in the reference")
            continue
        mine = errors(truth, words)
        samples, rate = read_samples(audio)
        base = errors(truth, proportional(truth, speech_span(samples, rate)))
        m, p = summary(mine)
        bm, bp = summary(base)
        better = m < bm and p < bp
        if not better:
            worse.append(name)
        print(f"{name:12} {m:7.1f} {p:6.1f}   {bm:15.1f} {bp:6.1f}  {len(mine):3}  {'yes' if better else 'NO'}")
        everything += list(mine)
        baseline_all += list(base)
        for ref, w in zip(truth, result["words"]):
            edges = w.get("edges", ["junction", "junction"])
            calibration.append({"utterance": name, "confidence": w["confidence"], "kinds": edges,
                                "errors": [1000 * abs(ref["start"] - w["start"]) if ref["qs"] in SCORED else None,
                                           1000 * abs(ref["end"] - w["end"]) if ref["qe"] in SCORED else None]})
    m, p = summary(np.array(everything))
    bm, bp = summary(np.array(baseline_all))
    print(f"{'all':12} {m:7.1f} {p:6.1f}   {bm:15.1f} {bp:6.1f}  {len(everything):3}")
    print(f"align_human: median {m:.1f} ms, p90 {p:.1f} ms (goal 20 / 60), worst {max(everything):.0f} ms; baseline {bm:.1f} / {bp:.1f}; "
          f"worse than the baseline on: {', '.join(worse) or 'none'}")
    if args.method == "acoustic":
        confidence_report(calibration)

    # Near misses: one word of each referenced text swapped for another of the same length. Caught
    # when the text is flagged, or when the word's confidence is the text's lowest.
    caught = 0
    print("align_human: one word swapped (the word, its confidence, the lowest of the others):")
    for name in sorted(refs):
        with open(os.path.join(args.speech, name + ".txt"), encoding="utf-8") as f:
            words = f.read().strip().split()
        at = max(range(len(words)), key=lambda i: len(words[i].strip(".,!?;:")))  # the longest word
        swapped = list(words)
        swapped[at] = "morcovilor" if len(words[at]) > 7 else "nimeni"
        result, _ = align(args.rovis, os.path.join(args.speech, name + ".flac"), " ".join(swapped), args.method)
        confidences = [w["confidence"] for w in result["words"]]
        others = min(c for i, c in enumerate(confidences) if i != at)
        flagged = any("does not seem to say this text" in d for d in result["diagnostics"])
        lowest = confidences[at] < others
        caught += flagged or lowest
        print(f"  {name}: {words[at]} -> {swapped[at]}: {confidences[at]:.3f}, others from {others:.3f}"
              f"{'  (the text flagged)' if flagged else '' if lowest else '  (NOT the lowest)'}")
    print(f"align_human: a swapped word caught (the text flagged, or the word's confidence the lowest) in {caught} of {len(refs)}")

    # Wrong transcripts: each recording with the text of the one nearest in length.
    texts = {}
    for path in sorted(glob.glob(os.path.join(args.speech, "*.txt"))):
        with open(path, encoding="utf-8") as f:
            texts[os.path.basename(path)[:-4]] = f.read().strip()
    names = sorted(texts, key=lambda n: len(texts[n]))
    flagged_wrong = flagged_right = 0
    pairs = [(names[i], names[i + 1]) for i in range(0, min(len(names) - 1, 12), 2)][:6]
    print("align_human: wrong transcripts (recording <- text of similar length): flagged?  [fit]")
    for a, b in pairs:
        for audio_of, text_of in ((a, b), (a, a)):
            result, warnings = align(args.rovis, os.path.join(args.speech, audio_of + ".flac"), texts[text_of], args.method)
            flagged = any("does not seem to say this text" in d for d in result["diagnostics"])
            if text_of != audio_of:
                flagged_wrong += flagged
            else:
                flagged_right += flagged
            print(f"  {audio_of} <- {text_of}: {'flagged' if flagged else 'not flagged'}  [{result.get('fit', float('nan')):.2f}]")
    print(f"align_human: {flagged_wrong} of {len(pairs)} wrong transcripts flagged; {flagged_right} of {len(pairs)} right ones flagged")


if __name__ == "__main__":
    main()

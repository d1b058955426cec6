"""Draws a word's viseme dominance curves the way the paper's Fig. 11 and 12 do (cașalot,
leoaică): one line per viseme over time, with the phonemes marked along the top.

    PYTHONPATH=build/python /usr/bin/python3 examples/plot_dominance.py cașalot leoaică -o out/curves.png
"""
import argparse

import matplotlib

matplotlib.use("Agg")  # headless: write a file, never open a window
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import rovis  # noqa: E402


def plot_word(axes, word, fps=500.0):
    tracks = rovis.animate(word, blinks=False)
    weights = tracks.sample(fps)
    times = np.arange(weights.shape[0]) / fps
    colours = plt.get_cmap("tab20").colors  # the default cycle repeats after 10 visemes
    shown = [i for i, (name, group) in enumerate(zip(tracks.channels, tracks.groups))
             if group == "viseme" and weights[:, i].max() > 0.02]
    for n, index in enumerate(shown):
        axes.plot(times, weights[:, index], color=colours[n % len(colours)],
                  label=tracks.channels[index].removeprefix("viseme."))
    utterance = rovis.phonemize(word)
    for index, start, end in tracks.phonemes:
        axes.text((start + end) / 2, 1.04, utterance.phonemes[index].ipa, ha="center", fontsize=9)
    axes.set_title(word, loc="left")
    axes.set_ylim(0, 1.12)
    axes.set_xlabel("time (s)")
    axes.set_ylabel("weight")
    axes.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("words", nargs="*", default=["cașalot", "leoaică"])
    parser.add_argument("-o", "--output", default="dominance.png")
    args = parser.parse_args()
    figure, rows = plt.subplots(len(args.words), 1, figsize=(10, 3.2 * len(args.words)), squeeze=False)
    for axes, word in zip(rows[:, 0], args.words):
        plot_word(axes, word)
    figure.tight_layout()
    figure.savefig(args.output, dpi=110)
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()

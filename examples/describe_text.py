"""Use the RoVis core from plain Python (no Blender):

    PYTHONPATH=build/python /usr/bin/python3 examples/describe_text.py "Bună ziua!"
"""
import sys

import rovis


def main():
    text = " ".join(sys.argv[1:]) or "Ce mai faci?"
    try:
        letters = rovis.classify_letters(text)
    except rovis.InputError as error:
        print(error, file=sys.stderr)
        return 1
    print(f"RoVis {rovis.__version__}: {rovis.normalize_text(text).text}")
    for letter in letters:
        print(f"  {letter.begin:3}-{letter.end:<3} {letter.letter!r:5} {letter.letter_class}")
    # A viseme-like curve, sampled at 25 fps: rise 0-80 ms, hold to 110 ms, gone at 250 ms.
    track = rovis.Track("viseme.a", [rovis.Occurrence(0.0, 0.08, 0.11, 0.25, alpha=0.9)])
    channels, weights = rovis.sample_tracks([track], fps=25.0, duration=0.25)
    print(f"  {channels[0]} at 25 fps:", " ".join(f"{w:.2f}" for w in weights[:, 0]))
    return 0


if __name__ == "__main__":
    sys.exit(main())

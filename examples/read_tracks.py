#!/usr/bin/env python3
"""Read `rovis tracks` JSON with the standard library only, as an engine's importer would:

    build/bin/rovis tracks --keys "Bună ziua!" > speech.json
    /usr/bin/python3 examples/read_tracks.py speech.json 0.25 0.5

prints the clip's duration, then for each time (seconds; default the middle of the clip) the
strongest visemes and their weights. It reads both forms: `samples` (straight lines between
frames) and `--keys` (cubic Bezier segments between keys). examples/read_tracks.mjs does the
same in JavaScript. The schema is in docs/tracks.md.
"""
import argparse
import json
import sys

FORMAT = "rovis.tracks"
VERSION = 1  # the version this reader was written for; another one may mean other things


class FormatError(Exception):
    pass


def check_format(doc):
    if not isinstance(doc, dict) or doc.get("format") != FORMAT:
        raise FormatError(f'not a {FORMAT} document (no "format": "{FORMAT}")')
    if doc.get("version") != VERSION:
        raise FormatError(f"{FORMAT} version {doc.get('version')} is unknown to this reader, "
                          f"which reads version {VERSION}: use a reader for that version")


def bezier(p0, p1, p2, p3, u):
    v = 1.0 - u
    return v * v * v * p0 + 3.0 * v * v * u * p1 + 3.0 * v * u * u * p2 + u * u * u * p3


def segment_at(k0, k1, t):
    # Time is itself a cubic in the curve's parameter u; RoVis keeps each handle between its two
    # keys, so time rises with u and bisection finds the u where it equals t.
    x0, x1, x2, x3 = k0["time"], k0["right"][0], k1["left"][0], k1["time"]
    lo, hi = 0.0, 1.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if bezier(x0, x1, x2, x3, mid) < t:
            lo = mid
        else:
            hi = mid
    return bezier(k0["value"], k0["right"][1], k1["left"][1], k1["value"], 0.5 * (lo + hi))


def keys_at(keys, t):
    # Constant before the first key and after the last; a channel without keys never moves.
    if not keys:
        return 0.0
    if t <= keys[0]["time"]:
        return keys[0]["value"]
    if t >= keys[-1]["time"]:
        return keys[-1]["value"]
    k = 0
    while keys[k + 1]["time"] <= t:
        k += 1
    return segment_at(keys[k], keys[k + 1], t)


def samples_at(samples, fps, t):
    if len(samples) == 1:
        return samples[0]
    x = min(max(t * fps, 0.0), len(samples) - 1.0)
    i = min(int(x), len(samples) - 2)
    return samples[i] + (x - i) * (samples[i + 1] - samples[i])


def weight_at(channel, fps, t):
    if "keys" in channel:
        return keys_at(channel["keys"], t)
    return samples_at(channel["samples"], fps, t)


def strongest_visemes(doc, t, top):
    weights = [(c["name"], weight_at(c, doc["fps"], t)) for c in doc["channels"] if c["group"] == "viseme"]
    return sorted(weights, key=lambda named: -named[1])[:top]  # stable: ties keep the file's order


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("file", help="the JSON of `rovis tracks` (samples or --keys), - for stdin")
    parser.add_argument("times", nargs="*", type=float, help="seconds (default: the middle of the clip)")
    parser.add_argument("--top", type=int, default=3, help="how many visemes to print (default 3)")
    args = parser.parse_args(argv)
    try:
        with (sys.stdin if args.file == "-" else open(args.file, encoding="utf-8")) as f:
            doc = json.load(f)
        check_format(doc)
    except (OSError, ValueError, FormatError) as error:
        print(f"read_tracks.py: {args.file}: {error}", file=sys.stderr)
        return 1
    form = "keys" if any("keys" in c for c in doc["channels"]) else "samples"
    print(f"duration: {doc['duration']:.3f} s ({FORMAT} {doc['version']}, {form}, {doc['fps']:g} fps)")
    for t in args.times or [doc["duration"] / 2]:
        weights = ", ".join(f"{name} {w:.4f}" for name, w in strongest_visemes(doc, t, args.top))
        print(f"at {t:.3f} s: {weights}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

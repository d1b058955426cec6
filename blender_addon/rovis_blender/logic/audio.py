"""Sound timing without Blender: which markers are RoVis's, markers to labels and words to
markers. bpy-free, tested with plain pytest (tests/addon/test_logic.py)."""
from .hidden import marker_name

SOURCES = (
    ("NONE", "Text only", "The engine's own Romanian timing, at the speech rate"),
    ("VOICE", "Synthesized voice", "espeak-ng says the text; its sound goes in the sequencer at the start frame"),
    ("STRIP", "Sound strip", "A recording in the sequencer: the text is aligned to it"),
    ("FILE", "Sound file", "A recording on disk (WAV, FLAC, Ogg...): the text is aligned to it and it joins the sequencer"),
    ("LABELS", "Label file", "Word or phrase times from Audacity labels, a Praat TextGrid, SRT or VTT subtitles"),
    ("MARKERS", "Timeline markers", "Word times from the timeline's markers, each named by its word"),
)


def marker_labels(markers, frame_start, fps):
    """(start, -1, word) labels from (frame, name) markers at or after `frame_start`, in time
    order: each runs until the next one starts."""
    if fps <= 0:
        raise ValueError("fps must be positive")
    chosen = sorted((frame, name) for frame, name in markers if frame >= frame_start and name.strip())
    if not chosen:
        raise ValueError(f"no timeline markers from frame {frame_start}: name a marker after each word where it starts")
    return [((frame - frame_start) / fps, -1.0, name) for frame, name in chosen]


def word_markers(words, frame_start, fps, hidden=False):
    """(name, frame) for each word's start: a marker per word, on the nearest frame; named by
    its number (#1, #2...) when the text is `hidden`."""
    return [(marker_name(i) if hidden else w["text"], int(round(frame_start + w["start"] * fps))) for i, w in enumerate(words)]


def ours(markers, made):
    """The markers of `markers` ((name, frame) pairs) that RoVis made before (`made`), and that
    the user has not renamed or moved since: only these may be replaced."""
    made = {(name, frame) for name, frame in made}
    return [m for m in markers if m in made]


def encode_made(pairs):
    """RoVis's markers as one string for a scene property (names may hold any character but tab and newline)."""
    return "\n".join(f"{frame}\t{name}" for name, frame in pairs)


def decode_made(text):
    pairs = []
    for line in text.splitlines():
        frame, _, name = line.partition("\t")
        if frame.lstrip("-").isdigit():
            pairs.append((name, int(frame)))
    return pairs

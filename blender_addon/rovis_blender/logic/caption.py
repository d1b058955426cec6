"""Captions for lip-reading practice: the word or syllable being said at a time. bpy-free."""
import bisect

MODES = ("NONE", "WORD", "SYLLABLE")


def caption_timeline(tracks, text, mode):
    """[(start, end, caption)] in seconds, from the tracks' timeline. Words are shown as
    written (their span of `text`), syllables as said."""
    if mode == "NONE":
        return []
    timeline = tracks.timeline
    if mode == "WORD":
        return [(w["start"], w["end"], text[slice(*w["span"])]) for w in timeline["words"]]
    if mode == "SYLLABLE":
        return [(s["start"], s["end"], s["text"]) for s in timeline["syllables"]]
    raise ValueError(f"caption mode must be one of {', '.join(MODES)}, not {mode!r}")


def caption_at(entries, seconds):
    """The caption at `seconds`: the last entry that has started and not ended, else ''."""
    starts = [e[0] for e in entries]
    i = bisect.bisect_right(starts, seconds) - 1
    if i >= 0 and seconds <= entries[i][1]:
        return entries[i][2]
    return ""

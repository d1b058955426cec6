"""Captions for lip-reading practice: the word or syllable being said at a time. bpy-free."""
import bisect
import json
import math

MODES = ("NONE", "WORD", "SYLLABLE")

# Blender 3.4's built-in font has no ă, ș, ț: "Bună" would read "Bun". These have them: the
# DejaVu Sans a release carries in fonts/, then the system's own, bold first.
_SYSTEM_FONTS = {
    "linux": ("/usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf", "/usr/share/fonts/TTF/DejaVuSans-Bold.ttf",
              "/usr/share/fonts/dejavu-sans-fonts/DejaVuSans-Bold.ttf", "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"),
    "darwin": ("/System/Library/Fonts/Supplemental/Arial Bold.ttf", "/Library/Fonts/Arial Bold.ttf",
               "/System/Library/Fonts/Supplemental/Arial.ttf"),
    "win32": ("segoeuib.ttf", "arialbd.ttf", "segoeui.ttf", "arial.ttf"),  # in %WINDIR%\Fonts
}


def romanian_font_candidates(addon_folder, sys_platform, windows_folder="C:\\Windows"):
    """The font files to try for captions, in order, on the system `sys_platform` names."""
    import ntpath
    import posixpath

    join = ntpath.join if sys_platform == "win32" else posixpath.join
    bundled = [join(addon_folder, "fonts", "DejaVuSans-Bold.ttf")]
    system = "linux" if sys_platform.startswith("linux") else sys_platform
    found = _SYSTEM_FONTS.get(system, _SYSTEM_FONTS["linux"])
    if system == "win32":
        found = tuple(ntpath.join(windows_folder, "Fonts", name) for name in found)
    return bundled + list(found)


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


def parse_stored(stored):
    """(start frame, fps, display, entries) from the scene's stored caption (a JSON string that
    set_caption wrote), or None for anything else: a caption that a script, an old file or a
    hand edit broke must not raise on every frame change."""
    if not isinstance(stored, str) or not stored:
        return None
    try:
        data = json.loads(stored)
    except ValueError:
        return None
    if not isinstance(data, dict):
        return None
    start, fps, entries = data.get("start"), data.get("fps"), data.get("entries")
    if not all(isinstance(n, (int, float)) and not isinstance(n, bool) and math.isfinite(n) for n in (start, fps)) or not fps > 0:
        return None
    if not isinstance(entries, list):
        return None
    good = []
    for entry in entries:
        if not (isinstance(entry, list) and len(entry) == 3 and isinstance(entry[2], str)
                and all(isinstance(t, (int, float)) and not isinstance(t, bool) for t in entry[:2])):
            return None
        good.append(tuple(entry))
    good.sort(key=lambda e: e[0])
    display = data.get("display", "OBJECT")
    return start, fps, display if display in ("OVERLAY", "OBJECT") else "OBJECT", good

"""Hidden-text mode (lip-reading practice): what RoVis shows must never give the words away.
bpy-free."""
import re

HIDDEN = "•••"
_WORD = re.compile(r"\w+")
_PLACE = re.compile(r"^(\d+):(\d+)\b")  # the core's notes on the text start with line:column


def redact(message, text):
    """`message` as it may show while `text` is hidden: a note at a place in the text (it quotes
    the text there) gives only the place; elsewhere every word of `text` (whole words, any case)
    becomes dots. For errors, warnings and reports."""
    place = _PLACE.match(message)
    if place:
        return f"{place.group(1)}:{place.group(2)}: a note on the hidden text (not shown)"
    words = {w.casefold() for w in _WORD.findall(text or "")}
    if not words:
        return message
    return _WORD.sub(lambda m: HIDDEN if m.group(0).casefold() in words else m.group(0), message)


def marker_name(index):
    """A hidden word's timeline marker: its number (1, 2...), never the word."""
    return f"#{index + 1}"

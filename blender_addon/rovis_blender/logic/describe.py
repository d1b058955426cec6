"""What the core makes of a text, in a form both the demo and the operator can show."""
from dataclasses import dataclass, field


@dataclass
class TextSummary:
    core_version: str
    normalized: str
    vowels: int = 0
    consonants: int = 0
    other: int = 0
    letters: list = field(default_factory=list)  # (letter, class, begin, end)


def describe_text(core, text):
    """Runs the core's current stages on `text`. Raises core.InputError for unreadable text."""
    normalized = core.normalize_text(text)
    summary = TextSummary(core_version=core.__version__, normalized=normalized.text)
    for letter in core.classify_letters(text):
        summary.letters.append((letter.letter, letter.letter_class, letter.begin, letter.end))
        if letter.letter_class == "vowel":
            summary.vowels += 1
        elif letter.letter_class == "consonant":
            summary.consonants += 1
        else:
            summary.other += 1
    return summary


def format_summary(summary):
    """A few lines for a terminal or a Blender report; the first line stands alone."""
    lines = [
        f"RoVis {summary.core_version}: {summary.vowels} vowels, {summary.consonants} consonants, "
        f"{summary.other} other characters",
        f"normalized: {summary.normalized}",
    ]
    classes = {"vowel": "V", "consonant": "C", "other": "."}
    lines.append("classes:    " + "".join(classes[c] for _, c, _, _ in summary.letters))
    return "\n".join(lines)

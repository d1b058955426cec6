"""What the core makes of a text, in a form both the demo and the operator can show."""
from dataclasses import dataclass, field


@dataclass
class TextSummary:
    core_version: str
    normalized: str
    words: list = field(default_factory=list)    # (text, syllables "ca-să", ipa "k a s ə")
    events: list = field(default_factory=list)   # readable strings: "pause 0.45 s (question)"
    warnings: list = field(default_factory=list)  # "1:7 skipped a non-speech symbol: ..."
    vowels: int = 0
    semivowels: int = 0
    consonants: int = 0


def describe_text(core, text):
    """Runs the core's front end on `text`. Raises core.InputError for unreadable text."""
    utterance = core.phonemize(text)
    summary = TextSummary(core_version=core.__version__, normalized=core.normalize_text(text).text)
    for word in utterance.words:
        summary.words.append((word.text, "-".join(word.syllables), word.ipa))
        for phoneme in word.phonemes:
            if phoneme.phoneme_class == "vowel":
                summary.vowels += 1
            elif phoneme.phoneme_class == "semivowel":
                summary.semivowels += 1
            else:
                summary.consonants += 1
    for event in utterance.events:
        if event.kind == "pause":
            cue = "" if event.cue == "none" else f" ({event.cue})"
            summary.events.append(f"pause {event.seconds:g} s{cue}")
        elif event.kind == "emotion_start":
            summary.events.append(f"{event.emotion} starts ({event.intensity:g})")
        else:
            summary.events.append(f"{event.emotion} ends")
    summary.warnings = [f"{d.line}:{d.column} {d.message}" for d in utterance.diagnostics]
    return summary


def format_summary(summary):
    """A few lines for a terminal or a Blender report; the first line stands alone."""
    lines = [
        f"RoVis {summary.core_version}: {len(summary.words)} words, {summary.vowels} vowels, "
        f"{summary.semivowels} semivowels, {summary.consonants} consonants",
        f"normalized: {summary.normalized}",
        "syllables:  " + " ".join(s for _, s, _ in summary.words),
        "phonemes:   " + " | ".join(ipa for _, _, ipa in summary.words),
    ]
    if summary.events:
        lines.append("events:     " + "; ".join(summary.events))
    lines += [f"warning:    {w}" for w in summary.warnings]
    return "\n".join(lines)

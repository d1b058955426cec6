"""RoVis: Romanian text to visual speech.

The public API of the native core. Import this package, never ``rovis._rovis`` directly.
"""
from ._rovis import (
    DataError,
    Error,
    InputError,
    Letter,
    NormalizedText,
    Occurrence,
    TextUnit,
    Track,
    __version__,
    blend_shapes,
    classify_letters,
    dominance,
    letters_to_json,
    normalize_text,
    sample_tracks,
)

__all__ = [
    "DataError",
    "Error",
    "InputError",
    "Letter",
    "NormalizedText",
    "Occurrence",
    "TextUnit",
    "Track",
    "__version__",
    "blend_shapes",
    "classify_letters",
    "dominance",
    "letters_to_json",
    "normalize_text",
    "sample_tracks",
]

"""The `rovis` package as a Python user sees it: names, errors, arrays."""
import json

import numpy as np
import pytest

import rovis


def test_package_reexports_its_whole_api():
    for name in rovis.__all__:
        assert hasattr(rovis, name), name
    assert rovis.__version__.count(".") == 2


def test_input_error_is_a_value_error_with_a_position():
    with pytest.raises(rovis.InputError) as caught:
        # bytes reach the decoder as they are, as text read from a file in binary would.
        rovis.normalize_text(b"ab\n\xff")
    error = caught.value
    assert isinstance(error, ValueError) and isinstance(error, rovis.Error)
    assert (error.line, error.column, error.byte) == (2, 1, 3)
    assert "byte 3" in str(error)


def test_normalize_text_composes_and_keeps_spans():
    text = rovis.normalize_text("Ma\u0306r şi")
    assert text.text == "Măr și"
    assert (text.units[1].char, text.units[1].begin, text.units[1].end) == ("ă", 1, 3)


def test_classify_letters_and_json_agree():
    letters = rovis.classify_letters("Ță 1")
    assert [l.letter_class for l in letters] == ["consonant", "vowel", "other", "other"]
    doc = json.loads(rovis.letters_to_json("Ță 1"))
    assert [d["letter"] for d in doc] == ["ț", "ă", " ", "1"]


def test_occurrence_rejects_knots_out_of_order():
    with pytest.raises(rovis.Error):
        rovis.Occurrence(0.3, 0.2, 0.4, 0.5)


def test_sample_tracks_returns_frames_by_channels():
    track = rovis.Track("viseme.m", [rovis.Occurrence(0.0, 0.05, 0.1, 0.2, alpha=0.9)])
    channels, weights = rovis.sample_tracks([track], fps=25.0, duration=0.2)
    assert channels == ["viseme.m"]
    assert weights.shape == (6, 1) and weights.dtype == np.float32
    assert weights[2, 0] == pytest.approx(0.9)
    assert weights[5, 0] == pytest.approx(0.0, abs=1e-6)
    assert rovis.dominance(track.occurrences[0], 0.07) == pytest.approx(0.9)


def test_blend_shapes_matches_equation_4():
    basis = np.zeros((3, 3), dtype=np.float32)
    targets = np.stack([np.ones((3, 3)), np.eye(3)]).astype(np.float64)  # float64 is cast
    result = rovis.blend_shapes(basis, targets, [0.5, 1.0])
    np.testing.assert_allclose(result, 0.5 + np.eye(3))


def test_blend_shapes_names_the_bad_argument():
    with pytest.raises(ValueError, match="targets must have shape"):
        rovis.blend_shapes(np.zeros((3, 3)), np.zeros((1, 4, 3)), [1.0])


def test_phonemize_returns_words_syllables_and_phonemes():
    u = rovis.phonemize("Croitorul coase.")
    first = u.words[0]
    assert first.text == "croitorul"
    assert first.syllables == ["cro", "i", "to", "rul"]
    assert [p.phoneme_class for p in first.phonemes[:3]] == ["consonant", "consonant", "vowel"]
    assert (first.begin, first.end) == (0, 9)
    pause = u.phonemes[-1]
    assert (pause.phoneme_class, pause.cue) == ("pause", "sentence")


def test_phonemize_reports_events_and_skipped_symbols():
    u = rovis.phonemize("<trist 0.5> Azi a plouat <trist> 😀")
    kinds = [(e.kind, e.emotion) for e in u.events]
    assert kinds == [("emotion_start", "sad"), ("emotion_end", "sad")]
    assert u.events[0].intensity == pytest.approx(0.5)
    assert len(u.diagnostics) == 1 and u.diagnostics[0].column == 34


def test_phonemize_errors_carry_line_and_column():
    with pytest.raises(rovis.InputError) as caught:
        rovis.phonemize("Bună ziua\nși <trsit> acum")
    assert (caught.value.line, caught.value.column) == (2, 4)
    assert "did you mean <trist>?" in str(caught.value)


def test_utterance_json_matches_the_objects():
    u = rovis.phonemize("Bună ziua!")
    doc = json.loads(u.to_json())
    assert [w["syllables"] for w in doc["words"]] == [w.syllables for w in u.words]
    assert doc["events"][0]["cue"] == "exclamation"


def test_animate_returns_tracks_with_a_zero_copy_sample_matrix():
    tracks = rovis.animate("<vesel> Bună ziua! <vesel>")
    weights = tracks.sample(24.0)
    assert weights.dtype == np.float32 and not weights.flags["OWNDATA"]
    assert weights.shape == (int(tracks.duration * 24 + 1e-9) + 1, len(tracks.channels))
    happy = tracks.channels.index("emotion.vesel")
    assert weights[:, happy].max() == pytest.approx(1.0)
    visemes = [i for i, g in enumerate(tracks.groups) if g == "viseme"]
    assert (weights[:, visemes].sum(axis=1) <= 1.0 + 1e-5).all()
    assert [w for w, _, _ in tracks.words] == [0, 1]
    # Captions need what is said and where it is written: "<vesel> " is 8 characters before "Bună".
    timeline, text = tracks.timeline, "<vesel> Bună ziua! <vesel>"
    assert [(w["text"], text[slice(*w["span"])]) for w in timeline["words"]] == [("bună", "Bună"), ("ziua", "ziua")]
    assert [s["text"] for s in timeline["syllables"]] == ["bu", "nă", "zi", "ua"]
    assert [s["word"] for s in timeline["syllables"]] == [0, 0, 1, 1]
    assert all(w["start"] < w["end"] for w in timeline["words"] + timeline["syllables"])


def test_animate_settings_and_their_errors():
    slow, fast = rovis.animate("mama", rate=0.5), rovis.animate("mama", rate=2.0)
    assert slow.duration > fast.duration
    calm = rovis.animate("<trist> da <trist>", emotion_intensity=0.0, blinks=False)
    assert calm.occurrences("emotion.trist") == [] and calm.occurrences("eyes.blink") == []
    assert [o.t1 for o in rovis.animate("Bună ziua, ce mai faci tu azi?", seed=5).occurrences("eyes.blink")] == \
        [o.t1 for o in rovis.animate("Bună ziua, ce mai faci tu azi?", seed=5).occurrences("eyes.blink")]
    with pytest.raises(rovis.Error, match="speech rate"):
        rovis.animate("mama", rate=0)
    with pytest.raises(rovis.Error, match="use paper or cohen-massaro"):
        rovis.animate("mama", model="jali")
    cohen = rovis.animate("mama", model="cohen-massaro").sample(100.0)
    assert cohen[:, rovis.animate("mama").channels.index("viseme.p_b_m")].max() < 0.9
    with pytest.raises(KeyError):
        calm.occurrences("viseme.nope")

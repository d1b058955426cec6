"""Timing to a sound from Python: rovis.speak, rovis.align, label files, and the engine following
the times. The recordings are espeak-ng's own, in another voice, so their events are the truth."""
import json

import numpy as np
import pytest

import rovis

TEXT = "Bună ziua, copii. Astăzi învățăm lupii și ochii."


def word_errors(truth, guess):
    return [abs(t[k] - g[k]) for t, g in zip(truth.words, guess.words) for k in ("start", "end")]


def test_speak_gives_samples_and_the_synthesizers_timing():
    samples, rate, timing = rovis.speak(TEXT, voice="ro+f2", words_per_minute=150)
    assert rate == 22050 and samples.dtype == np.float32 and samples.ndim == 1
    assert abs(len(samples) / rate - timing.duration) < 0.01
    assert [w["text"] for w in timing.words] == ["bună", "ziua", "copii", "astăzi", "învățăm", "lupii", "și", "ochii"]
    assert all(w["start"] < w["end"] for w in timing.words)
    assert all(w["confidence"] == 1.0 for w in timing.words)
    assert timing.phonemes[0][0] == "b" and any(p[0] == "_" for p in timing.phonemes), "the comma's pause is a phoneme"


def test_align_follows_a_recording_from_a_file_or_samples(tmp_path):
    samples, rate, truth = rovis.speak(TEXT, voice="ro+m3", words_per_minute=140)
    path = tmp_path / "voice.wav"
    rovis.write_wav(str(path), samples, rate)
    from_file = rovis.align(str(path), TEXT, method="warp")
    from_samples = rovis.align(samples, TEXT, rate=rate, method="warp")
    for timing in (from_file, from_samples):
        errors = sorted(word_errors(truth, timing))
        assert errors[len(errors) // 2] <= 0.020 and errors[int(0.9 * (len(errors) - 1))] <= 0.060
        assert timing.diagnostics == []
    # The default, made for human voices (an English model used across languages), on a female
    # espeak-ng voice; on ro+m3 it places words 34 ms off at the median (docs/audio.md).
    samples, rate, truth = rovis.speak(TEXT, voice="ro+f2", words_per_minute=150)
    acoustic = rovis.align(samples, TEXT, rate=rate)
    errors = sorted(word_errors(truth, acoustic))
    assert errors[len(errors) // 2] <= 0.020 and errors[int(0.9 * (len(errors) - 1))] <= 0.100
    assert acoustic.diagnostics == []
    assert '"method":"acoustic"' in acoustic.to_json().replace(" ", "").replace("\n", "")
    # Each word says what placed its edges, in Python and in the JSON, and its confidence is no
    # more than those edges promise (boundary_confidence.tsv: a landmark 0.98).
    kinds = {"landmark", "junction", "pause"}
    assert all(set(w["edges"]) <= kinds and 0.0 < w["confidence"] <= 0.98 ** 2 + 1e-9 for w in acoustic.words)
    assert acoustic.words[0]["edges"][0] == "pause" and "landmark" in {k for w in acoustic.words for k in w["edges"]}
    assert [tuple(w["edges"]) for w in json.loads(acoustic.to_json())["words"]] == [w["edges"] for w in acoustic.words]
    with pytest.raises(ValueError, match="method must be"):
        rovis.align(samples, TEXT, rate=rate, method="guess")


def test_the_engine_follows_a_timing_and_refuses_one_for_another_text():
    samples, rate, truth = rovis.speak(TEXT, voice="ro+f2", words_per_minute=130)
    timing = rovis.align(samples, TEXT, rate=rate)
    tracks = rovis.animate(TEXT, timing=timing)
    assert tracks.duration >= timing.words[-1]["end"]
    words = json.loads(timing.to_json())["words"]
    # The timeline's phonemes start where the timing says.
    starts = {index: start for index, start, _ in tracks.phonemes}
    assert abs(starts[0] - timing.phonemes[0][1]) < 1e-9
    slower = rovis.animate(TEXT)
    assert abs(tracks.duration - slower.duration) > 0.2, "130 wpm is not the engine's own pace"
    with pytest.raises(ValueError, match="another text"):
        rovis.animate("Alt text", timing=timing)
    assert words[0]["text"] == "bună"


def test_timings_round_trip_through_json_textgrid_and_audacity(tmp_path):
    _, _, timing = rovis.speak(TEXT)
    again = rovis.timing_from_json(timing.to_json(), TEXT)
    assert again.words == timing.words and again.phonemes == timing.phonemes
    with pytest.raises(rovis.DataError):
        rovis.timing_from_json(timing.to_json(), "Bună ziua")
    for name, content in (("voice.TextGrid", timing.to_textgrid()), ("voice.txt", timing.to_audacity()),
                          ("voice.json", timing.to_json())):
        (tmp_path / name).write_text(content, encoding="utf-8")
        read = rovis.read_timing(str(tmp_path / name), TEXT)
        for a, b in zip(read.words, timing.words):
            assert abs(a["start"] - b["start"]) < 1e-3 and abs(a["end"] - b["end"]) < 1e-3, name


def test_subtitles_and_markers_time_whole_phrases(tmp_path):
    (tmp_path / "clip.srt").write_text("1\n00:00:01,000 --> 00:00:03,000\nBună ziua, copii.\n\n"
                                       "2\n00:00:04,000 --> 00:00:07,000\nAstăzi învățăm lupii și ochii.\n", encoding="utf-8")
    timing = rovis.read_timing(str(tmp_path / "clip.srt"), TEXT)
    assert timing.words[0]["start"] == 1.0 and abs(timing.words[2]["end"] - 3.0) < 1e-9
    assert timing.words[3]["start"] == 4.0 and abs(timing.words[-1]["end"] - 7.0) < 1e-9
    markers = rovis.timing_from_labels([(0.5, -1.0, "bună"), (0.9, -1.0, "ziua"), (1.6, 2.0, "copii")], "Bună ziua, copii.")
    assert [(w["start"], w["end"]) for w in markers.words] == [(0.5, 0.9), (0.9, 1.6), (1.6, 2.0)]


def test_bad_audio_and_labels_get_clear_errors(tmp_path):
    with pytest.raises(rovis.Error, match="cannot read the audio file"):
        rovis.align(str(tmp_path / "missing.wav"), TEXT)
    with pytest.raises(rovis.Error, match="no speech"):
        rovis.align(np.zeros(16000, np.float32), TEXT, rate=16000)
    with pytest.raises(rovis.Error, match="sample rate"):
        rovis.align(np.zeros(1000, np.float32), TEXT, rate=1000)
    (tmp_path / "bad.txt").write_text("0.1\t0.2\tbună\nnot-a-time\t1\tziua\n", encoding="utf-8")
    with pytest.raises(rovis.DataError) as caught:
        rovis.read_timing(str(tmp_path / "bad.txt"), TEXT)
    assert caught.value.line == 2 and caught.value.file == "bad.txt"
    with pytest.raises(rovis.Error, match="unknown label format"):
        rovis.read_timing(str(tmp_path / "clip.doc"), TEXT)

"""Determinism (issue 17): rovis.speak and rovis.align give the same result on every call in one
process, whatever was said before, and the same as the CLI, which is a fresh process each time.
espeak-ng 1.51 carries state from one synthesis to the next (docs/audio.md), so the first call
used to differ from the later ones by a few samples and about a millisecond of word time."""
import os
import subprocess

import numpy as np
import pytest

import rovis

TEXT = "Bună ziua, copii. Astăzi mergem la școală."
OTHER = "Seara, bunica ne citea povești despre zmei."
CLI = os.environ.get("ROVIS_CLI", os.path.join(os.path.dirname(__file__), "..", "..", "build", "bin", "rovis"))


def spoken(text, **voice):
    samples, rate, timing = rovis.speak(text, **voice)
    return samples, rate, timing.to_json()


def assert_same_sound(a, b, which):
    (samples_a, rate_a, json_a), (samples_b, rate_b, json_b) = a, b
    assert rate_a == rate_b, which
    assert len(samples_a) == len(samples_b), f"{which}: {len(samples_a)} samples against {len(samples_b)}"
    differing = np.flatnonzero(samples_a != samples_b)
    assert differing.size == 0, f"{which}: {differing.size} samples differ, the first at {differing[0]}"
    assert json_a == json_b, f"{which}: the timing differs"


def test_speak_gives_the_same_sound_and_timing_on_every_call():
    first = spoken(TEXT)
    assert_same_sound(first, spoken(TEXT), "the second call")
    spoken(OTHER, voice="ro+f2", words_per_minute=150)  # another text and voice in between
    assert_same_sound(first, spoken(TEXT), "the third call, after another text and voice")
    f2 = spoken(TEXT, voice="ro+f2", words_per_minute=150)
    assert_same_sound(f2, spoken(TEXT, voice="ro+f2", words_per_minute=150), "ro+f2 at 150 wpm, twice")


def test_speak_is_the_same_as_the_cli(tmp_path):
    if not os.path.exists(CLI):
        pytest.skip(f"no CLI at {CLI}")
    spoken(OTHER)  # this process has spoken before; the CLI never has
    samples, rate, timing = rovis.speak(TEXT)
    subprocess.run([CLI, "speak", TEXT, "--wav", str(tmp_path / "cli.wav"), "--json", str(tmp_path / "cli.json")],
                   check=True, capture_output=True, timeout=60)
    rovis.write_wav(str(tmp_path / "here.wav"), samples, rate)
    assert (tmp_path / "here.wav").read_bytes() == (tmp_path / "cli.wav").read_bytes(), "the samples differ from the CLI's"
    assert timing.to_json().strip() == (tmp_path / "cli.json").read_text().strip(), "the timing differs from the CLI's"


@pytest.fixture(scope="module")
def recording(tmp_path_factory):
    # ro+f2: the English acoustic model keeps its path on this voice (on ro+m3 it falls back to
    # the warp, docs/audio.md), so each method below is the one named.
    samples, rate, _ = rovis.speak(TEXT, voice="ro+f2", words_per_minute=150)
    path = tmp_path_factory.mktemp("determinism") / "voice.wav"
    rovis.write_wav(str(path), samples, rate)
    return path


@pytest.mark.parametrize("method", ["acoustic", "warp"])
def test_align_gives_the_same_timing_on_every_call(recording, method):
    # The warp synthesizes its reference voice on every call; the acoustic aligner does not.
    first = rovis.align(str(recording), TEXT, method=method).to_json()
    assert f'"method": "{method}"' in first
    assert rovis.align(str(recording), TEXT, method=method).to_json() == first, "the second call"
    spoken(OTHER, voice="ro+f2")
    assert rovis.align(str(recording), TEXT, method=method).to_json() == first, "after another synthesis"
    if os.path.exists(CLI):
        cli = subprocess.run([CLI, "align", str(recording), TEXT, "--method", method],
                             check=True, capture_output=True, text=True, timeout=120)
        assert cli.stdout.strip() == first.strip(), "the CLI's alignment differs"

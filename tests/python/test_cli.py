"""build/bin/rovis as the accuracy scripts and users call it."""
import json
import os
import subprocess

CLI = os.environ.get("ROVIS_CLI", "build/bin/rovis")


def run(*args, stdin=""):
    return subprocess.run([CLI, *args], input=stdin, capture_output=True, text=True)


def test_version_and_help():
    assert run("--version").stdout.startswith("rovis ")
    assert "phonemize" in run("--help").stdout


def test_phonemize_prints_one_line_per_input_line():
    result = run("phonemize", stdin="croitor\ncasă mare\n")
    assert result.returncode == 0
    assert result.stdout.splitlines() == ["croitor\tcro-i-tor\tk r o i t o r", "casă mare\tca-să ma-re\tk a s ə m a r e"]


def test_phonemize_json_has_classes_spans_and_events():
    doc = json.loads(run("phonemize", "--json", stdin="Da?\n").stdout)
    assert doc["words"][0]["phonemes"][0] == {"ipa": "d", "class": "consonant", "syllable": 0, "span": [0, 1]}
    assert doc["events"][0]["cue"] == "question"


def test_a_bad_line_is_reported_and_keeps_alignment():
    result = run("phonemize", stdin="bine\n<vesle> rău\nbine\n")
    assert result.returncode == 1
    assert result.stdout.splitlines()[1] == "<vesle> rău\t\t"
    assert len(result.stdout.splitlines()) == 3
    assert "line 2: 1:1: unknown tag <vesle>" in result.stderr


def test_unknown_command_exits_2():
    assert run("frobnicate").returncode == 2


def test_tracks_json_follows_the_documented_schema():
    result = run("tracks", "--fps", "30", "Bună ziua!")
    assert result.returncode == 0, result.stderr
    doc = json.loads(result.stdout)
    frames = int(doc["duration"] * 30 + 1e-9) + 1
    names = [c["name"] for c in doc["channels"]]
    assert "viseme.p_b_m" in names and "tongue.dental" in names
    groups = {"viseme", "tongue", "emotion", "eyes", "brows", "mouth"}
    assert all(c["group"] in groups and len(c["samples"]) == frames for c in doc["channels"])
    assert "emotion.trist" in names and "eyes.blink" in names
    assert [w["text"] for w in doc["timeline"]["words"]] == ["bună", "ziua"]
    assert doc["timeline"]["words"][0]["span"] == [0, 4]
    assert [(s["text"], s["word"]) for s in doc["timeline"]["syllables"]] == [("bu", 0), ("nă", 0), ("zi", 1), ("ua", 1)]
    assert doc["timeline"]["phonemes"][-1] == {**doc["timeline"]["phonemes"][-1], "ipa": "_", "word": None}
    for k in range(frames):  # equation 5 at every frame
        assert sum(c["samples"][k] for c in doc["channels"] if c["group"] == "viseme") <= 1.0 + 1e-5


def test_tracks_reports_skipped_symbols():
    doc = json.loads(run("tracks", "--keys", "Bună 😀 ziua").stdout)
    assert doc["diagnostics"][0]["column"] == 6
    assert any(c["keys"] for c in doc["channels"])


def test_tracks_csv_and_bad_settings():
    lines = run("tracks", "--format", "csv", "--fps", "10", "apa").stdout.splitlines()
    assert lines[0].startswith("time,viseme.sil,viseme.a")
    assert lines[1].split(",")[0] == "0"
    assert run("tracks", "--fps", "0", "apa").returncode == 1
    assert run("tracks", "--rate", "-1", "apa").returncode == 1
    assert run("tracks", "--bogus", "apa").returncode == 2

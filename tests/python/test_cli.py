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

"""Hostile and tired-user inputs (issue 17): each case is a test with the error it must give.
The CLI's numbers and files, and the subprocesses that take user text."""
import os
import stat
import subprocess
import sys
import wave

import pytest

ROVIS = os.environ.get("ROVIS_CLI", os.path.join(os.path.dirname(__file__), "..", "..", "build", "bin", "rovis"))


def run(*args, stdin=None):
    return subprocess.run([ROVIS, *args], capture_output=True, text=True, input=stdin, timeout=60)


# (arguments, exit code, what stderr must say). Exit 2 is a usage error, 1 bad content.
CLI_CASES = [
    (["tracks", "--fps", "1.0248191152060858e+19", "Bună ziua"], 2, "--fps must be between 1 and 1000"),  # segfaulted
    (["tracks", "--fps", "24abc", "Bună"], 2, "'24abc' is not a number"),  # read as 24
    (["tracks", "--fps", "nan", "Bună"], 2, "not a finite number"),
    (["tracks", "--keys", "--tolerance", "1e-16", "Bună"], 2, "--tolerance must be between 1e-06 and 1"),  # bad_alloc
    (["tracks", "--rate", "1e-9", "Bună"], 2, "--rate must be between 0.1 and 10"),
    (["tracks", "--fps", "1e9", "Bună"], 2, "--fps must be between 1 and 1000"),
    (["tracks", "--syllables-per-second", "inf", "Bună"], 2, "not a finite number"),
    (["speak", "Bună", "--wpm", "10"], 2, "--wpm: '10' is not a whole number from 80 to 450"),
    (["batch", "x.tsv", "--out", "o", "--jobs", "-1"], 2, "--jobs: '-1' is not a whole number"),  # read as 4294967295
    (["tracks", "<pauză nan> Bună ziua"], 1, "a pause needs its length in seconds"),  # dropped every later word
    (["tracks", "<vesel nan>Bună</vesel>"], 1, "an emotion's intensity"),
]


@pytest.mark.parametrize("args,code,message", CLI_CASES, ids=[" ".join(c[0])[:50] for c in CLI_CASES])
def test_a_bad_number_is_a_clear_error(args, code, message):
    done = run(*args)
    assert done.returncode == code, done.stderr
    assert message in done.stderr, done.stderr
    assert done.stdout == ""


def test_every_command_takes_help():
    for command in ("tracks", "speak", "align", "batch", "phonemize"):
        done = run(command, "--help")
        assert done.returncode == 0 and "usage: rovis" in done.stdout, command


def test_a_cue_at_an_impossible_time_is_an_error_with_its_line(tmp_path):
    cues = tmp_path / "cues.srt"
    for content in ("1\n99:99:99,999 --> -1:00:00,000\nBună ziua\n", "1\n00:00:01,000 --> 1:2:3:4:5:6:7:8:9\nBună ziua\n",
                    "1\n27:46:40,000 --> 27:46:41,000\nBună ziua\n"):
        cues.write_text(content, encoding="utf-8")
        done = run("tracks", "--timing", str(cues), "Bună ziua")
        assert done.returncode == 1 and "cues.srt" in done.stderr and ":2" in done.stderr, done.stderr


def test_outputs_keep_links_modes_and_devices(tmp_path):
    """--json through a symlink writes its target; a 0600 file stays 0600; /dev/null stays a device;
    "-" is stdout; no temporary is left."""
    target = tmp_path / "real.json"
    target.write_text("old")
    os.chmod(target, 0o600)
    link = tmp_path / "link.json"
    link.symlink_to(target)
    voice = tmp_path / "voice.wav"
    assert run("speak", "Bună ziua", "--wav", str(voice), "--json", str(link)).returncode == 0
    assert link.is_symlink() and '"rovis.alignment"' in target.read_text()
    assert stat.S_IMODE(os.stat(target).st_mode) == 0o600
    assert run("speak", "Bună ziua", "--json", "/dev/null").returncode == 0
    assert stat.S_ISCHR(os.stat("/dev/null").st_mode)
    out = run("speak", "Bună ziua", "--json", "-")
    assert out.returncode == 0 and '"rovis.alignment"' in out.stdout
    assert sorted(p.name for p in tmp_path.iterdir()) == ["link.json", "real.json", "voice.wav"]


def test_the_guide_voice_never_reads_the_text_as_options(tmp_path):
    """A dialogue line "-f FILE" was spoken from that file, and "-w FILE" wrote there."""
    sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "blender_addon"))
    from rovis_blender.logic import guide_audio

    secret = tmp_path / "secret.txt"
    secret.write_text("unu doi trei patru cinci șase șapte opt nouă zece " * 50, encoding="utf-8")  # about 3 minutes
    out = tmp_path / "guide.wav"
    seconds = guide_audio.speak(f"-f{secret}", str(out))
    assert seconds < 30.0, "the file's 500 words were spoken (the path itself, spelled out, takes about 10 s)"
    hijacked = tmp_path / "hijacked.wav"
    guide_audio.speak(f"-w{hijacked}", str(out))
    assert not hijacked.exists()
    with pytest.raises(ValueError, match="voice"):
        guide_audio.speak("Bună", str(out), voice="-f/etc/hostname")
    with wave.open(str(out)) as f:
        assert f.getnframes() > 0


def test_the_addons_limits_are_the_cores():
    """The add-on checks settings before it changes anything in Blender, with its own copy of the
    core's ranges: they must not drift apart."""
    import rovis
    sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "blender_addon"))
    from rovis_blender.logic import limits

    assert limits.FPS == rovis.limits["fps"]
    assert limits.TOLERANCE == rovis.limits["tolerance"]
    assert limits.RATE == rovis.limits["rate"]
    assert limits.SYLLABLES_PER_SECOND == rovis.limits["syllables_per_second"]


def test_a_megabyte_word_is_refused_at_once_with_a_short_message():
    """One 160k-letter word took 33 s to phonemize, a 5 MB one never finished, and the error
    echoed the whole line."""
    done = run("tracks", stdin="a" * 1_000_000 + "\n")
    assert done.returncode == 1
    assert "a word of 1000000 letters; at most 200" in done.stderr
    assert len(done.stderr) < 400


def test_text_past_16_mib_is_refused_where_the_limit_falls_and_nothing_is_written():
    """No limit was set on the text as a whole: a runaway pipe was read to the end of memory.
    The reader stops one byte past the limit and names the line it reached."""
    line = "Mama are mere.\n"  # 15 bytes
    lines = (rovis_limits()["longest_text"] // len(line)) + 1000
    done = run("tracks", "--keys", stdin=line * lines)
    assert done.returncode == 1, done.stderr[-400:]
    limit_line = rovis_limits()["longest_text"] // len(line) + 1
    assert f"{limit_line}:" in done.stderr
    assert "at most that much is read at once" in done.stderr
    assert len(done.stderr) < 600
    assert done.stdout == ""


def test_the_library_refuses_an_oversized_text_before_reading_it():
    import rovis

    text = "a " * (rovis.limits["longest_text"] // 2 + 1)
    with pytest.raises(rovis.InputError, match="16 MiB"):
        rovis.phonemize(text)


def rovis_limits():
    import rovis

    return rovis.limits

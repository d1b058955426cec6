"""The README's first command, scripts/demo, on a short text: every promised file is there, the
clip has H.264 video at 640x480 and a sound track that is not silent, the .glb passes the Khronos
validator and three.js, and a bad text stops the job with its place before anything is written."""
import json
import os
import pathlib
import re
import subprocess

import pytest

TOP = pathlib.Path(__file__).resolve().parents[2]
FILES = ("demo.blend", "demo.mp4", "demo.glb", "curves.png", "contact_sheet.png", "guide.wav")


def demo(out, *args):
    env = dict(os.environ, ROVIS_SKIP_BUILD="1")  # the test runs on the build it tests
    return subprocess.run([str(TOP / "scripts" / "demo"), *args, "--out", str(out)], capture_output=True, text=True,
                          env=env, timeout=600)


@pytest.fixture(scope="module")
def clip(tmp_path_factory):
    out = tmp_path_factory.mktemp("demo")
    run = demo(out, "<vesel> Bună ziua! Ce faci? <vesel>")
    assert run.returncode == 0, run.stdout[-3000:] + run.stderr[-3000:]
    return out, run.stdout


def test_every_file_is_written_and_named_with_its_time(clip):
    out, log = clip
    for name in FILES:
        assert (out / name).stat().st_size > 1000, name
        assert re.search(rf"demo: .*\d+\.\d\d s .*{re.escape(str(out / name))}", log), f"{name} is not in the log"
    assert re.search(r"all done in \d+\.\d s", log)


def test_the_clip_has_video_and_a_voice(clip):
    out, _ = clip
    probe = subprocess.run(["ffprobe", "-v", "error", "-show_entries", "stream=codec_type,codec_name,width,height",
                            "-of", "json", str(out / "demo.mp4")], capture_output=True, text=True, check=True)
    streams = {s["codec_type"]: s for s in json.loads(probe.stdout)["streams"]}
    assert (streams["video"]["codec_name"], streams["video"]["width"], streams["video"]["height"]) == ("h264", 640, 480)
    assert streams["audio"]["codec_name"] == "aac"
    volume = subprocess.run(["ffmpeg", "-i", str(out / "demo.mp4"), "-vn", "-af", "volumedetect", "-f", "null", "-"],
                            capture_output=True, text=True)
    mean = float(re.search(r"mean_volume: (-?[\d.]+) dB", volume.stderr).group(1))
    assert mean > -40.0, f"the sound track is silent ({mean} dB)"


def test_the_glb_validates_and_loads_in_three(clip):
    out, _ = clip
    check = subprocess.run(["node", str(TOP / "tests" / "export" / "check_gltf.mjs"), str(out / "demo.glb")],
                           capture_output=True, text=True, timeout=120)
    assert check.returncode == 0, check.stdout + check.stderr
    report = json.loads(check.stdout)
    assert report["errors"] == 0 and report["three"] == "loaded" and report["animations"][0]["tracks"] >= 3


def test_a_bad_text_stops_before_any_file(tmp_path):
    run = demo(tmp_path, "Bună <vesel ziua")
    assert run.returncode == 1 and "1:6" in run.stderr and "Traceback" not in run.stderr, run.stderr
    assert list(tmp_path.iterdir()) == []

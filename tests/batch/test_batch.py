"""`rovis batch` as a game team runs it: a dialogue script with a deliberately bad line, the
clips in parallel Blender processes, a rerun that skips what is done, a rig file with a
character named as the speaker, and --render. Needs Blender 3.4 (the blender lane)."""
import json
import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

CLI = os.environ.get("ROVIS_CLI", "build/bin/rovis")
BLENDER = os.environ.get("ROVIS_BLENDER", "blender")
TOP = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(TOP / "tests" / "blender"))
from glb import Glb  # noqa: E402

DIALOGUE = "\n".join([
    "# id<TAB>text<TAB>speaker",
    "salut\tBună ziua!",
    "bad\tCe <vesel mai faci?",  # an unclosed tag: the core refuses it with its place
    "ploaie\t<trist> Azi a plouat. <trist>",
    "",
])


def batch(tsv, out, *options):
    return subprocess.run([CLI, "batch", str(tsv), "--out", str(out), "--blender", BLENDER, *options],
                          capture_output=True, text=True, timeout=600)


@pytest.fixture
def dialogue(tmp_path):
    path = tmp_path / "dialogue.tsv"
    path.write_text(DIALOGUE, encoding="utf-8")
    return path


def test_a_bad_line_fails_alone_and_a_rerun_skips_what_is_done(dialogue, tmp_path):
    out = tmp_path / "out"
    run = batch(dialogue, out, "--jobs", "2")
    assert run.returncode == 1, run.stdout + run.stderr
    assert "dialogue.tsv:3: bad: 1:4:" in run.stderr, run.stderr  # the line, the id, the place in the text
    table = {line.split()[0]: line.split()[1] for line in run.stdout.splitlines()[1:-1]}
    assert table == {"salut": "done", "bad": "FAILED", "ploaie": "done"}
    assert "3 clips: 2 done, 0 skipped (done before), 1 failed" in run.stdout
    assert sorted(p.name for p in out.iterdir() if not p.name.startswith(".")) == \
        ["ploaie.glb", "ploaie.json", "salut.glb", "salut.json"]

    tracks = json.loads((out / "salut.json").read_text(encoding="utf-8"))
    assert (tracks["format"], tracks["version"], tracks["clip"]["text"]) == ("rovis.tracks", 1, "Bună ziua!")
    glb = Glb(str(out / "salut.glb"))
    assert [a["name"] for a in glb.json["animations"]] == ["salut"]
    node = glb.node_named("RoVis Head")
    times, weights = glb.weights(node)
    assert times[-1] >= tracks["duration"]
    # The clip's weights are the tracks of its .json: glTF time f/24 is frame f, sample f-1.
    samples = {c["name"]: c["samples"] for c in tracks["channels"]}
    for column, name in enumerate(glb.target_names(node)):
        if name in samples:
            frames = np.rint(times * 24).astype(int) - 1
            inside = frames < len(samples[name])
            expected = np.array(samples[name])[frames[inside]]
            assert np.abs(weights[inside, column] - expected).max() < 1e-3, name
    assert weights[:, glb.target_names(node).index("viseme.p_b_m")].max() > 0.5, "b closes the lips"
    check = subprocess.run(["node", str(TOP / "tests" / "export" / "check_gltf.mjs"), str(out / "ploaie.glb")],
                           capture_output=True, text=True, timeout=120)
    assert check.returncode == 0 and json.loads(check.stdout)["errors"] == 0, check.stdout + check.stderr

    again = batch(dialogue, out, "--jobs", "2")
    assert again.returncode == 1 and "3 clips: 0 done, 2 skipped (done before), 1 failed" in again.stdout
    assert not (out / "bad.json").exists()


def test_a_rig_file_speaks_through_the_character_named_as_speaker(tmp_path):
    rig = tmp_path / "rig.blend"
    make = (f"import sys; sys.path.insert(0, {str(TOP / 'blender_addon')!r}); import addon_utils, bpy; "
            "addon_utils.enable('rovis_blender'); from rovis_blender import api; "
            "bpy.ops.wm.read_homefile(use_empty=True); api.add_head(name='Ana'); api.add_head(name='Ion'); "
            f"bpy.ops.wm.save_as_mainfile(filepath={str(rig)!r})")
    subprocess.run([BLENDER, "-b", "--factory-startup", "--python-exit-code", "1", "--python-expr", make],
                   check=True, capture_output=True, timeout=300)
    tsv = tmp_path / "scene.tsv"
    tsv.write_text("ion_1\tMama are mere.\tIon\n", encoding="utf-8")
    out = tmp_path / "out"
    run = batch(tsv, out, "--rig", str(rig), "--jobs", "1", "--render")
    assert run.returncode == 0, run.stdout + run.stderr
    glb = Glb(str(out / "ion_1.glb"))
    assert "Ion" in {n["name"] for n in glb.json["nodes"]} and "Ana" not in {n["name"] for n in glb.json["nodes"]}
    probe = subprocess.run(["ffprobe", "-v", "error", "-show_entries", "stream=codec_type,codec_name,width,height",
                            "-of", "json", str(out / "ion_1.mp4")], capture_output=True, text=True, check=True)
    streams = {s["codec_type"]: s for s in json.loads(probe.stdout)["streams"]}
    assert streams["video"]["codec_name"] == "h264" and (streams["video"]["width"], streams["video"]["height"]) == (640, 480)
    assert streams["audio"]["codec_name"] == "aac"


def test_bad_options_are_usage_errors(dialogue, tmp_path):
    assert batch(dialogue, tmp_path, "--jobs").returncode == 2
    assert batch(dialogue, tmp_path, "--rig", str(tmp_path / "missing.blend")).returncode == 2
    missing = subprocess.run([CLI, "batch", str(dialogue)], capture_output=True, text=True)
    assert missing.returncode == 2 and "--out" in missing.stderr
    no_blender = batch(dialogue, tmp_path / "o", "--blender", "/nonexistent/blender")
    assert no_blender.returncode == 1 and "cannot start /nonexistent/blender" in no_blender.stderr

"""Circular interpolation in Blender: the Interpolation option bakes the shape-key animation
into a point cache that a Mesh Cache modifier plays, frame for frame what the core's arcs give
(and not Blender's straight lines); Linear takes it away and leaves the user's modifiers."""
import os

import bpy
import numpy as np
import pytest


def test_circular_plays_the_cores_arcs_and_linear_comes_back(api, addon, evaluated, tmp_path):
    bpy.ops.wm.read_homefile(use_empty=True)
    head = api.add_head(name="RoVis Head", level=0)
    user = head.modifiers.new("User Smooth", "SMOOTH")
    user.show_viewport = user.show_render = False
    api.generate(head, "Bună ziua!", density="frames", frame_start=1)
    scene = bpy.context.scene
    linear = {}
    for frame in (6, 12, 20):
        scene.frame_set(frame)
        linear[frame] = evaluated(head)

    summary = api.bake_circular(head, str(tmp_path / "head.pc2"), 1, 40)
    assert summary["frames"] == 40 and head.modifiers["RoVis Circular"].cache_format == "PC2"
    assert head.modifiers[0].name == "RoVis Circular", "before the cut-away's mask, which drops vertices"
    circular = importlib_module(addon, "adapters.circular")
    animation = importlib_module(addon, "adapters.animation")
    keys, names = circular.circular_keys(head)
    apart = 0.0
    for frame in (6, 12, 20):
        scene.frame_set(frame)
        shown = evaluated(head)
        expected = keys.evaluate(animation.key_weights(head, names, [frame])[0])
        assert np.abs(shown - expected).max() < 1e-5, frame
        apart = max(apart, np.abs(shown - linear[frame]).max())
    assert apart > 1e-4, "the arcs leave Blender's straight lines (the jaw turns)"

    head.rovis_interpolation = "LINEAR"
    assert "RoVis Circular" not in head.modifiers and "User Smooth" in head.modifiers
    scene.frame_set(12)
    assert np.abs(evaluated(head) - linear[12]).max() < 1e-6


def importlib_module(addon, name):
    import importlib

    return importlib.import_module(f"{addon.__name__}.{name}")


def test_a_baked_copy_carries_the_arcs_into_gltf(api, addon, tmp_path):
    import sys

    sys.path.insert(0, str(__import__("pathlib").Path(__file__).parent))
    from glb import Glb

    bpy.ops.wm.read_homefile(use_empty=True)
    wolf = api.add_wolf(name="Wolf", level=0)
    api.generate(wolf, "ma", density="frames", frame_start=1, blinks=False)
    circular = importlib_module(addon, "adapters.circular")
    animation = importlib_module(addon, "adapters.animation")
    keys, names = circular.circular_keys(wolf)
    copy = api.bake_circular_frames(wolf, 1, 20)
    assert copy.name == "Wolf circular" and {c.name for c in copy.children} == {"Wolf.teeth circular", "Wolf.tongue circular"}
    assert len(wolf.data.shape_keys.key_blocks) == 26, "the original keeps its 25 visemes"
    path = str(tmp_path / "wolf.glb")
    api.export_gltf(copy, path)
    glb = Glb(path)
    node = glb.node_named("Wolf circular")
    times, weights = glb.weights(node)
    positions, deltas = zip(*glb.primitives(node))
    names_in_glb = glb.target_names(node)
    assert names_in_glb[0] == "frame 1" and len(names_in_glb) == 20
    # At frame 12 the glb shows exactly the 12th baked shape: weights one-hot, target = arc.
    at = int(np.argmin(np.abs(times - 12 / 24)))
    assert weights[at, names_in_glb.index("frame 12")] == 1.0 and weights[at].sum() == 1.0
    expected = keys.evaluate(animation.key_weights(wolf, names, [12])[0])
    basis = np.array([v.co for v in wolf.data.vertices])
    moved = np.linalg.norm(expected - basis, axis=1).argmax()  # the vertex the arcs move most
    to_gltf = np.array([[1, 0, 0], [0, 0, -1], [0, 1, 0]])
    points, frame12 = np.concatenate(positions), np.concatenate([d["frame 12"] for d in deltas])
    nearest = int(np.argmin(np.linalg.norm(points - basis[moved] @ to_gltf, axis=1)))
    assert np.linalg.norm(points[nearest] + frame12[nearest] - expected[moved] @ to_gltf) < 1e-5


def test_caches_of_alike_names_are_apart_and_travel_with_the_blend(api, tmp_path):
    import os

    bpy.ops.wm.read_homefile(use_empty=True)
    scene = bpy.context.scene
    scene.frame_start, scene.frame_end = 1, 8
    bpy.ops.wm.save_as_mainfile(filepath=str(tmp_path / "scene.blend"))
    paths = []
    for name in ("Ana/1", "Ana_1"):
        head = api.add_head(name=name, level=0)
        api.generate(head, "ma", density="frames", frame_start=1, blinks=False)
        bpy.context.view_layer.objects.active = head
        assert bpy.ops.rovis.bake_circular() == {"FINISHED"}
        path = head.modifiers["RoVis Circular"].filepath
        assert path.startswith("//rovis_cache/") and path.endswith(".pc2"), "relative: the cache travels with the .blend"
        assert os.path.isfile(bpy.path.abspath(path))
        paths.append(path)
    assert paths[0] != paths[1], "Ana/1 and Ana_1 must not overwrite each other's cache"


def test_an_oversized_bake_is_refused_unless_allowed(api, tmp_path):
    bpy.ops.wm.read_homefile(use_empty=True)
    head = api.add_head(name="RoVis Head", level=0)
    api.generate(head, "ma", density="frames", frame_start=1, blinks=False)
    path = tmp_path / "big.pc2"
    with pytest.raises(ValueError, match="allow_large=True"):
        api.bake_circular(head, str(path), 1, 1_000_000)
    with pytest.raises(ValueError, match="frame_end must be a number from"):
        api.bake_circular(head, str(path), 1, 1e12)
    bpy.context.scene.frame_end = 1_000_000
    bpy.context.view_layer.objects.active = head
    with pytest.raises(RuntimeError, match="GB"):
        bpy.ops.rovis.bake_circular()  # from a script there is no dialog to confirm in: refused
    assert not path.exists() and "RoVis Circular" not in head.modifiers


def test_a_failed_bake_leaves_no_half_made_modifier(api, addon, tmp_path, monkeypatch):
    bpy.ops.wm.read_homefile(use_empty=True)
    head = api.add_head(name="RoVis Head", level=0)
    api.generate(head, "ma", density="frames", frame_start=1, blinks=False)
    circular = importlib_module(addon, "adapters.circular")

    def fail(obj, modifier):
        raise RuntimeError("the modifier could not move")

    monkeypatch.setattr(circular, "_move_first", fail)
    with pytest.raises(RuntimeError, match="could not move"):
        api.bake_circular(head, str(tmp_path / "head.pc2"), 1, 5)
    assert "RoVis Circular" not in head.modifiers


class DrawnLayout:
    """A stand-in for a panel's layout that records its controls: ("prop", name), ("operator",
    idname) and ("menu", idname, property, text) for an operator's dropdown."""

    def __init__(self, calls):
        self.calls = calls

    def row(self, **_):
        return self

    column = box = row

    def label(self, **_):
        pass

    def prop(self, data, name, **_):
        self.calls.append(("prop", name))

    def prop_search(self, data, name, *_, **__):
        self.calls.append(("prop", name))

    def operator(self, idname, **_):
        self.calls.append(("operator", idname))
        return type("Properties", (), {})()

    def operator_menu_enum(self, idname, prop, text="", **_):
        self.calls.append(("menu", idname, prop, text))


def test_the_panels_interpolation_choice_goes_through_the_reporting_operator(api, addon):
    bpy.ops.wm.read_homefile(use_empty=True)
    head = api.add_head(name="RoVis Head", level=0)
    bpy.context.view_layer.objects.active = head
    ui = importlib_module(addon, "ui")
    calls = []
    ui.VIEW3D_PT_rovis.draw(type("Panel", (), {"layout": DrawnLayout(calls)})(), bpy.context)
    assert ("menu", "rovis.interpolation", "interpolation", "Linear") in calls, calls
    assert ("prop", "rovis_interpolation") not in calls, "a bare property's update cannot report a failed bake"


def test_choosing_circular_that_cannot_bake_says_why_and_keeps_what_plays(api, tmp_path, capfd):
    bpy.ops.wm.read_homefile(use_empty=True)
    scene = bpy.context.scene
    head = api.add_head(name="RoVis Head", level=0)
    api.generate(head, "ma", density="frames", frame_start=1, blinks=False)
    scene.frame_start, scene.frame_end = 1, 8
    bpy.ops.wm.save_as_mainfile(filepath=str(tmp_path / "scene.blend"))
    bpy.context.view_layer.objects.active = head
    blocked = tmp_path / "rovis_cache"
    blocked.write_text("a file where the cache folder goes")
    with pytest.raises(RuntimeError, match="rovis_cache"):  # the operator's report: background mode raises it
        bpy.ops.rovis.interpolation(interpolation="CIRCULAR")
    assert head.rovis_interpolation == "LINEAR" and "RoVis Circular" not in head.modifiers
    capfd.readouterr()
    head.rovis_interpolation = "CIRCULAR"  # a script sets it: nothing to report to, so it is undone and said
    assert head.rovis_interpolation == "LINEAR" and "RoVis Circular" not in head.modifiers
    assert "rovis_cache" in capfd.readouterr().out

    blocked.unlink()
    assert bpy.ops.rovis.interpolation(interpolation="CIRCULAR") == {"FINISHED"}
    assert head.rovis_interpolation == "CIRCULAR" and head.modifiers[0].name == "RoVis Circular"
    cache = bpy.path.abspath(head.modifiers["RoVis Circular"].filepath)
    baked = os.path.getsize(cache)
    # Over 1 GiB: the dropdown asks first, and a script has nobody to ask. Refused, the bake
    # that plays stays, and so does the setting.
    scene.frame_end = 1_000_000
    with pytest.raises(RuntimeError, match="GB"):
        bpy.ops.rovis.interpolation(interpolation="CIRCULAR")
    assert head.rovis_interpolation == "CIRCULAR" and "RoVis Circular" in head.modifiers
    capfd.readouterr()
    head.rovis_interpolation = "LINEAR"
    head.rovis_interpolation = "CIRCULAR"
    assert "GB" in capfd.readouterr().out
    assert head.rovis_interpolation == "LINEAR" and "RoVis Circular" not in head.modifiers
    assert os.path.getsize(cache) == baked, "the cache on disk is as it was"
    scene.frame_end = 8
    assert bpy.ops.rovis.interpolation(interpolation="CIRCULAR") == {"FINISHED"}
    assert bpy.ops.rovis.interpolation(interpolation="LINEAR") == {"FINISHED"}
    assert head.rovis_interpolation == "LINEAR" and "RoVis Circular" not in head.modifiers


def test_a_bake_writes_through_a_link_and_keeps_the_caches_mode(api, tmp_path):
    bpy.ops.wm.read_homefile(use_empty=True)
    head = api.add_head(name="RoVis Head", level=0)
    api.generate(head, "ma", density="frames", frame_start=1, blinks=False)
    shared = tmp_path / "shared" / "head.pc2"  # a pipeline's cache folder, linked into the project
    shared.parent.mkdir()
    shared.write_bytes(b"old")
    shared.chmod(0o640)
    link = tmp_path / "head.pc2"
    try:
        link.symlink_to(shared)
    except OSError:  # Windows without the privilege to make links
        pass
    if not link.is_symlink():  # Wine 8 reports success and makes none
        pytest.skip("this system makes no symbolic links")
    summary = api.bake_circular(head, str(link), 1, 5)
    assert link.is_symlink() and os.path.samefile(link, shared), "the link stays"
    assert shared.stat().st_size == summary["bytes"] == 32 + 5 * len(head.data.vertices) * 12
    assert os.listdir(shared.parent) == ["head.pc2"]
    if os.name == "posix":  # Windows has no permission bits to keep, only read-only
        assert shared.stat().st_mode & 0o777 == 0o640
    assert head.rovis_interpolation == "CIRCULAR", "the setting says what the object plays"

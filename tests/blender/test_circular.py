"""Circular interpolation in Blender: the Interpolation option bakes the shape-key animation
into a point cache that a Mesh Cache modifier plays, frame for frame what the core's arcs give
(and not Blender's straight lines); Linear takes it away and leaves the user's modifiers."""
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

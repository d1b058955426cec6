"""Circular interpolation in Blender: the Interpolation option bakes the shape-key animation
into a point cache that a Mesh Cache modifier plays, frame for frame what the core's arcs give
(and not Blender's straight lines); Linear takes it away and leaves the user's modifiers."""
import bpy
import numpy as np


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

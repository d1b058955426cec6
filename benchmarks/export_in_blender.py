"""Times exporting one minute of animation on the bundled head (the issue allows 3 s): glTF (.glb)
with and without morph normals, FBX, and Blender's plain glTF export of the same objects (what
RoVis's mask baking adds), with the glTF time split into meshes and morph targets vs animation.

    blender -b --factory-startup --python benchmarks/export_in_blender.py
    ~/.cache/rovis/bpy-5.0.1/bin/python benchmarks/export_in_blender.py      (PyPI's bpy)
"""
import os
import shutil
import sys
import tempfile
import time

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from blender_setup import api, new_scene_with_head, running_text  # noqa: E402
from rovis_blender.adapters.export import exported_objects, masks_baked  # noqa: E402

text = running_text(60.0)
words = text.split()
head = new_scene_with_head()
result = api.generate(head, text, frame_start=1)
objects = exported_objects(head)
keys = sum(len(o.data.shape_keys.key_blocks) - 1 for o in objects if o.data.shape_keys)
vertices = sum(len(o.data.vertices) for o in objects)
tag = f"export_in_blender: Blender {bpy.app.version_string}"
print(f"{tag}, {len(words)} words, {result['duration']:.2f} s of speech, frames 1-{result['frame_end']} at 24 fps (Bezier keys), "
      f"{len(objects)} objects, {vertices} vertices, {keys} shape keys")

folder = tempfile.mkdtemp(prefix="rovis-export-bench-")


def api_gltf(morph_normals):
    def export(stem):
        summary = api.export_gltf(head, stem + ".glb", morph_normals=morph_normals)
        return summary["seconds"], summary["path"]
    return export


def fbx(stem):
    summary = api.export_fbx(head, stem + ".fbx")
    return summary["seconds"], summary["path"]


def plain_gltf(**options):
    """bpy.ops.export_scene.gltf of the same objects, selected, with `options` over the plain ones."""
    def export(stem):
        layer = bpy.context.view_layer
        for o in layer.objects:
            o.select_set(o in objects)
        layer.objects.active = head
        start = time.perf_counter()
        bpy.ops.export_scene.gltf(filepath=stem + ".glb", export_format="GLB", use_selection=True, export_morph=True,
                                  **{"export_animations": True, **options})
        return time.perf_counter() - start, stem + ".glb"
    return export


def mask_baking(stem):
    start = time.perf_counter()
    with masks_baked(objects):
        pass
    return time.perf_counter() - start, None


def evaluate_curves(stem):
    """Every shape-key F-curve evaluated at every frame: all that sampling the weights needs."""
    curves = []
    for o in objects:
        animation = o.data.shape_keys and o.data.shape_keys.animation_data
        if animation and animation.action:
            action = animation.action
            curves += (action.fcurves if hasattr(action, "fcurves")  # 5.x: slotted actions
                       else action.layers[0].strips[0].channelbag(animation.action_slot).fcurves)
    start = time.perf_counter()
    for frame in range(1, int(result["frame_end"]) + 1):
        [c.evaluate(frame) for c in curves]
    return time.perf_counter() - start, None


measurements = [
    ("api.export_gltf .glb, morph normals", 3, api_gltf(True)),
    ("api.export_gltf .glb, no morph normals", 3, api_gltf(False)),
    ("api.export_fbx", 2, fbx),
    ("plain export_scene.gltf (baseline, masks not baked)", 3, plain_gltf()),
    ("plain export_scene.gltf, no morph normals", 3, plain_gltf(export_morph_normal=False)),
    ("plain export_scene.gltf, force sampling + optimize animation size (as RoVis)", 3,
     plain_gltf(export_force_sampling=True, export_optimize_animation_size=True)),
    ("plain export_scene.gltf, export_force_sampling=False", 3, plain_gltf(export_force_sampling=False)),
    ("plain export_scene.gltf, no animation (meshes + morph targets only)", 3, plain_gltf(export_animations=False)),
    ("plain export_scene.gltf, no animation, no morph normals", 3,
     plain_gltf(export_animations=False, export_morph_normal=False)),
    ("mask baking alone (bake + restore)", 3, mask_baking),
    ("F-curve evaluation of every weight at every frame", 3, evaluate_curves),
]
try:
    for label, runs, export in measurements:
        times = []
        for i in range(runs):
            seconds, path = export(os.path.join(folder, f"out{i}"))
            times.append(seconds)
        size = f", {os.path.getsize(path) / 1e6:.2f} MB" if path else ""
        print(f"{tag}: {label}: {min(times):.3f} s (best of {runs}){size}")
finally:
    shutil.rmtree(folder, ignore_errors=True)

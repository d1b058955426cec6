"""RoVis on third-party character structures (tests/blender/rigs.py, built in code): for every
test rig and every preset that fits it, the inner-lip gap at the middle of each m, p and b (the
worst one, signed: negative means the lips pass through each other) and the jaw drop at /a/; then
ten minutes of dialogue generated on the 4-mesh Ready Player Me structure, and its whole-character
glTF export (every mesh, skin and skeleton, one clip), beside the bundled head.

    blender -b --factory-startup --python benchmarks/characters_in_blender.py
    ~/.cache/rovis/bpy-5.0.1/bin/python benchmarks/characters_in_blender.py      (PyPI's bpy)
"""
import os
import sys
import tempfile
import time

import bpy

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "tests", "blender"))
from blender_setup import api, core, new_scene_with_head, running_text  # noqa: E402
import rigs  # noqa: E402

TEXT = "Mama bea apă, papa pune mere: bomba!"
RIGS = {"Ready Player Me (ARKit + Oculus)": rigs.ready_player_me, "ARKit only": rigs.arkit_only,
        "Oculus only": rigs.oculus_only, "VRoid (Fcl_*)": rigs.vroid,
        "VRoid export, ARKit names dead": lambda: rigs.vroid_with_arkit_names(fcl=False),
        "Preston Blair": rigs.preston_blair, "VRM-named keys": rigs.vrm_named}
PRESETS = ("arkit", "oculus", "vroid", "vrm", "preston_blair")



def scene():
    bpy.ops.wm.read_homefile(use_empty=True)
    bpy.context.scene.render.fps, bpy.context.scene.frame_start = 24, 1
    return bpy.context.scene


print(f"characters_in_blender: Blender {bpy.app.version_string}")
print("| rig | preset | chosen by | inner-lip gap at m/p/b (worst, mm) | jaw drop at /a/ (mm) |")
print("|---|---|---|---|---|")
for name, build in RIGS.items():
    scene()
    detected = api.generate(build()["head"], TEXT, on_missing="skip")["preset"]
    for preset in PRESETS:
        scene()
        parts = build()
        try:
            summary = api.generate(parts["head"], TEXT, preset=preset, on_missing="skip")
        except ValueError:
            continue  # the preset finds nothing on this rig that moves the mouth
        gap, drop = rigs.lips_and_jaw(parts["head"], core, TEXT)
        print(f"| {name} | {preset} | {'detected' if preset == detected else 'chosen'} | {gap:+.1f} | {drop:.1f} |")

# Ten minutes of dialogue on the 4-mesh character (head, teeth with tongue, two eyes), then its export.
text = running_text(600.0)
seconds = core.animate(text).duration
for preset in ("oculus", "arkit"):
    scene()
    parts = rigs.ready_player_me()
    runs = []
    for _ in range(3):
        start = time.perf_counter()
        result = api.generate(parts["armature"], text, preset=preset)
        runs.append(time.perf_counter() - start)
    print(f"characters_in_blender: {seconds:.0f} s of speech on {len(result['meshes'])} meshes "
          f"({', '.join(result['meshes'])}), preset {preset}: {result['keys']} keys on {result['curves']} curves "
          f"in {min(runs):.2f} s (best of 3)")
    with tempfile.TemporaryDirectory() as folder:
        exported = api.export_gltf(parts["armature"], os.path.join(folder, "avatar.glb"))
        print(f"characters_in_blender: whole-character glTF of {len(exported['nodes'])} nodes, "
              f"{seconds:.0f} s of animation: {exported['bytes'] / 1e6:.1f} MB in {exported['seconds']:.2f} s")

head = new_scene_with_head()
start = time.perf_counter()
result = api.generate(head, text)
print(f"characters_in_blender: the bundled head, same text: {result['keys']} keys on {result['curves']} curves "
      f"in {time.perf_counter() - start:.2f} s")
with tempfile.TemporaryDirectory() as folder:
    exported = api.export_gltf(head, os.path.join(folder, "head.glb"))
    print(f"characters_in_blender: the bundled head's glTF: {exported['bytes'] / 1e6:.1f} MB in {exported['seconds']:.2f} s")

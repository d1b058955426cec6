"""The paper's Fig. 9 on a non-human character: the wolf head says "ma", and the m -> a
transition is rendered with Blender's linear shape keys (top row) and with RoVis's circular
interpolation (bottom row), side view, with the jaw tip's distance to the hinge under each frame.
Linear swings the long jaw through a chord and shortens it; the arcs keep its length.

    blender -b --factory-startup --python-exit-code 1 --python examples/wolf_fig9.py -- --out out/wolf_fig9.png

Uses the add-on from this checkout (blender_addon/, after scripts/build). Workbench, a few seconds.
"""
import argparse
import os
import sys
import tempfile

import bpy
import numpy as np
from mathutils import Vector

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "blender_addon"))
from rovis_blender import api, native  # noqa: E402
from rovis_blender.adapters import stage  # noqa: E402

CELL = (320, 240)
FPS = 240


def parse_args():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    parser = argparse.ArgumentParser(prog="wolf_fig9.py")
    parser.add_argument("--out", default="out/wolf_fig9.png")
    parser.add_argument("--frames", type=int, default=6, help="frames across the transition")
    return parser.parse_args(argv)


def tip_distance(obj, hinge):
    """The jaw tip's distance to the hinge axis (X) in the evaluated mesh, in mm."""
    group = obj.vertex_groups["landmark.jaw_tip"].index
    tips = [v.index for v in obj.data.vertices if any(g.group == group for g in v.groups)]
    evaluated = obj.evaluated_get(bpy.context.evaluated_depsgraph_get())
    mesh = evaluated.to_mesh()
    point = np.mean([tuple(mesh.vertices[i].co) for i in tips], axis=0)
    evaluated.to_mesh_clear()
    return 1000.0 * float(np.hypot(point[1] - hinge[1], point[2] - hinge[2]))


def main():
    args = parse_args()
    from PIL import Image, ImageDraw, ImageFont

    bpy.ops.wm.read_homefile(use_empty=True)
    scene = bpy.context.scene
    scene.render.fps = FPS  # slow motion: the m -> a transition takes about two frames at 24 fps
    wolf = api.add_wolf(name="Wolf")
    api.generate(wolf, "ma", density="frames", frame_start=1, blinks=False)
    tracks = native.require_core().animate("ma", blinks=False)
    channels = tracks.channels
    samples = tracks.sample(float(FPS))
    closed = int(np.argmax(samples[:, channels.index("viseme.p_b_m")]))
    opened = int(np.argmax(samples[:, channels.index("viseme.a")]))
    frames = np.unique(np.linspace(closed, opened, args.frames).round().astype(int)) + 1
    hinge = (0.0, -0.01, -0.035)  # rovis/deform/wolf_head.hpp: wolf_hinge()

    camera = stage.frame_the_face(scene, wolf, resolution=CELL)
    camera.location = Vector((1.25, -0.12, -0.02))  # the character's left side: the jaw's arc in view
    camera.rotation_euler = (Vector((0.0, -0.12, -0.07)) - camera.location).to_track_quat("-Z", "Y").to_euler()
    stage.set_render(scene, os.path.join(tempfile.gettempdir(), "unused.mp4"))
    scene.render.image_settings.file_format = "PNG"

    scene.frame_set(1)
    rest = tip_distance(wolf, hinge)  # before the m: the jaw at rest
    rows = []
    with tempfile.TemporaryDirectory() as folder:
        for label in ("linear", "circular"):
            if label == "circular":
                for part in api.head_parts(wolf):
                    if part.data.shape_keys is not None:
                        api.bake_circular(part, os.path.join(folder, f"{part.name}.pc2"), 1, int(frames[-1]) + 1)
            cells = []
            for frame in frames:
                scene.frame_set(int(frame))
                path = os.path.join(folder, f"{label}_{frame}.png")
                scene.render.filepath = path
                bpy.ops.render.render(write_still=True)
                cells.append((path, tip_distance(wolf, hinge)))
            rows.append((label, cells))
        font = ImageFont.truetype("DejaVuSans.ttf", 15)
        sheet = Image.new("RGB", (CELL[0] * len(frames), (CELL[1] + 24) * 2), (24, 26, 30))
        draw = ImageDraw.Draw(sheet)
        for r, (label, cells) in enumerate(rows):
            for c, (path, distance) in enumerate(cells):
                with Image.open(path) as image:
                    sheet.paste(image.convert("RGB"), (c * CELL[0], r * (CELL[1] + 24)))
                draw.text((c * CELL[0] + 6, r * (CELL[1] + 24) + CELL[1] + 3),
                          f"{label}  jaw {distance:.1f} mm ({100 * (distance / rest - 1):+.1f}%)", fill=(235, 235, 235), font=font)
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    sheet.save(args.out)
    shrink = [100 * (d / rest - 1) for _, cells in rows for _, d in cells]
    print(f"wolf_fig9: frames {frames[0]}-{frames[-1]} at {FPS} fps; jaw tip to hinge: linear down to "
          f"{min(shrink[:len(frames)]):+.1f}%, circular within {max(abs(x) for x in shrink[len(frames):]):.1f}%")
    print(f"wolf_fig9: wrote {args.out}")
    return 0


if __name__ == "__main__":
    try:
        code = main()
    except Exception:  # noqa: BLE001 - a failure must end the script non-zero
        import traceback

        traceback.print_exc()
        code = 1
    sys.stdout.flush()
    os._exit(code)

"""One Blender process of `rovis batch` (cpp_core/cli/batch.cpp starts N of them).

It reads clips from standard input, one JSON object per line ({"id", "text", "speaker",
"glb", and "mp4" and "wav" with --render}: paths in the run's own folder; the batch renames them
to their final names once the clip is done, and not if it was stopped), animates each on the bundled head (or, with --rig, on the
opened .blend's character: the object named as the speaker, else the active one, else the first
with a known set of shape keys), writes the .glb (the character's meshes are exported once; each
clip adds only its weights) and renders the .mp4, and answers each clip
with one line "rovis-batch: {json}" ({"id", "status": "done"|"failed", "error", "keys",
"seconds"}). Everything else Blender prints goes to the batch's worker log. Ends at end of input.
"""
import argparse
import json
import math
import os
import sys
import time

PROTOCOL = "rovis-batch: "


def answer(**fields):
    sys.stdout.write(PROTOCOL + (json.dumps(fields, ensure_ascii=False) if fields else "ready") + "\n")
    sys.stdout.flush()


def characters_in_file(generate):
    """Mesh objects of the open file whose shape keys RoVis can drive, by name."""
    found = {}
    import bpy

    for obj in bpy.data.objects:
        if obj.type == "MESH" and obj.data.shape_keys is not None and obj.parent is None:
            try:
                generate.chosen_preset(obj)
            except ValueError:  # MappingError: no preset fits these keys
                continue
            found[obj.name] = obj
    return found


def main():
    args = argparse.ArgumentParser(prog="batch_worker.py")
    args.add_argument("--addon-dir", required=True)
    args.add_argument("--fps", type=float, default=24.0)
    args.add_argument("--render", action="store_true")
    args.add_argument("--rig", action="store_true", help="the opened .blend holds the character")
    options = args.parse_args(sys.argv[sys.argv.index("--") + 1:])

    import addon_utils
    import bpy

    sys.path.insert(0, options.addon_dir)
    addon_utils.enable("rovis_blender", default_set=True, handle_error=lambda error: (_ for _ in ()).throw(error))
    from rovis_blender import api
    from rovis_blender.adapters import export, generate, stage

    scene = bpy.context.scene
    if options.rig:
        characters = characters_in_file(generate)
        active = bpy.context.view_layer.objects.active
        default = active if active is not None and active.name in characters else next(iter(characters.values()), None)
    else:
        bpy.ops.wm.read_homefile(use_empty=True)
        scene = bpy.context.scene
        default = api.add_head()
        characters = {default.name: default}
    scene.render.fps, scene.render.fps_base = round(options.fps), round(options.fps) / options.fps
    exporters = {}
    answer()
    for line in sys.stdin:
        clip = json.loads(line)
        started = time.perf_counter()
        try:
            obj = characters.get(clip["speaker"], default) if clip["speaker"] else default
            if obj is None:
                raise ValueError("the rig file has no object with shape keys that a RoVis preset fits")
            summary = api.generate(obj, clip["text"], density="frames", frame_start=1)
            scene.frame_start, scene.frame_end = 1, math.ceil(summary["frame_end"])
            if obj.name not in exporters:  # the meshes once per character, then only weights
                exporters[obj.name] = export.ClipExporter(obj)
            exporters[obj.name].write(clip["glb"], clip["id"], scene.frame_start, scene.frame_end)
            if "mp4" in clip:
                sound = clip.get("wav") or os.path.splitext(clip["mp4"])[0] + ".wav"
                stage.stage_clip(scene, obj, clip["text"], summary["duration"], clip["mp4"], sound)
                stage.render_clip(scene)
            answer(id=clip["id"], status="done", keys=summary["keys"], seconds=time.perf_counter() - started)
        except Exception as error:  # noqa: BLE001 - one clip's failure is reported, the next goes on
            answer(id=clip["id"], status="failed", error=str(error).splitlines()[0] if str(error) else type(error).__name__,
                   seconds=time.perf_counter() - started)
    return 0


if __name__ == "__main__":
    try:
        code = main()
    except Exception:  # noqa: BLE001 - the batch sees the worker end and fails its clip
        import traceback

        traceback.print_exc()
        code = 1
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(code)

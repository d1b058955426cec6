"""The main job inside headless Blender (run by scripts/demo): the bundled head says the text.
Writes demo.blend (head, animation timed to espeak-ng's voice, camera, lights, the voice), demo.glb, demo.mp4
(640x480 H.264 + AAC), curves.png and contact_sheet.png to --out, printing each file and how
long each step took.

A text the core cannot read ends the job with its line:column message and exit code 1, never
with a traceback, and before any file is written.
"""
import argparse
import math
import os
import subprocess
import sys
import time


def parse_args():
    parser = argparse.ArgumentParser(prog="scripts/demo")
    parser.add_argument("--addon-dir", required=True)
    parser.add_argument("--out", required=True)
    parser.add_argument("--text", required=True)
    parser.add_argument("--frames", type=int, default=0, help="frames to render (default: the whole text)")
    parser.add_argument("--quality", choices=("workbench", "eevee"), default="workbench")
    parser.add_argument("--fps", type=float, default=24.0)
    return parser.parse_args(sys.argv[sys.argv.index("--") + 1:])


class Steps:
    """Times each step and prints it with the files it wrote."""

    def __init__(self):
        self.started = time.perf_counter()

    def run(self, name, action, *files):
        began = time.perf_counter()
        result = action()
        took = time.perf_counter() - began
        print(f"demo: {name:<15} {took:6.2f} s  {'  '.join(files)}", flush=True)
        return result

    def total(self):
        return time.perf_counter() - self.started


def contact_sheet(clip, syllables, first_frame, fps, path, columns=6, cell=(213, 160)):
    """One cell per syllable, the clip's frame at its middle, labelled with the syllable."""
    import tempfile

    from PIL import Image, ImageDraw, ImageFont

    chosen = syllables[:columns * 4]
    frames = [first_frame + round((s["start"] + s["end"]) / 2 * fps) - 1 for s in chosen]  # 0-based
    with tempfile.TemporaryDirectory() as folder:
        select = "+".join(f"eq(n\\,{f})" for f in frames)
        subprocess.run(["ffmpeg", "-loglevel", "error", "-i", clip, "-vf", f"select='{select}'", "-vsync", "0",
                        os.path.join(folder, "%03d.png")], check=True)
        images = sorted(os.listdir(folder))
        rows = math.ceil(len(images) / columns)
        label_height = 26
        sheet = Image.new("RGB", (columns * cell[0], rows * (cell[1] + label_height)), (24, 26, 30))
        draw = ImageDraw.Draw(sheet)
        try:
            font = ImageFont.truetype("DejaVuSans.ttf", 18)
        except OSError:
            font = ImageFont.load_default()
        for i, (name, syllable) in enumerate(zip(images, chosen)):
            x, y = (i % columns) * cell[0], (i // columns) * (cell[1] + label_height)
            with Image.open(os.path.join(folder, name)) as frame:
                sheet.paste(frame.convert("RGB").resize(cell), (x, y))
            draw.text((x + 6, y + cell[1] + 3), f"{syllable['text']}  {syllable['start']:.2f} s", fill=(235, 235, 235), font=font)
        sheet.save(path)


def main():
    args = parse_args()
    import addon_utils
    import bpy

    sys.path.insert(0, args.addon_dir)
    steps = Steps()

    def enable():
        addon_utils.enable("rovis_blender", default_set=True, handle_error=lambda error: (_ for _ in ()).throw(error))

    steps.run("add-on", enable)
    from rovis_blender import api, native
    from rovis_blender.adapters import stage

    core = native.require_core()
    try:
        tracks = core.animate(args.text)  # checks the text before anything is written
    except core.InputError as error:
        print(f"rovis: {error}", file=sys.stderr)
        return 1
    print(f"demo: Blender {bpy.app.version_string}; text: {args.text}")
    out = args.out
    paths = {name: os.path.join(out, name) for name in
             ("demo.blend", "demo.glb", "demo.mp4", "guide.wav", "curves.png", "contact_sheet.png")}

    def head():
        bpy.ops.wm.read_homefile(use_empty=True)
        scene = bpy.context.scene
        scene.render.fps, scene.render.fps_base = round(args.fps), round(args.fps) / args.fps
        return api.add_head()

    obj = steps.run("head", head)
    scene = bpy.context.scene
    # The voice first: espeak-ng says the text, and the animation follows its phonemes' times.
    def voice():
        samples, rate, timing = core.speak(args.text, voice="ro", words_per_minute=150)
        core.write_wav(paths["guide.wav"], samples, rate)
        stage.add_guide_sound(scene, paths["guide.wav"], 1, name="RoVis voice")
        return timing

    timing = steps.run("voice", voice, paths["guide.wav"])
    tracks = core.animate(args.text, timing=timing)  # the contact sheet's syllables, on the voice's times
    summary = steps.run("animate", lambda: api.generate(obj, args.text, frame_start=1, caption_mode="WORD",
                                                      caption_display="OBJECT", timing=timing))
    scene.frame_start = 1
    scene.frame_end = args.frames or math.ceil(summary["frame_end"]) + round(args.fps / 4)

    def staging():
        stage.frame_the_face(scene, obj)
        stage.set_render(scene, paths["demo.mp4"], args.quality)

    steps.run("stage", staging)
    steps.run("save .blend", lambda: bpy.ops.wm.save_as_mainfile(filepath=paths["demo.blend"]), paths["demo.blend"])
    steps.run("export .glb", lambda: api.export_gltf(obj, paths["demo.glb"]), paths["demo.glb"])

    frames = scene.frame_end - scene.frame_start + 1
    steps.run(f"render {frames} fr", lambda: stage.render_clip(scene), paths["demo.mp4"])

    def curves():
        env = dict(os.environ, PYTHONPATH=os.path.join(args.addon_dir, "rovis_blender"))
        script = os.path.join(args.addon_dir, "..", "examples", "plot_dominance.py")
        subprocess.run(["/usr/bin/python3", script, args.text, "-o", paths["curves.png"]], env=env, check=True,
                       stdout=subprocess.DEVNULL)

    steps.run("curves", curves, paths["curves.png"])
    steps.run("contact sheet", lambda: contact_sheet(paths["demo.mp4"], tracks.timeline["syllables"], 1, args.fps,
                                                     paths["contact_sheet.png"]), paths["contact_sheet.png"])
    print(f"demo: {summary['keys']} keys, {summary['duration']:.2f} s of speech; all done in {steps.total():.1f} s")
    return 0


if __name__ == "__main__":
    try:
        code = main()
    except Exception:  # noqa: BLE001 - a failed step must end the job non-zero, with its reason
        import traceback

        traceback.print_exc()
        code = 1
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(code)  # Blender's own exit would report 0 for a clean failure

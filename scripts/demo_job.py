"""The main job inside headless Blender (run by scripts/demo): enable the add-on from the
source tree, run the core on the text, print the result and write it to --out.

A text the core cannot read ends the job with its line:column message and exit code 1, never
with a traceback.
"""
import argparse
import os
import sys


def main():
    argv = sys.argv[sys.argv.index("--") + 1:]
    parser = argparse.ArgumentParser(prog="scripts/demo")
    parser.add_argument("--addon-dir", required=True)
    parser.add_argument("--out", required=True)
    parser.add_argument("--text", required=True)
    args = parser.parse_args(argv)

    import addon_utils
    import bpy

    sys.path.insert(0, args.addon_dir)

    def raise_error(error):
        raise error

    addon_utils.enable("rovis_blender", default_set=True, handle_error=raise_error)
    import rovis_blender
    from rovis_blender import logic, native

    core = native.require_core()
    try:
        summary = logic.describe_text(core, args.text)
    except core.InputError as error:
        print(f"rovis: {error}", file=sys.stderr)
        return 1
    print(f"Blender {bpy.app.version_string}, add-on {os.path.dirname(rovis_blender.__file__)}")
    print(logic.format_summary(summary))
    path = os.path.join(args.out, "phonemes.json")
    with open(path, "w", encoding="utf-8") as f:
        f.write(core.phonemize(args.text).to_json())
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    code = main()
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(code)  # Blender's own exit would report 0 for a clean failure

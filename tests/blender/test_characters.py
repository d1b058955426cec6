"""RoVis on characters as animators bring them, built in code to the real structures (rigs.py):
a Ready Player Me avatar (sibling head, teeth and eyes under an armature, ARKit + Oculus keys on
each, mouthClose sculpted on top of jawOpen), an ARKit-only face, an Oculus-only rig without
smile or blink, a VRoid Studio face with only Fcl_* keys, a VRoid export whose ARKit names move
nothing, and Preston Blair mouths. The geometry is measured, not only the key values."""
import importlib
import os

import bpy
import numpy as np
import pytest

import rigs
from test_export import node_check
from glb import Glb
from test_textured_gltf import image_material

TEXT = "Mama bea apă, papa pune mere: bomba!"


def _module(name):
    return importlib.import_module(os.environ["ROVIS_ADDON_MODULE"] + name)


def empty_scene():
    bpy.ops.wm.read_homefile(use_empty=True)
    scene = bpy.context.scene
    scene.render.fps, scene.render.fps_base, scene.frame_start = 24, 1.0, 1
    return scene


def rovis_actions():
    return [a for a in bpy.data.actions if a.get("rovis")]


# (rig builder, preset or None to detect, the preset detection must choose)
RIGS = {
    "vrm_named": (lambda: rigs.vrm_named(), None, "vrm"),
    "ready_player_me/arkit": (lambda: rigs.ready_player_me(), "arkit", "arkit"),
    "ready_player_me/oculus": (lambda: rigs.ready_player_me(), "oculus", "oculus"),
    "arkit_only": (lambda: rigs.arkit_only(), None, "arkit"),
    "oculus_only": (lambda: rigs.oculus_only(), None, "oculus"),
    "vroid": (lambda: rigs.vroid(), None, "vroid"),
    "vroid_with_arkit_names": (lambda: rigs.vroid_with_arkit_names(fcl=False), None, "oculus"),
    "preston_blair": (lambda: rigs.preston_blair(), None, "preston_blair"),
}


@pytest.mark.parametrize("name", sorted(RIGS))
def test_lips_meet_at_every_bilabial_and_the_jaw_drops_for_a(name, api, core):
    """No preset lets the lips overlap by more than 3 mm or stay more than 3 mm apart at the
    middle of an m, p or b; /a/ opens the jaw. On ARKit this needs mouthClose driven no further
    than jawOpen (alone it pushes the lower lip ~2 cm through the upper one)."""
    empty_scene()
    build, preset, detected = RIGS[name]
    parts = build()
    summary = api.generate(parts["head"], TEXT, preset=preset, on_missing="skip")
    assert summary["preset"] == detected, summary["reason"]
    gap, drop = rigs.lips_and_jaw(parts["head"], core, TEXT)
    print(f"rig {name}: preset {summary['preset']}, inner-lip gap at m/p/b {gap:+.1f} mm, jaw drop at /a/ {drop:.1f} mm")
    assert -3.0 <= gap <= 3.0, f"{name}: the lips are {gap:+.1f} mm apart at a bilabial"
    assert drop > 4.0, f"{name}: the jaw drops only {drop:.1f} mm for /a/"


def test_any_part_of_the_character_drives_all_its_meshes(api, core):
    """Generate on the teeth (a sibling) or the armature drives the head, the teeth with the
    tongue, and says which meshes; the lower teeth open with the jaw."""
    empty_scene()
    parts = rigs.ready_player_me()
    for start in (parts["teeth"], parts["armature"], parts["head"]):
        summary = api.generate(start, TEXT, preset="oculus")
        assert {"Wolf3D_Head", "Wolf3D_Teeth"} <= set(summary["meshes"]), summary["meshes"]
        assert "Wolf3D_Body" not in summary["meshes"], "a mesh without shape keys is not driven"
    scene = bpy.context.scene
    opened = []
    for frame in rigs.phoneme_middles(core, TEXT, ("a",)):
        scene.frame_set(int(frame))
        opened.append(1000 * rigs.group_motion(parts["teeth"], "rig.teeth_lower"))
    assert max(opened) > 3.0, f"the lower teeth open with the jaw (at most {max(opened):.1f} mm)"
    cleared = api.clear(parts["armature"])
    assert {"Wolf3D_Head", "Wolf3D_Teeth"} <= set(cleared) and not rovis_actions()


def test_detection_judges_keys_by_what_they_move_and_says_why(api):
    """A VRoid export carried ARKit names whose jawOpen moves nothing: the mouth opened 1 mm with
    ARKit and 8 mm with Oculus. Detection picks Oculus and the summary says why."""
    empty_scene()
    parts = rigs.vroid_with_arkit_names(fcl=False)
    summary = api.generate(parts["head"], "Bună ziua!")
    assert summary["preset"] == "oculus"
    assert "opens the mouth" in summary["reason"] and "ARKit 52" in summary["reason"], summary["reason"]
    with pytest.raises(ValueError, match="jawOpen.*move no vertex"):
        api.generate(parts["head"], "Bună ziua!", preset="arkit")


def test_a_vroid_face_is_detected_and_fills_the_mapping_table(api):
    empty_scene()
    parts = rigs.vroid()
    bpy.context.view_layer.objects.active = parts["head"]
    assert bpy.ops.rovis.mapping_fill() == {"FINISHED"}
    rows = {(r.channel, r.key) for r in parts["head"].rovis_mapping}
    assert ("viseme.a", "Fcl_MTH_A") in rows and ("eyes.blink", "Fcl_EYE_Close") in rows
    parts["head"].rovis_mapping.clear()
    summary = api.generate(parts["head"], "<vesel> Bună ziua! <vesel>")
    assert summary["preset"] == "vroid" and summary["curves"] > 5


def test_a_vrm_files_expression_table_is_used(api, tmp_path):
    """A .vrm carries its own table (VRMC_vrm expressions): read it, and Generate follows it."""
    empty_scene()
    parts = rigs.vroid()
    names = [b.name for b in parts["head"].data.shape_keys.key_blocks[1:]]
    document = {"asset": {"version": "2.0"}, "nodes": [{"name": parts["head"].name, "mesh": 0}],
                "meshes": [{"name": "Face", "extras": {"targetNames": names}}],
                "extensions": {"VRMC_vrm": {"expressions": {"preset": {
                    "aa": {"morphTargetBinds": [{"node": 0, "index": names.index("Fcl_MTH_A"), "weight": 1.0}]},
                    "oh": {"morphTargetBinds": [{"node": 0, "index": names.index("Fcl_MTH_O"), "weight": 1.0}]},
                    "blink": {"morphTargetBinds": [{"node": 0, "index": names.index("Fcl_EYE_Close"), "weight": 1.0}]}}}}}}
    gltf = _module(".logic.gltf")
    path = tmp_path / "avatar.vrm"
    path.write_bytes(gltf.write_glb(document, b""))
    api.store_vrm_expressions(parts["head"], str(path))
    summary = api.generate(parts["head"], "Bună ziua! Ce mai faci?", on_missing="skip")
    assert summary["preset"] == "vrm_table" and "avatar.vrm" in summary["reason"]
    assert summary["curves"] == 3, "only the keys the table binds"


def test_an_oculus_only_rig_reports_the_emotion_and_the_blinks_it_cannot_show(api, capfd):
    empty_scene()
    parts = rigs.oculus_only()
    text = "<vesel> Bună ziua! Mama bea apă, papa pune mere. <vesel>"  # long enough to blink
    summary = api.generate(parts["head"], text)
    assert {"emotion.vesel", "eyes.blink", "tongue"} <= set(summary["skipped"])
    said = "\n".join(summary["diagnostics"])
    assert "<vesel>" in said and "will not blink" in said and "tongue will not move" in said
    bpy.context.view_layer.objects.active = parts["head"]
    bpy.context.scene.rovis.text = text
    assert bpy.ops.rovis.generate() == {"FINISHED"}
    reported = capfd.readouterr()
    assert "will not blink" in reported.out + reported.err, "the operator reports it too"


def test_a_misspelt_channel_in_the_table_is_an_error_naming_the_nearest(api):
    empty_scene()
    parts = rigs.oculus_only()
    head = parts["head"]
    for channel, key in (("viseme.a", "viseme_aa"), ("viseme.aa", "viseme_aa")):
        row = head.rovis_mapping.add()
        row.channel, row.key, row.weight = channel, key, 1.0
    bpy.context.view_layer.objects.active = head
    with pytest.raises(RuntimeError, match="row 2: 'viseme.aa' is not a RoVis channel; did you mean 'viseme.a'"):
        bpy.ops.rovis.generate(text="mama")
    assert not rovis_actions(), "nothing written"


def _jaw(head):
    return head.data.shape_keys.key_blocks["jawOpen"]


@pytest.mark.parametrize("when", ["before", "after"])
def test_keys_the_user_adds_never_land_in_rovis_action_and_survive(api, when):
    """Keys added with keyframe_insert (what the I key and the Dope Sheet call), before or after
    Generate, whichever action was active, survive Generate, Generate again and Clear."""
    empty_scene()
    head = rigs.arkit_only()["head"]
    if when == "after":
        api.generate(head, TEXT)
    block = _jaw(head)
    for frame, value in ((10, 0.0), (30, 0.0)):
        block.value = value
        block.keyframe_insert("value", frame=frame)
    user_action = head.data.shape_keys.animation_data.action
    assert user_action is not None and not user_action.get("rovis"), "the keys went to the user's action"
    animation = _module(".adapters.animation")
    for _ in range(2):
        api.generate(head, TEXT)
        assert all("jawOpen" not in animation.curves(a) or a.get("rovis") == "override" for a in rovis_actions())
    api.clear(head)
    kept = animation.curves(user_action)
    assert [k.co[0] for k in kept["jawOpen"].keyframe_points] == [10.0, 30.0]
    assert head.data.shape_keys.animation_data.action == user_action and not rovis_actions()


def test_hand_keys_override_rovis_only_between_the_first_and_last(api, core):
    """Keying jawOpen on frames 10-30 used to silence the jaw for the rest of the clip."""
    empty_scene()
    head = rigs.arkit_only()["head"]
    block = _jaw(head)
    for frame in (10, 30):
        block.value = 0.0
        block.keyframe_insert("value", frame=frame)
    summary = api.generate(head, TEXT, density="frames")
    assert summary["overrides"] == [f"{head.name}: jawOpen frames 10-30"]
    scene = bpy.context.scene
    later = [f for f in rigs.phoneme_middles(core, TEXT, ("a",)) if f > 34]
    assert later
    opened = []
    for frame in later:
        scene.frame_set(int(round(frame)))
        opened.append(block.value)
    assert max(opened) > 0.2, "RoVis plays after the user's last key"
    for frame in (12, 20, 28):
        scene.frame_set(frame)
        assert block.value == pytest.approx(0.0, abs=1e-6), "the user's keys win inside their range"
    weights = _module(".adapters.animation").key_weights(head, ["jawOpen"], np.arange(1, 80))[:, 0]
    for frame in range(1, 80, 7):
        scene.frame_set(frame)
        assert weights[frame - 1] == pytest.approx(block.value, abs=1e-5), "export samples what Blender plays"


def test_rovis_finds_its_animation_after_renames_and_in_a_copied_or_linked_file(api, tmp_path):
    empty_scene()
    parts = rigs.ready_player_me()
    api.generate(parts["armature"], TEXT, preset="oculus")
    count = len(rovis_actions())
    head = parts["head"]
    head.name, head.data.name, head.data.shape_keys.name = "Renamed", "Renamed mesh", "Renamed keys"
    parts["armature"].name = "Rig"
    api.generate(head, "Bună ziua!", preset="oculus")
    assert len(rovis_actions()) == count, "the old animation was replaced, not left playing"
    tracks = head.data.shape_keys.animation_data.nla_tracks
    assert len([t for t in tracks if t.strips and t.strips[0].action.get("rovis")]) == 1
    path = str(tmp_path / "copy.blend")
    bpy.ops.wm.save_as_mainfile(filepath=path, copy=True)
    bpy.ops.wm.open_mainfile(filepath=path)
    api.clear(bpy.data.objects["Rig"])
    assert not rovis_actions() and all(len(o.data.shape_keys.animation_data.nla_tracks) == 0
                                       for o in bpy.data.objects if o.type == "MESH" and o.data.shape_keys
                                       and o.data.shape_keys.animation_data)
    # Linked into another file, RoVis still knows its own tracks there.
    bpy.ops.wm.open_mainfile(filepath=path)
    api.generate(bpy.data.objects["Rig"], "Bună ziua!", preset="oculus")
    bpy.ops.wm.save_as_mainfile(filepath=path)
    empty_scene()
    with bpy.data.libraries.load(path, link=True) as (source, target):
        target.objects = [n for n in source.objects]
    for obj in target.objects:
        bpy.context.scene.collection.objects.link(obj)
    animation = _module(".adapters.animation")
    assert animation.rovis_curves(bpy.data.objects["Renamed"]), "found by RoVis's mark in the linked file"


def test_the_whole_character_exports_with_skin_skeleton_and_one_clip(api, tmp_path):
    empty_scene()
    parts = rigs.ready_player_me()
    armature = parts["armature"]
    bone = armature.pose.bones["Head"]
    bone.rotation_mode = "XYZ"
    for frame, angle in ((1, 0.0), (20, 0.3), (40, 0.0)):
        bone.rotation_euler = (0.0, 0.0, angle)
        bone.keyframe_insert("rotation_euler", frame=frame)
    api.generate(parts["head"], "<vesel> Bună ziua! <vesel>", preset="oculus", on_missing="skip")
    path = str(tmp_path / "avatar.glb")
    summary = api.export_gltf(parts["teeth"], path)  # any part means the whole character
    glb = Glb(path)
    names = {n.get("name") for n in glb.json["nodes"]}
    assert {"Wolf3D_Head", "Wolf3D_Teeth", "EyeLeft", "EyeRight", "Wolf3D_Body", "Head", "Hips"} <= names, names
    assert glb.json.get("skins") and len(glb.json["skins"][0]["joints"]) >= 4
    (clip,) = glb.json["animations"]
    assert clip["name"] == "RoVis"
    paths = {(glb.json["nodes"][c["target"]["node"]].get("name"), c["target"]["path"]) for c in clip["channels"]}
    assert {("Wolf3D_Head", "weights"), ("Wolf3D_Teeth", "weights"), ("Head", "rotation")} <= paths, paths
    report = node_check(path)
    assert report["errors"] == 0 and report["three"] == "loaded"
    assert any(m.get("skinned") for m in report["meshes"])
    print(f"export: {summary['bytes'] / 1e6:.2f} MB in {summary['seconds']:.2f} s")
    text_form = str(tmp_path / "avatar.gltf")
    api.export_gltf(parts["head"], text_form)
    assert os.path.isfile(str(tmp_path / "avatar.bin"))
    assert node_check(text_form)["errors"] == 0, "a .gltf with its .bin validates too"
    separate = str(tmp_path / "separate.glb")
    api.export_gltf(parts["armature"], separate, clips="separate")
    assert [a["name"] for a in Glb(separate).json["animations"]][-1] == "RoVis"
    assert len(Glb(separate).json["animations"]) == 2


def test_the_caption_sits_under_the_face_not_at_the_feet(api):
    empty_scene()
    parts = rigs.ready_player_me()
    api.generate(parts["armature"], "Bună ziua!", preset="oculus", caption_mode="WORD", caption_display="OBJECT")
    caption = bpy.data.objects["RoVis Caption"]
    face_bottom = min((parts["head"].matrix_world @ v.co).z for v in parts["head"].data.vertices)
    assert parts["armature"].location.z < 0.01 and face_bottom > 1.3
    assert face_bottom - 0.15 < caption.location.z < face_bottom + 0.01, caption.location


def test_a_textured_skinned_character_exports_with_its_textures(api, tmp_path):
    """Third-party characters are textured: the export keeps the images, and the checker (the
    Khronos validator, then three.js) loads them."""
    empty_scene()
    parts = rigs.ready_player_me()
    image = bpy.data.images.new("skin", 32, 16)
    image.pixels.foreach_set(np.tile([0.8, 0.6, 0.5, 1.0], 32 * 16).astype(np.float32))
    image.pack()
    material = image_material("Wolf3D_Skin", image)
    parts["head"].data.materials.append(material)
    parts["head"].data.uv_layers.new(name="UVMap")
    api.generate(parts["head"], "Bună ziua!", preset="oculus")
    path = str(tmp_path / "textured.glb")
    api.export_gltf(parts["armature"], path)
    report = node_check(path)
    assert report["errors"] == 0 and report["three"] == "loaded" and not report["imageErrors"]
    assert report["textures"]["loaded"] == 1 and report["textures"]["images"][0]["width"] == 32
    assert any(m["baseColorMap"] for m in report["materials"] if m["name"] == "Wolf3D_Skin")


def test_a_table_filled_from_the_arkit_preset_keeps_the_lips_together(api, core):
    """Fill from Preset copies mouthClose's 'times jawOpen' and the sealed keys into the rows, so
    the table Generates what the preset does, lips and all."""
    empty_scene()
    head = rigs.arkit_only()["head"]
    bpy.context.view_layer.objects.active = head
    bpy.context.scene.rovis.preset = "arkit"
    assert bpy.ops.rovis.mapping_fill() == {"FINISHED"}
    close = next(r for r in head.rovis_mapping if r.key == "mouthClose")
    assert close.times == "jawOpen" and any(r.sealed for r in head.rovis_mapping)
    bpy.context.scene.rovis.preset = "AUTO"
    summary = api.generate(head, TEXT)
    assert summary["preset"] == "custom"
    gap, drop = rigs.lips_and_jaw(head, core, TEXT)
    assert -3.0 <= gap <= 3.0 and drop > 4.0, (gap, drop)

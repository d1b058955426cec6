"""The third-party-style test rigs of rigs.py check out: structure, key names, and the sculpts
(measured on the evaluated mesh) that RoVis's tests rely on. Needs only bpy."""
import time

import bpy
import numpy as np
import pytest

import rigs

MM = 0.001


def fresh():
    bpy.ops.wm.read_homefile(use_empty=True)


def keys_of(ob):
    return [kb.name for kb in ob.data.shape_keys.key_blocks][1:] if ob.data.shape_keys else []


def measure(rig, values):
    """Set only these keys (on every keyed mesh) and measure the face."""
    rigs.reset_keys(rig["keyed"])
    rigs.set_keys(rig["keyed"], values)
    return rigs.inner_lip_gap(rig["face"])


@pytest.fixture
def rpm():
    fresh()
    return rigs.ready_player_me()


def test_key_name_lists():
    assert len(rigs.ARKIT) == len(set(rigs.ARKIT)) == 52
    assert len(rigs.OCULUS) == len(set(rigs.OCULUS)) == 15
    assert len(rigs.VROID) == len(set(rigs.VROID)) == 44
    assert {"jawOpen", "mouthClose", "tongueOut", "eyeLookInLeft", "mouthShrugUpper", "cheekPuff"} <= set(rigs.ARKIT)


def test_ready_player_me_structure(rpm):
    arm = rpm["armature"]
    assert arm.name == "Armature" and arm.type == "ARMATURE" and tuple(arm.location) == (0, 0, 0)
    assert {"Hips", "Spine", "Neck", "Head", "LeftEye", "RightEye"} <= set(arm.data.bones.keys())
    assert arm.data.bones["Head"].parent.name == "Neck" and arm.data.bones["Neck"].parent.name == "Spine"
    assert arm.data.bones["Head"].head_local.z == pytest.approx(1.6, abs=0.05)
    names = ["Wolf3D_Head", "Wolf3D_Teeth", "EyeLeft", "EyeRight", "Wolf3D_Body"]
    assert sorted(c.name for c in arm.children) == sorted(names)
    for name in names:
        ob = bpy.data.objects[name]
        mods = [m for m in ob.modifiers if m.type == "ARMATURE"]
        assert ob.parent == arm and len(mods) == 1 and mods[0].object == arm
        assert any(g.name in arm.data.bones for g in ob.vertex_groups)
    expected = list(rigs.ARKIT + rigs.OCULUS)
    for ob in rpm["keyed"]:
        assert keys_of(ob) == expected
    assert rpm["body"].data.shape_keys is None
    assert {"Hips", "Spine"} <= set(rpm["body"].vertex_groups.keys())
    head, teeth = rpm["head"], rpm["teeth"]
    assert {rigs.LIP_UPPER, rigs.LIP_LOWER, rigs.CHIN} <= set(head.vertex_groups.keys())
    assert {rigs.TEETH_LOWER, rigs.TONGUE} <= set(teeth.vertex_groups.keys())
    assert 1000 <= len(head.data.vertices) <= 5000


def test_landmarks_sit_on_the_midline_about_1_6_m_above_the_feet(rpm):
    head = rpm["head"]
    for group in (rigs.LIP_UPPER, rigs.LIP_LOWER, rigs.CHIN):
        p = rigs.basis_positions(head, group)
        assert 1 <= len(p) <= 5 and np.abs(p[:, 0]).max() <= 5 * MM
        assert 1.5 <= p[:, 2].mean() - rpm["armature"].location.z <= 1.7
    # The two inner-lip lines are distinct vertices at the same place: a real slit.
    up, lo = rigs.group_indices(head, rigs.LIP_UPPER), rigs.group_indices(head, rigs.LIP_LOWER)
    assert not set(up) & set(lo)
    assert np.allclose(rigs.basis_positions(head)[up], rigs.basis_positions(head)[lo])
    assert rigs.basis_positions(head)[:, 2].min() > 1.45


def test_rest_pose_lips_touch_and_the_armature_moves_nothing(rpm):
    assert measure(rpm, {}) == pytest.approx(0.0, abs=0.01 * MM)
    for ob in rpm["keyed"] + [rpm["body"]]:
        assert rigs.group_motion(ob) < 1e-6


def test_jaw_open_opens_the_lips_and_carries_the_lower_teeth_and_tongue(rpm):
    gap = measure(rpm, {"jawOpen": 1.0})
    assert 20 * MM <= gap <= 25 * MM
    assert 19 * MM <= rigs.jaw_drop(rpm["face"]) <= 26 * MM
    teeth = rpm["teeth"]
    assert rigs.group_motion(teeth, rigs.TEETH_LOWER) > 15 * MM
    assert rigs.group_motion(teeth, rigs.TONGUE) > 15 * MM
    upper = [i for i in range(len(teeth.data.vertices)) if i not in set(rigs.group_indices(teeth, rigs.TEETH_LOWER))
             and i not in set(rigs.group_indices(teeth, rigs.TONGUE))]
    assert np.abs(rigs.evaluated_positions(teeth)[upper] - rigs.basis_positions(teeth)[upper]).max() < 1e-6
    # The hinge is the jaw's: the upper lip and the eyes stay.
    assert rigs.group_motion(rpm["face"], rigs.LIP_UPPER) < 0.1 * MM
    assert all(rigs.group_motion(eye) < 1e-6 for eye in rpm["eyes"])


def test_mouth_close_is_the_corrective_on_top_of_jaw_open(rpm):
    alone = measure(rpm, {"mouthClose": 1.0})
    assert alone < -15 * MM                      # the lower lip goes up through the upper one
    combined = measure(rpm, {"jawOpen": 1.0, "mouthClose": 1.0})
    assert abs(combined) < 1 * MM
    assert rigs.jaw_drop(rpm["face"]) > 19 * MM  # ...over an open jaw
    assert rigs.key_motion(rpm["teeth"], "mouthClose") == 0.0


def test_oculus_visemes(rpm):
    assert -2 * MM <= measure(rpm, {"viseme_PP": 1.0}) <= 0.0
    assert 16 * MM <= measure(rpm, {"viseme_aa": 1.0}) <= 20 * MM
    assert 6 * MM <= measure(rpm, {"viseme_O": 1.0}) <= 10 * MM
    assert 3 * MM <= measure(rpm, {"viseme_U": 1.0}) <= 5 * MM
    assert 0 < measure(rpm, {"viseme_I": 1.0}) < measure(rpm, {"viseme_E": 1.0}) < 10 * MM
    assert all(rigs.key_motion(ob, "viseme_sil") == 0.0 for ob in rpm["keyed"])
    # f/v: the lower lip goes back (+Y) toward the upper teeth.
    measure(rpm, {"viseme_FF": 1.0})
    face = rpm["face"]
    low = rigs.group_indices(face, rigs.LIP_LOWER)
    assert (rigs.evaluated_positions(face)[low, 1] - rigs.basis_positions(face)[low, 1]).mean() > 3 * MM
    # Rounded visemes push the lips forward (-Y) and draw the corners in.
    for key in ("viseme_O", "viseme_U"):
        measure(rpm, {key: 1.0})
        d = rigs.evaluated_positions(face) - rigs.basis_positions(face)
        assert d[rigs.group_indices(face, rigs.LIP_UPPER), 1].mean() < -4 * MM
        # The lip vertices near the corners move toward the midline.
        rest = rigs.basis_positions(face)
        near = ((np.abs(rest[:, 0]) > 15 * MM) & (np.abs(rest[:, 0]) < 25 * MM)
                & (np.abs(rest[:, 2] - rigs.Z_M) < 1 * MM) & (rest[:, 1] < -0.06))
        assert (d[near, 0] * np.sign(rest[near, 0]) < -2 * MM).all()


def test_every_key_is_a_distinct_motion_and_mouth_keys_leave_the_eyes_alone(rpm):
    head, teeth, eye_l, eye_r = rpm["keyed"]
    deltas = {}
    for key in rigs.ARKIT + rigs.OCULUS:
        if key == "viseme_sil":
            continue
        motion = max(rigs.key_motion(ob, key) for ob in rpm["keyed"])
        assert motion > 1 * MM, key
        kb = head.data.shape_keys.key_blocks
        a, b = np.empty(len(head.data.vertices) * 3), np.empty(len(head.data.vertices) * 3)
        kb["Basis"].data.foreach_get("co", a)
        kb[key].data.foreach_get("co", b)
        deltas[key] = np.round(b - a, 6).tobytes()
    heads_only = {k: v for k, v in deltas.items() if not k.startswith("eyeLook")}
    assert len(set(heads_only.values())) == len(heads_only)
    for key in ("jawOpen", "mouthSmileLeft", "mouthClose", "viseme_aa", "tongueOut"):
        assert rigs.key_motion(eye_l, key) == 0.0
    assert rigs.key_motion(eye_l, "eyeLookUpLeft") > 1 * MM and rigs.key_motion(eye_r, "eyeLookUpLeft") == 0.0
    assert rigs.key_motion(teeth, "tongueOut") > 20 * MM and rigs.key_motion(teeth, "mouthSmileLeft") == 0.0


def test_left_is_the_characters_left(rpm):
    face = rpm["face"]
    for key, sign in (("eyeBlinkLeft", 1), ("eyeBlinkRight", -1), ("mouthSmileLeft", 1)):
        measure(rpm, {key: 1.0})
        d = np.linalg.norm(rigs.evaluated_positions(face) - rigs.basis_positions(face), axis=1)
        x = rigs.basis_positions(face)[np.argmax(d), 0]
        assert np.sign(x) == sign, key
    # The smile lifts the left corner.
    measure(rpm, {"mouthSmileLeft": 1.0})
    d = rigs.evaluated_positions(face) - rigs.basis_positions(face)
    assert d[np.argmax(np.linalg.norm(d, axis=1)), 2] > 3 * MM
    # The blink closes the upper lid downward over the eye.
    measure(rpm, {"eyeBlinkLeft": 1.0})
    d = rigs.evaluated_positions(face) - rigs.basis_positions(face)
    assert d[:, 2].min() < -10 * MM


def test_dead_keys_exist_but_move_nothing():
    fresh()
    rig = rigs.ready_player_me(dead_keys=("jawOpen", "mouthClose"))
    for ob in rig["keyed"]:
        assert "jawOpen" in keys_of(ob)
        assert rigs.key_motion(ob, "jawOpen") == 0.0 and rigs.key_motion(ob, "mouthClose") == 0.0
    assert measure(rig, {"jawOpen": 1.0}) == pytest.approx(0.0, abs=1e-6)
    assert measure(rig, {"viseme_aa": 1.0}) > 15 * MM


def test_oculus_only_has_exactly_the_15_visemes():
    fresh()
    rig = rigs.oculus_only()
    for ob in rig["keyed"]:
        assert keys_of(ob) == list(rigs.OCULUS)
    assert "mouthSmile" not in keys_of(rig["face"]) and "eyeBlinkLeft" not in keys_of(rig["face"])
    assert 16 * MM <= measure(rig, {"viseme_aa": 1.0}) <= 20 * MM


def test_arkit_only():
    fresh()
    rig = rigs.arkit_only()
    assert keys_of(rig["face"]) == list(rigs.ARKIT) == keys_of(rig["teeth"])
    assert rig["face"].location.z == 0.0 and rig["face"].parent is None
    assert 20 * MM <= measure(rig, {"jawOpen": 1.0}) <= 25 * MM
    assert measure(rig, {"mouthClose": 1.0}) < -15 * MM
    assert abs(measure(rig, {"jawOpen": 1.0, "mouthClose": 1.0})) < 1 * MM


def test_vroid():
    fresh()
    rig = rigs.vroid()
    arm, face = rig["armature"], rig["face"]
    assert arm.name == "Armature" and tuple(arm.location) == (0, 0, 0) and "J_Bip_C_Head" in arm.data.bones
    assert face.name == "Face" and keys_of(face) == list(rigs.VROID)
    assert rig["body"].name == "Body" and rig["hair"].name == "Hair"
    for ob in (face, rig["body"], rig["hair"]):
        assert ob.parent == arm and ob.modifiers[0].type == "ARMATURE"
    assert rig["body"].data.shape_keys is None and rig["hair"].data.shape_keys is None
    assert {rigs.TEETH_LOWER, rigs.TONGUE, rigs.LIP_UPPER} <= set(face.vertex_groups.keys())
    assert measure(rig, {}) == pytest.approx(0.0, abs=1e-5)
    gap_a = measure(rig, {"Fcl_MTH_A": 1.0})
    assert 10 * MM <= gap_a <= 20 * MM
    assert rigs.group_motion(face, rigs.TEETH_LOWER) > 8 * MM
    assert 7 * MM <= measure(rig, {"Fcl_MTH_O": 1.0}) <= 13 * MM
    measure(rig, {"Fcl_EYE_Close": 1.0})
    d = rigs.evaluated_positions(face) - rigs.basis_positions(face)
    assert d[:, 2].min() < -10 * MM
    x = rigs.basis_positions(face)[:, 0]
    assert d[x > 0, 2].min() < -10 * MM and d[x < 0, 2].min() < -10 * MM   # both eyes
    # Joy smiles and closes the eyes.
    assert rigs.key_motion(face, "Fcl_ALL_Joy") > 10 * MM
    assert rigs.key_motion(face, "Fcl_ALL_Neutral") == 0.0
    for key in rigs.VROID[1:]:
        assert rigs.key_motion(face, key) > 0.5 * MM, key


def test_vroid_with_arkit_names_has_dead_speech_keys_and_live_visemes():
    fresh()
    rig = rigs.vroid_with_arkit_names()
    face = rig["face"]
    names = keys_of(face)
    assert set(rigs.ARKIT) <= set(names) and set(rigs.OCULUS) <= set(names)
    for key in rigs.VROID_DEAD_ARKIT:
        assert rigs.key_motion(face, key) == 0.0, key
    assert measure(rig, {"jawOpen": 1.0}) == pytest.approx(0.0, abs=1e-6)
    assert measure(rig, {"viseme_aa": 1.0}) >= 8 * MM
    assert rigs.key_motion(face, "eyeBlinkLeft") > 5 * MM and rigs.key_motion(face, "mouthSmileLeft") > 3 * MM


def test_preston_blair():
    fresh()
    rig = rigs.preston_blair()
    assert keys_of(rig["face"]) == list(rigs.PRESTON_BLAIR)
    assert -2 * MM <= measure(rig, {"A": 1.0}) <= 0.0
    b = measure(rig, {"B": 1.0})
    assert rigs.group_motion(rig["teeth"], rigs.TEETH_LOWER) < 1.5 * MM and b > 3 * MM
    assert measure(rig, {"D": 1.0}) > measure(rig, {"C": 1.0}) > b
    assert measure(rig, {"D": 1.0}) > 20 * MM
    assert rigs.key_motion(rig["teeth"], "H") > rigs.key_motion(rig["teeth"], "C")
    assert all(rigs.key_motion(ob, "X") == 0.0 for ob in rig["keyed"])


def test_two_rigs_side_by_side_with_prefixes():
    fresh()
    a = rigs.ready_player_me(name_prefix="A_")
    b = rigs.vroid(name_prefix="B_")
    assert a["head"].name == "A_Wolf3D_Head" and b["face"].name == "B_Face"
    assert a["armature"].name == "A_Armature"
    assert measure(a, {"jawOpen": 1.0}) > 20 * MM
    assert measure(b, {}) == pytest.approx(0.0, abs=1e-5)


@pytest.mark.parametrize("build", [rigs.ready_player_me, rigs.oculus_only, rigs.arkit_only, rigs.vroid,
                                   rigs.vroid_with_arkit_names, rigs.preston_blair])
def test_each_rig_builds_quickly(build):
    fresh()
    start = time.perf_counter()
    build()
    assert time.perf_counter() - start < 1.0

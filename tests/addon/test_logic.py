"""The add-on's bpy-free logic, with plain pytest and no Blender."""
import pytest

import rovis
from rovis_blender import logic


def test_describe_text_counts_phoneme_classes():
    summary = logic.describe_text(rovis, "Bună ziua!")
    # b u n ə | z i w a: 4 vowels... u ə i a, one semivowel w, three consonants b n z
    assert (summary.vowels, summary.semivowels, summary.consonants) == (4, 1, 3)
    assert summary.words == [("bună", "bu-nă", "b u n ə"), ("ziua", "zi-ua", "z i w a")]
    assert summary.core_version == rovis.__version__


def test_summary_lists_emotions_pauses_and_warnings():
    summary = logic.describe_text(rovis, "<vesel> Ce faci? <vesel> 😀")
    assert summary.events == ["happy starts (1)", "pause 0.45 s (question)", "happy ends"]
    assert len(summary.warnings) == 1 and summary.warnings[0].startswith("1:26 ")


def test_format_summary_first_line_fits_a_status_bar():
    lines = logic.format_summary(logic.describe_text(rovis, "Ce mai faci?")).splitlines()
    assert lines[0].startswith(f"RoVis {rovis.__version__}: 3 words")
    assert len(lines[0]) < 100
    assert lines[2] == "syllables:  ce mai faci"


def test_importing_the_logic_needs_no_bpy():
    import sys

    assert "bpy" not in sys.modules


def test_bad_text_raises_input_error_for_the_operator_to_report():
    with pytest.raises(rovis.InputError):
        logic.describe_text(rovis, "<vesle> Bună")


def test_cutaway_keeps_the_right_half_and_the_whole_tongue():
    import numpy as np

    positions = np.array([[-0.01, 0, 0], [0.0, 0, 0], [0.02, 0, 0]], dtype=np.float32)
    assert logic.head.cutaway_vertices(positions, "head").tolist() == [0, 1]  # the midline stays
    assert logic.head.cutaway_vertices(positions, "tongue").tolist() == [0, 1, 2]


def test_transparency_maps_to_an_opacity_and_refuses_nonsense():
    assert logic.head.opacity_for(0.0) == 1.0
    assert 0.0 < logic.head.opacity_for(1.0) < 0.1  # a faint outline of the face stays
    with pytest.raises(ValueError, match="transparency"):
        logic.head.opacity_for(1.5)


def test_every_material_slot_of_the_head_has_a_look():
    slots = {slot for part in rovis.build_head(0) for slot in part["materials"]}
    assert {"skin", "lips", "teeth", "gums", "tongue", "cavity", "eyes"} <= slots
    assert slots <= set(logic.head.LOOKS)
    names = [logic.head.part_object_name("Ana", part["name"]) for part in rovis.build_head(0)]
    assert names == ["Ana", "Ana.teeth", "Ana.tongue", "Ana.eyes", "Ana.section"]

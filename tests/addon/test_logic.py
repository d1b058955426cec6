"""The add-on's bpy-free logic, with plain pytest and no Blender."""
import pytest

import rovis
from rovis_blender import logic


def test_describe_text_counts_letter_classes():
    summary = logic.describe_text(rovis, "Bună ziua!")
    assert (summary.vowels, summary.consonants, summary.other) == (5, 3, 2)
    assert summary.normalized == "Bună ziua!"
    assert summary.core_version == rovis.__version__


def test_format_summary_first_line_fits_a_status_bar():
    lines = logic.format_summary(logic.describe_text(rovis, "Ce mai faci?")).splitlines()
    assert lines[0].startswith(f"RoVis {rovis.__version__}:")
    assert len(lines[0]) < 100
    assert lines[2] == "classes:    CV.CVV.CVCV."


def test_importing_the_logic_needs_no_bpy():
    import sys

    assert "bpy" not in sys.modules


def test_bad_text_raises_input_error_for_the_operator_to_report():
    with pytest.raises(rovis.InputError):
        logic.describe_text(rovis, b"Bun\xe3 ziua")  # Latin-1 bytes, not UTF-8

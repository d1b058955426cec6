"""The bundled head, bpy-free: its materials' looks, which vertices the cut-away keeps, and the
names Blender gives its parts. The Blender side (adapters/head.py) only applies these."""
from dataclasses import dataclass

import numpy as np

HEAD_NAME = "RoVis Head"
CUTAWAY_GROUP = "rovis.cutaway"
CUTAWAY_MODIFIER = "RoVis Cut-away"
UPPER_FACE_GROUP = "rovis.upper_face"  # where the emotions' masks start
# The parts that transparency makes see-through: everything in front of the tongue.
SEE_THROUGH = ("skin", "lips", "brows", "teeth", "gums", "cavity")


@dataclass(frozen=True)
class Look:
    color: tuple  # linear RGB
    roughness: float
    subsurface: float = 0.0


LOOKS = {
    "skin": Look((0.80, 0.55, 0.45), 0.55, 0.15),
    "lips": Look((0.62, 0.26, 0.26), 0.45, 0.15),
    "brows": Look((0.16, 0.10, 0.07), 0.8),
    "cavity": Look((0.40, 0.10, 0.12), 0.35),
    "gums": Look((0.78, 0.36, 0.40), 0.4),
    "teeth": Look((0.92, 0.90, 0.82), 0.25),
    "tongue": Look((0.82, 0.36, 0.40), 0.4, 0.1),
    "eyes": Look((0.92, 0.92, 0.90), 0.1),
    "iris": Look((0.20, 0.35, 0.55), 0.2),
    "pupil": Look((0.01, 0.01, 0.01), 0.1),
    "section": Look((0.86, 0.62, 0.58), 0.7),  # the cut tissue, lighter than the skin
    # The wolf (rovis.build_wolf_head): grey fur, a black nose, pink inner ears.
    "fur": Look((0.45, 0.42, 0.38), 0.9),
    "nose": Look((0.05, 0.04, 0.04), 0.3),
    "ear_inner": Look((0.70, 0.52, 0.50), 0.7),
}
WOLF_NAME = "RoVis Wolf"
# The part that only the cut-away shows.
SECTION_PART = "section"


def material_name(slot):
    return f"RoVis {slot}"


def part_object_name(head_name, part):
    """The main part (head, wolf) takes the character's name; the others hang under it as 'Name.teeth'..."""
    return head_name if part in ("head", "wolf") else f"{head_name}.{part}"


def cutaway_vertices(positions, part):
    """The vertices a mid-sagittal cut keeps: the character's right half (x <= 0), where the
    midline is an exact edge loop. The tongue stays whole so that it can be watched; the teeth
    are cut by whole teeth and the gums at their midline ring."""
    if part == "tongue":
        return np.arange(len(positions), dtype=np.int32)
    return np.flatnonzero(np.asarray(positions)[:, 0] <= 1e-6).astype(np.int32)


def mask_group_name(key):
    """The vertex group that masks an emotion's key: rovis.mask.<channel>."""
    return f"rovis.mask.{key}"


def opacity_for(transparency):
    """Transparency 0 is opaque skin, 1 the most see-through (a faint outline stays, so that the
    face is still there around the tongue)."""
    if not 0.0 <= transparency <= 1.0:
        raise ValueError(f"transparency must be in [0, 1], not {transparency}")
    return 1.0 - 0.92 * float(transparency)

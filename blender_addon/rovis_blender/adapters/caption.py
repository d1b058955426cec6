"""Captions for lip-reading practice, kept in step with the frame: drawn over the 3D View
(an overlay, never rendered) or as a text object (rendered, exported)."""
import json
import os
import sys

import bpy
from bpy.app.handlers import persistent

from ..logic import caption as logic

OBJECT = "RoVis Caption"
PROPERTY = "rovis_caption"
DISPLAYS = (("OVERLAY", "Overlay", "Drawn over the 3D View while it plays; not rendered"),
            ("OBJECT", "Text object", "A text object under the head, in renders and exports"))
_overlay = None
last_drawn = ""  # what the overlay drew last, for the GUI test


def romanian_font():
    """A font with the Romanian letters, packed into the .blend; None if this system has none."""
    addon_folder = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    for path in logic.romanian_font_candidates(addon_folder, sys.platform, os.environ.get("WINDIR", "C:\\Windows")):
        if os.path.isfile(path):
            # abspath: the system's own spelling (Blender for Windows under Wine is handed POSIX paths)
            font = bpy.data.fonts.load(os.path.abspath(path), check_existing=True)
            if font.packed_file is None:
                font.pack()
            return font
    return None


def _material():
    material = bpy.data.materials.get(OBJECT) or bpy.data.materials.new(OBJECT)
    material.diffuse_color = (0.02, 0.02, 0.03, 1.0)  # dark: it reads over skin and background alike
    return material


def under_the_face(face):
    """(location, text size) for a caption just below the chin and in front of the face, from the
    face mesh's world bounds: a character's origin is often at its feet, 1.6 m lower."""
    from mathutils import Vector

    corners = [face.matrix_world @ Vector(corner) for corner in face.bound_box]
    low, high = [min(c[i] for c in corners) for i in range(3)], [max(c[i] for c in corners) for i in range(3)]
    width, height = high[0] - low[0], high[2] - low[2]
    location = Vector(((low[0] + high[0]) / 2, low[1] - 0.05 * width, low[2] - 0.12 * height))
    return location, max(0.005, 0.18 * width)


def set_caption(scene, entries, frame_start, fps, display="OVERLAY", anchor=None):
    """Stores the caption timeline on the scene; as an OBJECT it also makes sure the text
    object exists."""
    if not entries:
        scene.pop(PROPERTY, None)
        update(scene)
        return None
    scene[PROPERTY] = json.dumps({"start": frame_start, "fps": fps, "display": display, "entries": entries})
    obj = bpy.data.objects.get(OBJECT)
    if display == "OBJECT":
        if obj is None:
            obj = bpy.data.objects.new(OBJECT, bpy.data.curves.new(OBJECT, "FONT"))
            obj.data.size, obj.data.align_x = 0.03, "CENTER"
            font = romanian_font()
            if font is not None:
                obj.data.font = font
            obj.data.materials.append(_material())
            obj.rotation_euler = (1.5708, 0.0, 0.0)  # upright, facing the front view
            if anchor is not None:
                obj.location, obj.data.size = under_the_face(anchor)
        if obj.name not in scene.collection.all_objects:
            scene.collection.objects.link(obj)
    update(scene)
    return obj


def caption_now(scene):
    """(the caption at the scene's frame, its display), or ('', None) without one."""
    parsed = logic.parse_stored(scene.get(PROPERTY))
    if parsed is None:  # none, or broken: ignored (the next Generate writes a good one)
        return "", None
    start, fps, display, entries = parsed
    rovis = getattr(scene, "rovis", None)
    if rovis is not None and rovis.hide_text:  # lip-reading practice: no caption gives a word away
        return "", display
    return logic.caption_at(entries, (scene.frame_current - start) / fps), display


def update(scene, *_):
    text, display = caption_now(scene)
    obj = bpy.data.objects.get(OBJECT)
    if obj is not None and obj.type == "FONT":
        body = text if display == "OBJECT" else ""
        if obj.data.body != body:
            obj.data.body = body


def draw_overlay():
    """Draws the caption at the bottom centre of the 3D View, large, with a shadow."""
    global last_drawn
    import blf

    context = bpy.context
    text, display = caption_now(context.scene)
    if display != "OVERLAY" or not text:
        last_drawn = ""
        return
    region = context.region
    scale = context.preferences.system.ui_scale
    font = 0
    size = round(36 * scale)
    if bpy.app.version < (4, 0, 0):
        blf.size(font, size, 72)
    else:
        blf.size(font, size)
    width, _ = blf.dimensions(font, text)
    blf.enable(font, blf.SHADOW)
    blf.shadow(font, 5, 0.0, 0.0, 0.0, 0.9)
    blf.shadow_offset(font, 2, -2)
    blf.color(font, 1.0, 1.0, 1.0, 1.0)
    blf.position(font, (region.width - width) / 2, 48 * scale, 0)
    blf.draw(font, text)
    blf.disable(font, blf.SHADOW)
    last_drawn = text


@persistent
def on_frame_change(scene, *args):
    update(scene)


def register():
    global _overlay
    if on_frame_change not in bpy.app.handlers.frame_change_post:
        bpy.app.handlers.frame_change_post.append(on_frame_change)
    if _overlay is None:
        _overlay = bpy.types.SpaceView3D.draw_handler_add(draw_overlay, (), "WINDOW", "POST_PIXEL")


def unregister():
    global _overlay
    if on_frame_change in bpy.app.handlers.frame_change_post:
        bpy.app.handlers.frame_change_post.remove(on_frame_change)
    if _overlay is not None:
        bpy.types.SpaceView3D.draw_handler_remove(_overlay, "WINDOW")
        _overlay = None

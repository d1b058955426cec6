"""The caption text object, kept in step with the frame by a handler."""
import json

import bpy
from bpy.app.handlers import persistent

from ..logic import caption as logic

OBJECT = "RoVis Caption"
PROPERTY = "rovis_caption"


def set_caption(scene, entries, frame_start, fps, anchor=None):
    """Stores the caption timeline on the scene and makes sure its text object exists."""
    if not entries:
        scene.pop(PROPERTY, None)
        obj = bpy.data.objects.get(OBJECT)
        if obj is not None:
            obj.data.body = ""
        return None
    scene[PROPERTY] = json.dumps({"start": frame_start, "fps": fps, "entries": entries})
    obj = bpy.data.objects.get(OBJECT)
    if obj is None:
        obj = bpy.data.objects.new(OBJECT, bpy.data.curves.new(OBJECT, "FONT"))
        obj.data.size, obj.data.align_x = 0.03, "CENTER"
        obj.rotation_euler = (1.5708, 0.0, 0.0)  # upright, facing the front view
        if anchor is not None:
            obj.location = anchor.matrix_world.translation + type(anchor.location)((0.0, -0.14, -0.19))
    if obj.name not in scene.collection.all_objects:
        scene.collection.objects.link(obj)
    update(scene)
    return obj


def update(scene, *_):
    stored = scene.get(PROPERTY)
    obj = bpy.data.objects.get(OBJECT)
    if not stored or obj is None:
        return
    data = json.loads(stored)
    seconds = (scene.frame_current - data["start"]) / data["fps"]
    text = logic.caption_at([tuple(e) for e in data["entries"]], seconds)
    if obj.data.body != text:
        obj.data.body = text


@persistent
def on_frame_change(scene, *args):
    update(scene)


def register():
    if on_frame_change not in bpy.app.handlers.frame_change_post:
        bpy.app.handlers.frame_change_post.append(on_frame_change)


def unregister():
    if on_frame_change in bpy.app.handlers.frame_change_post:
        bpy.app.handlers.frame_change_post.remove(on_frame_change)

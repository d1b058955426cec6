"""Circular interpolation in Blender (docs/circular.md): Blender blends shape keys in straight
lines, so the arcs are baked. Into a PC2 point cache that a Mesh Cache modifier plays (playback
and rendering; the keys and their animation stay as they are and editable: bake again after
editing them; Unbake removes the modifier). Or into a copy of the character with one shape key
per frame, for glTF: every engine plays it, at the cost of a target per frame."""
import os
import tempfile

import bpy
import numpy as np

from .. import native
from ..logic import limits, point_cache
from ..logic.keyplan import CurvePlan
from . import animation, character
from .export import exported_objects, key_coordinates, masks_baked

MODIFIER = "RoVis Circular"


def _faces(mesh):
    sizes = np.empty(len(mesh.polygons), dtype=np.uint32)
    mesh.polygons.foreach_get("loop_total", sizes)
    corners = np.empty(len(mesh.loops), dtype=np.uint32)
    mesh.loops.foreach_get("vertex_index", corners)
    return sizes, corners


def circular_keys(obj):
    """(rovis.CircularKeys of obj's shape keys, their names), masks applied as Blender applies them."""
    key = obj.data.shape_keys
    if key is None or len(key.key_blocks) < 2:
        raise ValueError(f"'{obj.name}' has no shape keys to interpolate")
    blocks = list(key.key_blocks[1:])
    with masks_baked([obj]):
        basis = key_coordinates(key.reference_key)
        targets = np.stack([key_coordinates(b) for b in blocks])
    sizes, corners = _faces(obj.data)
    return native.require_core().CircularKeys(basis, targets, sizes, corners), [b.name for b in blocks]


def cache_path(obj):
    """Where an object's circular bake goes by default: //rovis_cache/ beside a saved .blend
    (relative, so that the cache travels with it), else the temporary folder; one file per
    object, however alike two names are (logic/point_cache.py)."""
    name = point_cache.cache_file_name(obj.name)
    if bpy.data.filepath:
        return f"//rovis_cache/{name}"
    return os.path.join(tempfile.gettempdir(), "rovis_cache", name)


def _frame_range(scene, frame_start, frame_end):
    """(first, last) frames, checked within Blender's frames (before any array is made)."""
    first = limits.number(scene.frame_start if frame_start is None else frame_start, "frame_start", *limits.FRAME)
    last = limits.number(scene.frame_end if frame_end is None else frame_end, "frame_end", *limits.FRAME)
    first, last = int(first), int(last)
    if last < first:
        raise ValueError(f"frame range {first}-{last} is empty")
    return first, last


def _frames(scene, frame_start, frame_end):
    first, last = _frame_range(scene, frame_start, frame_end)
    return np.arange(first, last + 1, dtype=np.float64)


def _require_mesh(obj):
    if obj.type != "MESH":
        raise ValueError(f"'{obj.name}' is not a mesh: only a mesh's shape keys bake to a point cache")


def bake_size(obj, frame_start=None, frame_end=None):
    """The bytes a point-cache bake of `obj` would write (logic/point_cache.py)."""
    _require_mesh(obj)
    first, last = _frame_range(bpy.context.scene, frame_start, frame_end)
    return point_cache.pc2_bytes(last - first + 1, len(obj.data.vertices))


def bake_point_cache(obj, path=None, frame_start=None, frame_end=None, allow_large=False):
    """Bakes `obj`'s shape-key animation with arcs into the PC2 file `path` (cache_path(obj) by
    default) and plays it through a Mesh Cache modifier (replacing RoVis's earlier one); the
    modifier keeps `path` as given, so a relative //path travels with the .blend. A bake over
    1 GiB is refused unless `allow_large`; a linked object is refused. On any failure no new
    modifier is left behind. Returns a summary."""
    scene = bpy.context.scene
    _require_mesh(obj)
    character.require_editable([obj], "bake")
    first, last = _frame_range(scene, frame_start, frame_end)
    point_cache.check_size(last - first + 1, len(obj.data.vertices), allow_large)
    frames = _frames(scene, first, last)
    keys, names = circular_keys(obj)
    weights = animation.key_weights(obj, names, frames)
    path = cache_path(obj) if path is None else path
    absolute = os.path.abspath(bpy.path.abspath(path))
    os.makedirs(os.path.dirname(absolute), exist_ok=True)
    # The core streams the frames through rovis::write_file (docs/limits.md): whole, or not at all.
    keys.write_pc2(absolute, weights, start_frame=float(frames[0]), sample_rate=1.0)
    modifier = obj.modifiers.get(MODIFIER)
    made = modifier is None
    try:
        if made:
            modifier = obj.modifiers.new(MODIFIER, "MESH_CACHE")
        _move_first(obj, modifier)  # the cache holds every vertex: before anything (the cut-away) removes some
        modifier.cache_format = "PC2"
        modifier.filepath = path
        modifier.deform_mode = "OVERWRITE"
        modifier.time_mode = "FRAME"
        modifier.play_mode = "SCENE"
        modifier.frame_start = float(frames[0])  # the cache's first sample plays at the first frame
        modifier.frame_scale = 1.0
    except Exception:
        if made and modifier is not None:
            obj.modifiers.remove(modifier)
        raise
    _show_setting(obj, "CIRCULAR")
    return {"path": absolute, "frames": len(frames), "vertices": len(obj.data.vertices), "keys": len(names),
            "bytes": os.path.getsize(absolute)}


def _move_first(obj, modifier):
    if obj.modifiers[0] == modifier:
        return
    if hasattr(obj.modifiers, "move"):  # 3.5+
        obj.modifiers.move(list(obj.modifiers).index(modifier), 0)
        return
    with bpy.context.temp_override(object=obj):
        bpy.ops.object.modifier_move_to_index(modifier=modifier.name, index=0)


def unbake(obj):
    """Back to Blender's linear shape keys: RoVis's Mesh Cache modifier goes; the keys, their
    animation and the user's modifiers stay. A linked object is refused."""
    modifier = obj.modifiers.get(MODIFIER)
    if modifier is not None:
        character.require_editable([obj], "unbake")
        obj.modifiers.remove(modifier)
    _show_setting(obj, "LINEAR")


# Object.rovis_interpolation says what the object plays: Circular while RoVis's bake is on it.
# A bake or an unbake sets it to match; these objects' next update is that, not a request.
_matching = set()


def _show_setting(obj, value):
    if getattr(obj, "rovis_interpolation", value) == value:
        return
    _matching.add(obj.as_pointer())
    try:
        obj.rovis_interpolation = value
    finally:
        _matching.discard(obj.as_pointer())


def playing(obj):
    """What `obj` plays: "CIRCULAR" with RoVis's bake on it, else "LINEAR"."""
    return "CIRCULAR" if obj.modifiers.get(MODIFIER) is not None else "LINEAR"


def set_interpolation(obj, value, allow_large=False):
    """Linear unbakes, Circular bakes (bake_point_cache, into cache_path(obj)). On success the
    setting says `value`; on failure nothing changed, the setting included, and the error is raised."""
    if value == "LINEAR":
        unbake(obj)
        return None
    if value != "CIRCULAR":
        raise ValueError(f"interpolation is LINEAR or CIRCULAR, not {value!r}")
    return bake_point_cache(obj, allow_large=allow_large)


def interpolation_changed(obj):
    """Object.rovis_interpolation's update: a script (or any other path than the panel's operator)
    chose it. A property's update can neither report nor ask, so a choice that fails is undone
    (the setting goes back to what the object plays) and the reason is printed to the console."""
    if obj.as_pointer() in _matching:
        return
    try:
        set_interpolation(obj, obj.rovis_interpolation)
    except (ValueError, RuntimeError, OSError) as error:
        _show_setting(obj, playing(obj))
        print(f"RoVis: '{obj.name}' stays {playing(obj).title()}: {error}")


def _frame_plans(name, frames):
    """Each frame's key at 1 on its frame and 0 on its neighbours, LINEAR: glTF-style stepping
    through the baked frames."""
    plans = []
    for frame in frames:
        around = [f for f in (frame - 1, frame, frame + 1) if frames[0] <= f <= frames[-1]]
        values = np.array([1.0 if f == frame else 0.0 for f in around])
        points = np.column_stack([around, values])
        plans.append(CurvePlan(name, f"frame {int(frame)}", np.array(around, dtype=np.float64), values, points, points, "LINEAR"))
    return plans


def bake_frames_copy(obj, frame_start=None, frame_end=None, suffix=" circular"):
    """A copy of `obj` and its visible parts whose shape keys are the arcs' shape at each frame
    ("frame 1", "frame 2"...), keyed to play one after another: export it with export_gltf. The
    original is not touched. Returns the copy of `obj`."""
    scene = bpy.context.scene
    frames = _frames(scene, frame_start, frame_end)
    parts = [o for o in exported_objects(obj) if o.type == "MESH"]
    copies = {}
    for part in parts:
        mesh = part.data.copy()
        copy = bpy.data.objects.new(part.name + suffix, mesh)
        for collection in part.users_collection:
            collection.objects.link(copy)
        copy.matrix_world = part.matrix_world.copy()
        copies[part.name] = copy
        if part.data.shape_keys is None:
            continue
        keys, names = circular_keys(part)
        baked = keys.bake(animation.key_weights(part, names, frames))
        copy.shape_key_clear()
        copy.shape_key_add(name="Basis", from_mix=False)
        for frame, shape in zip(frames, baked):
            block = copy.shape_key_add(name=f"frame {int(frame)}", from_mix=False)
            block.data.foreach_set("co", shape.ravel())
            block.value = 0.0
        animation.write_curves(copy, _frame_plans(copy.name, frames))
    for part in parts:
        if part.parent is not None and part.parent.name in copies:
            world = copies[part.name].matrix_world.copy()
            copies[part.name].parent = copies[part.parent.name]
            copies[part.name].matrix_world = world
    return copies[obj.name]

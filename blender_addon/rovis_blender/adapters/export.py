"""glTF and FBX export of a RoVis character: every visible mesh of it with its skin and
skeleton, its shape keys, RoVis's animation and the user's armature animation. Blender's
exporters ignore a shape key's vertex-group mask, so the emotion masks are baked into the keys
for the export and put back after it: the exported targets are what Blender shows. A file is written next to its destination and moved there only when complete."""
import contextlib
import math
import os
import shutil
import tempfile
import time

import bpy
import numpy as np

from ..logic import gltf
from . import animation, character, preview
from .character import key_coordinates
from .vertex_groups import group_weights


def exported_objects(obj):
    """The meshes and armatures of `obj`'s character that render (the bundled head's hidden
    cut-away section stays out), `obj`'s own first."""
    return [o for o in character.character_objects(obj) if o.type in ("MESH", "ARMATURE") and not o.hide_render]


def _meshes(objects):
    return [o for o in objects if o.type == "MESH"]


@contextlib.contextmanager
def masks_baked(objects):
    """Inside, every masked shape key of `objects` holds its masked shape (relative key +
    mask * delta, as Blender evaluates it) and no mask; afterwards it is as it was."""
    saved = []
    try:
        for obj in objects:
            key = obj.data.shape_keys
            if key is None:
                continue
            blocks = [b for b in key.key_blocks[1:] if b.vertex_group]
            masks = group_weights(obj, {b.vertex_group for b in blocks})
            for block in blocks:
                shape = key_coordinates(block)
                saved.append((block, block.vertex_group, shape))
                mask = masks.get(block.vertex_group)
                relative = key_coordinates(block.relative_key)
                # A mask naming a group that no longer exists hides the whole key in Blender.
                baked = relative + (mask[:, None] * (shape - relative) if mask is not None else 0.0)
                block.data.foreach_set("co", baked.astype(np.float32).ravel())
                block.vertex_group = ""
        yield
    finally:
        for block, group, shape in reversed(saved):
            block.data.foreach_set("co", shape.ravel())
            block.vertex_group = group


@contextlib.contextmanager
def only_selected(objects):
    """Selects exactly `objects` (active: the first) and restores the user's selection after."""
    layer = bpy.context.view_layer
    before = [o for o in layer.objects if o.select_get()]
    active = layer.objects.active
    try:
        for o in before:
            o.select_set(False)
        for o in objects:
            o.select_set(True)
        layer.objects.active = objects[0]
        yield
    finally:
        for o in objects:
            o.select_set(False)
        for o in before:
            if o.name in layer.objects:
                o.select_set(True)
        layer.objects.active = active


def _write_atomically(path, write):
    """Runs write(temporary path) in `path`'s folder and moves the result onto `path`."""
    path = os.path.abspath(path)
    folder = os.path.dirname(path)
    os.makedirs(folder, exist_ok=True)
    stem, ext = os.path.splitext(os.path.basename(path))
    handle, temporary = tempfile.mkstemp(prefix=f".{stem}.", suffix=ext, dir=folder)
    os.close(handle)
    try:
        write(temporary)
        if not os.path.isfile(temporary) or os.path.getsize(temporary) == 0:
            raise RuntimeError(f"Blender's exporter wrote nothing for {path}")
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(temporary, 0o666 & ~umask)  # mkstemp makes it private; a plain file is not
        os.replace(temporary, path)
    finally:
        if os.path.exists(temporary):
            os.remove(temporary)
    return path


def _summary(path, objects, started):
    keys = sum(len(o.data.shape_keys.key_blocks) - 1 for o in objects if o.data.shape_keys is not None)
    return {"path": path, "objects": [o.name for o in objects], "shape_keys": keys,
            "bytes": os.path.getsize(path), "seconds": time.perf_counter() - started}


def _require_exporter(operator, module):
    """Blender's exporter add-on (bundled, on by default) switched on if the user turned it off."""
    if not hasattr(bpy.types, operator):
        import addon_utils

        addon_utils.enable(module, default_set=False)
    if not hasattr(bpy.types, operator):
        raise RuntimeError(f"Blender's exporter {module} is not available")


@contextlib.contextmanager
def shape_key_animation_hidden(objects):
    """Inside, the meshes' shape keys play nothing (no active action, NLA tracks muted), so that
    Blender's exporter writes the meshes and the skeleton's animation but no weights; RoVis adds
    the weights itself, sampled as they play. Afterwards all is as it was."""
    saved = []
    try:
        for obj in _meshes(objects):
            key = obj.data.shape_keys
            data = key.animation_data if key is not None else None
            if data is None:
                continue
            slot = getattr(data, "action_slot", None)
            saved.append((data, data.action, slot, [(t, t.mute) for t in data.nla_tracks]))
            data.action = None
            for track in data.nla_tracks:
                track.mute = True
        yield
    finally:
        for data, action, slot, tracks in reversed(saved):
            data.action = action
            if slot is not None and action is not None:
                data.action_slot = slot
            for track, mute in tracks:
                track.mute = mute


def _objects_animate(objects):
    """True when an object itself (an armature's pose, a transform) has animation."""
    return any(o.animation_data is not None and (o.animation_data.action is not None or len(o.animation_data.nla_tracks))
               for o in objects)


def _export(obj, path, write, atomic=True):
    objects = _checked_objects(obj)
    started = time.perf_counter()
    with masks_baked(_meshes(objects)), only_selected(objects):
        if atomic:
            path = _write_atomically(path, write)
        else:
            path = os.path.abspath(path)
            os.makedirs(os.path.dirname(path), exist_ok=True)
            write(path)
    return _summary(path, _meshes(objects), started)


def _checked_objects(obj):
    if obj is None:
        raise ValueError("export needs a part of a character: a mesh with shape keys (the RoVis head or a rig), its armature or its parent")
    objects = exported_objects(obj)
    if not any(o.type == "MESH" and o.data.shape_keys is not None for o in objects):
        raise ValueError(f"'{obj.name}' and its character have no mesh with shape keys to export")
    return objects


def _gltf_options(morph_normals, animations, animation_name):
    options = dict(export_format="GLB", use_selection=True, export_morph=True, export_morph_normal=morph_normals,
                   export_animations=animations, export_force_sampling=True, export_optimize_animation_size=True,
                   export_skins=True)
    if "export_animation_mode" in bpy.ops.export_scene.gltf.get_rna_type().properties:  # 4.x, 5.x
        options.update(export_animation_mode="ACTIVE_ACTIONS", export_nla_strips_merged_animation_name=animation_name)
    else:  # 3.x: the active actions merged into one animation
        options.update(export_nla_strips=False, export_nla_strips_merged_animation_name=animation_name)
    return options


def export_gltf(obj, path, *, animation_name="RoVis", morph_normals=True, animations=True, clips="merged"):
    """Writes the character of `obj` (any part of it: a mesh, a sibling, the armature) as glTF,
    `.glb` (binary) or `.gltf` (JSON + .bin beside it): every visible mesh with its skin and
    skeleton and its morph targets, and one animation `animation_name` holding the weights of
    every driven mesh, sampled at every frame as they play (the user's keys over RoVis's), plus
    the skeleton's own animation: in the same clip (clips="merged", the default) or as a second
    one ("separate"). Times are Blender's frames / fps (frame 1 is 1/fps). Returns a summary."""
    _require_exporter("EXPORT_SCENE_OT_gltf", "io_scene_gltf2")
    if clips not in gltf.CLIPS:
        raise ValueError(f"clips must be one of {', '.join(gltf.CLIPS)}, not {clips!r}")
    objects = _checked_objects(obj)
    started = time.perf_counter()
    skeleton = animations and _objects_animate(objects)
    meshes = _meshes(objects)
    with masks_baked(meshes), shape_key_animation_hidden(objects), only_selected(objects), \
            tempfile.TemporaryDirectory() as folder:
        template = os.path.join(folder, "character.glb")
        bpy.ops.export_scene.gltf(filepath=template, **_gltf_options(morph_normals, skeleton, animation_name))
        with open(template, "rb") as f:
            document, binary = gltf.read_glb(f.read())
    if animations:
        ranges = [r for r in (animation.animated_range(o) for o in meshes if o.data.shape_keys is not None) if r]
        if ranges:
            first, last = math.floor(min(r[0] for r in ranges)), math.ceil(max(r[1] for r in ranges))
            document, binary = _with_weights(document, binary, meshes, animation_name, first, last,
                                             clips if document.get("animations") else None)
    return _write_document(path, document, binary, meshes, started)


def _with_weights(document, binary, meshes, name, frame_start, frame_end, clips):
    scene = bpy.context.scene
    frames = np.arange(int(frame_start), int(frame_end) + 1, dtype=np.float64)
    nodes = {node.get("name"): i for i, node in enumerate(document["nodes"])}
    targets = gltf.target_names(document)
    weights = {}
    for obj in meshes:
        node = nodes.get(obj.name)
        if node in targets and obj.data.shape_keys is not None:
            weights[node] = animation.key_weights(obj, targets[node], frames)
    if not weights:
        return document, binary
    return gltf.with_weights_animation(document, binary, name, frames / preview.scene_fps(scene),
                                       weights, clips)


def _write_document(path, document, binary, meshes, started):
    if path.lower().endswith(".gltf"):
        bin_path = os.path.splitext(os.path.abspath(path))[0] + ".bin"
        with tempfile.TemporaryDirectory() as folder:
            gltf_path, written_bin = gltf.write_gltf_separate(document, binary, os.path.join(folder, os.path.basename(path)))
            _write_atomically(bin_path, lambda target: shutil.copyfile(written_bin, target))
            path = _write_atomically(path, lambda target: shutil.copyfile(gltf_path, target))
    else:
        data = gltf.write_glb(document, binary)

        def write(target):
            with open(target, "wb") as f:
                f.write(data)

        path = _write_atomically(path, write)
    summary = _summary(path, meshes, started)
    summary["nodes"] = [n.get("name") for n in document.get("nodes", [])]
    summary["animations"] = [a.get("name") for a in document.get("animations", [])]
    return summary


def export_fbx(obj, path):
    """Writes the character of `obj` (meshes and armature) as FBX with its animation baked at
    every frame, for engines without glTF. Returns a summary dict."""
    _require_exporter("EXPORT_SCENE_OT_fbx", "io_scene_fbx")
    options = dict(use_selection=True, object_types={"MESH", "ARMATURE"}, use_mesh_modifiers=False, bake_anim=True,
                   bake_anim_use_all_actions=False, bake_anim_use_nla_strips=False, bake_anim_step=1.0,
                   bake_anim_simplify_factor=0.0, add_leaf_bones=False)
    return _export(obj, path, lambda temporary: bpy.ops.export_scene.fbx(filepath=temporary, **options))


class ClipExporter:
    """A character exported once without animation; each .glb written from it is that character
    plus one animation of the weights, sampled at every frame as they play, with Blender's times
    (frame / fps): rovis batch writes one per clip."""

    def __init__(self, obj, morph_normals=True):
        self.obj = obj
        with tempfile.TemporaryDirectory() as folder:
            template = os.path.join(folder, "character.glb")
            export_gltf(obj, template, morph_normals=morph_normals, animations=False)
            with open(template, "rb") as f:
                self.document, self.binary = gltf.read_glb(f.read())

    def frame_range(self):
        """The first and last frame that the character's shape keys animate (else the scene's)."""
        ranges = [r for r in (animation.animated_range(o) for o in _meshes(exported_objects(self.obj))) if r]
        if not ranges:
            scene = bpy.context.scene
            return scene.frame_start, scene.frame_end
        return math.floor(min(r[0] for r in ranges)), math.ceil(max(r[1] for r in ranges))

    def write(self, path, name, frame_start, frame_end):
        started = time.perf_counter()
        meshes = _meshes(exported_objects(self.obj))
        document, binary = _with_weights(self.document, self.binary, meshes, name, frame_start, frame_end, None)
        return _write_document(path, document, binary, meshes, started)

"""glTF and FBX export of a RoVis character: its visible parts with their shape keys and their
animation. Blender's exporters ignore a shape key's vertex-group mask, so the emotion masks are
baked into the keys for the export and put back after it: the exported targets are what
Blender shows. A file is written next to its destination and moved there only when complete."""
import contextlib
import math
import os
import tempfile
import time

import bpy
import numpy as np

from ..logic import gltf
from . import animation
from .head import head_parts
from .vertex_groups import group_weights


def exported_objects(obj):
    """`obj` and its mesh children that render (the hidden cut-away section stays out)."""
    return [o for o in head_parts(obj) if o.type == "MESH" and not o.hide_render]


def key_coordinates(block):
    """A shape key's positions as an (n, 3) float32 array."""
    co = np.empty(len(block.data) * 3, dtype=np.float32)
    block.data.foreach_get("co", co)
    return co.reshape(-1, 3)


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


def _export(obj, path, write, atomic=True):
    if obj is None or obj.type != "MESH":
        raise ValueError("export needs a mesh object with shape keys (the RoVis head or a rig)")
    started = time.perf_counter()
    objects = exported_objects(obj)
    with masks_baked(objects), only_selected(objects):
        if atomic:
            path = _write_atomically(path, write)
        else:
            path = os.path.abspath(path)
            os.makedirs(os.path.dirname(path), exist_ok=True)
            write(path)
    return _summary(path, objects, started)


def export_gltf(obj, path, *, animation_name="RoVis", morph_normals=True, animations=True):
    """Writes `obj` and its visible parts as glTF: `.glb` (binary) or `.gltf` (JSON + .bin),
    with morph targets and one animation of their `weights`, sampled at every frame. Its times
    are Blender's frames / fps (frame 1 is 1/fps). When only shape keys animate, the weights are
    sampled from their F-curves (the user's action where it keys a shape key, else RoVis's);
    otherwise Blender's exporter samples the whole scene. Returns a summary dict."""
    _require_exporter("EXPORT_SCENE_OT_gltf", "io_scene_gltf2")
    binary = not path.lower().endswith(".gltf")
    options = dict(export_format="GLB" if binary else "GLTF_SEPARATE", use_selection=True,
                   export_morph=True, export_morph_normal=morph_normals, export_animations=animations,
                   export_force_sampling=True, export_optimize_animation_size=True)
    if "export_animation_mode" in bpy.ops.export_scene.gltf.get_rna_type().properties:  # 4.x, 5.x
        options.update(export_animation_mode="ACTIVE_ACTIONS", export_nla_strips_merged_animation_name=animation_name)
    else:  # 3.x: the active actions merged into one animation
        options.update(export_nla_strips=False, export_nla_strips_merged_animation_name=animation_name)
    if animations and binary and _only_shape_keys_animate(obj):
        # Blender's exporter samples the animation by setting every frame (5-7 s a minute on
        # 3.4): meshes alone, then the weights from the F-curves, is the same file in a fraction.
        started = time.perf_counter()
        exporter = ClipExporter(obj, morph_normals=morph_normals)
        first, last = exporter.frame_range()
        summary = exporter.write(path, animation_name, first, last)
        summary["seconds"] = time.perf_counter() - started
        return summary
    # A .gltf names its .bin, which a temporary name would leave behind: that one is written in place.
    return _export(obj, path, lambda target: bpy.ops.export_scene.gltf(filepath=target, **options), atomic=binary)


def _only_shape_keys_animate(obj):
    """True when nothing but shape keys moves: no object, armature or modifier animation."""
    return all(o.animation_data is None or (o.animation_data.action is None and not o.animation_data.nla_tracks)
               for o in exported_objects(obj))


def export_fbx(obj, path):
    """Writes `obj` and its visible parts as FBX with their shape-key animation baked at every
    frame, for engines without glTF. Returns a summary dict."""
    _require_exporter("EXPORT_SCENE_OT_fbx", "io_scene_fbx")
    options = dict(use_selection=True, object_types={"MESH"}, use_mesh_modifiers=False, bake_anim=True,
                   bake_anim_use_all_actions=False, bake_anim_use_nla_strips=False, bake_anim_step=1.0,
                   bake_anim_simplify_factor=0.0, add_leaf_bones=False)
    return _export(obj, path, lambda temporary: bpy.ops.export_scene.fbx(filepath=temporary, **options))


class ClipExporter:
    """A character's meshes exported once, without animation; each .glb written from it is
    those meshes plus one animation of the weights, sampled from the F-curves at every frame
    with Blender's times (frame / fps). export_gltf writes one; rovis batch one per clip."""

    def __init__(self, obj, morph_normals=True):
        self.obj = obj
        with tempfile.TemporaryDirectory() as folder:
            meshes = os.path.join(folder, "meshes.glb")
            export_gltf(obj, meshes, morph_normals=morph_normals, animations=False)
            with open(meshes, "rb") as f:
                self.document, self.binary = gltf.read_glb(f.read())
        self.nodes = {node.get("name"): i for i, node in enumerate(self.document["nodes"])}
        self.targets = gltf.target_names(self.document)

    def frame_range(self):
        """The first and last frame that any exported shape key's curve keys (else the scene's)."""
        ranges = [fc.range() for o in exported_objects(self.obj) if o.data.shape_keys is not None
                  for fc in animation.playing_curves(o).values()]
        if not ranges:
            scene = bpy.context.scene
            return scene.frame_start, scene.frame_end
        return math.floor(min(r[0] for r in ranges)), math.ceil(max(r[1] for r in ranges))

    def write(self, path, name, frame_start, frame_end):
        started = time.perf_counter()
        scene = bpy.context.scene
        frames = np.arange(int(frame_start), int(frame_end) + 1, dtype=np.float64)
        weights = {}
        objects = exported_objects(self.obj)
        for obj in objects:
            node = self.nodes.get(obj.name)
            if node in self.targets:
                weights[node] = animation.key_weights(obj, self.targets[node], frames)
        document, binary = gltf.with_weights_animation(self.document, self.binary, name,
                                                       frames * scene.render.fps_base / scene.render.fps, weights)
        data = gltf.write_glb(document, binary)

        def write(target):
            with open(target, "wb") as f:
                f.write(data)

        return _summary(_write_atomically(path, write), objects, started)

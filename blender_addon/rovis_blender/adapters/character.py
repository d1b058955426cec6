"""A character is more than the mesh a user clicked: Ready Player Me splits one into a head,
teeth (with the tongue) and eyes under one armature, each carrying the same keys. RoVis takes any
part of a character (a mesh, a sibling, the armature) and works on all of it."""
import bpy
import numpy as np

from ..logic import mapping


def _armature_of(obj):
    """The armature that deforms or parents `obj`, if any."""
    if obj.type == "ARMATURE":
        return obj
    for modifier in getattr(obj, "modifiers", ()):
        if modifier.type == "ARMATURE" and modifier.object is not None:
            return modifier.object
    parent = obj.parent
    while parent is not None:
        if parent.type == "ARMATURE":
            return parent
        parent = parent.parent
    return None


def character_objects(obj):
    """Every object of `obj`'s character, `obj` first: its children; with an armature, the
    armature, everything under it and every mesh it deforms; with a parent, everything under
    that parent. A lone mesh is itself and its children."""
    armature = _armature_of(obj)
    roots = [obj]
    if armature is not None:
        roots.append(armature)
    elif obj.parent is not None:
        roots.append(obj.parent)
    members = {}  # by pointer: a linked object may share a local one's name
    for o in (obj, *roots):
        members.setdefault(o.as_pointer(), o)
        for child in o.children_recursive:
            members.setdefault(child.as_pointer(), child)
    if armature is not None:
        for other in bpy.data.objects:
            if other.type == "MESH" and _armature_of(other) == armature:
                members.setdefault(other.as_pointer(), other)
    in_scene = {o.as_pointer() for o in bpy.context.scene.objects}
    return [o for o in members.values() if o.as_pointer() in in_scene or o == obj]


def keyed_meshes(objects):
    """The meshes among `objects` that have shape keys (beyond a basis)."""
    return [o for o in objects if o.type == "MESH" and o.data.shape_keys is not None
            and len(o.data.shape_keys.key_blocks) > 1]


def _linked(block):
    """The first of `block` (an object: with its data and shape keys) that comes from a library,
    or None. A library override is local (library is None) and may be changed; a linked ID may
    not: Python can still write to it, but the change is lost on saving and the report would lie."""
    ids = [block]
    if isinstance(block, bpy.types.Object):
        ids.append(block.data)
        if block.type == "MESH":
            ids.append(block.data.shape_keys)
    return next((i for i in ids if i is not None and i.library is not None), None)


def require_editable(blocks, doing):
    """A ValueError naming the first of `blocks` (objects, with their data and shape keys, or a
    scene) linked from a library, before `doing` (e.g. "animate", "align in") changes anything."""
    for block in blocks:
        linked = _linked(block)
        if linked is None:
            continue
        if isinstance(block, bpy.types.Scene):  # Blender cannot override a scene
            raise ValueError(f"cannot {doing} scene '{block.name}': it is linked from {linked.library.filepath} and "
                             f"cannot be changed here; open that file, or work in a scene of this file")
        what = "it" if linked == block else f"its {'shape keys' if isinstance(linked, bpy.types.Key) else 'data'} '{linked.name}'"
        raise ValueError(f"cannot {doing} '{block.name}': {what} is linked from {linked.library.filepath} and cannot be "
                         f"changed here; make a library override (Object > Library Override) or open that file")


def key_coordinates(block):
    """A shape key's positions as an (n, 3) float32 array."""
    co = np.empty(len(block.data) * 3, dtype=np.float32)
    block.data.foreach_get("co", co)
    return co.reshape(-1, 3)


def rig_keys(meshes):
    """A mapping.RigKeys of the meshes: every key's largest vertex offset from its relative key,
    in world scale (a rig imported at 0.01 must be judged in metres), and the offsets themselves
    on demand (for measuring how far a preset opens the mouth)."""
    names, motion, by_name, scales = {}, {}, {}, {}
    for obj in meshes:
        blocks = obj.data.shape_keys.key_blocks
        names[obj.name], by_name[obj.name] = [b.name for b in blocks[1:]], obj
        scales[obj.name] = scale = float(np.mean(obj.matrix_world.to_scale()))
        relatives = {}
        for block in blocks[1:]:
            if block.relative_key.name not in relatives:
                relatives[block.relative_key.name] = key_coordinates(block.relative_key)
            delta = key_coordinates(block) - relatives[block.relative_key.name]
            motion[(obj.name, block.name)] = scale * float(np.sqrt((delta * delta).sum(axis=1)).max()) if len(delta) else 0.0

    def offsets(obj_name, key):
        block = by_name[obj_name].data.shape_keys.key_blocks[key]
        return scales[obj_name] * (key_coordinates(block) - key_coordinates(block.relative_key))

    return mapping.RigKeys(names, motion, offsets)


def _vrm_extension(armature):
    return getattr(getattr(armature, "data", None), "vrm_addon_extension", None)


VRM_PROPERTY = "rovis_vrm_expressions"


def vrm_expressions(objects):
    """({expression: [(mesh, key, weight)]}, where it came from) for the character: the VRM
    add-on's data on its armature (VRM 1.0's expressions, or VRM 0.x's blend shape groups), else
    a table read from the .vrm file by store_vrm_expressions; ({}, "") when it has neither."""
    import json

    for obj in objects:
        ext = _vrm_extension(obj) if obj.type == "ARMATURE" else None
        table = {}
        if ext is not None:
            preset = getattr(getattr(getattr(ext, "vrm1", None), "expressions", None), "preset", None)
            for name in ("aa", "ih", "ou", "ee", "oh", "blink", "happy", "angry", "sad", "relaxed", "surprised"):
                for bind in getattr(getattr(preset, name, None), "morph_target_binds", ()):
                    table.setdefault(name, []).append((bind.node.mesh_object_name, bind.index, float(bind.weight)))
            if not table:
                master = getattr(getattr(ext, "vrm0", None), "blend_shape_master", None)
                for group in getattr(master, "blend_shape_groups", ()):
                    name = mapping.VRM0_NAMES.get(group.preset_name, group.name)
                    for bind in group.binds:
                        table.setdefault(name, []).append((bind.mesh.mesh_object_name, bind.index, float(bind.weight)))
            if table:
                return table, f"the VRM add-on's expressions on '{obj.name}'"
    for obj in objects:
        stored = obj.get(VRM_PROPERTY)
        if isinstance(stored, str):
            data = json.loads(stored)
            return {name: [tuple(b) for b in binds] for name, binds in data["table"].items()}, data["source"]
    return {}, ""


def store_vrm_expressions(obj, path):
    """Reads the expression table of the .vrm file `path` (the file the character was imported
    from) and keeps it on the character's armature (else on `obj`), where Generate finds it.
    Returns the table."""
    import json
    import os

    from ..logic import gltf

    with open(path, "rb") as stream:
        document, _ = gltf.read_glb(stream.read())
    table = mapping.vrm_expressions_from_gltf(document)
    if not table:
        raise mapping.MappingError(f"{os.path.basename(path)} has no VRM expressions (neither VRMC_vrm nor VRM 0.x's blendShapeMaster)")
    holder = _armature_of(obj) or obj
    holder[VRM_PROPERTY] = json.dumps({"source": f"the VRM expressions of {os.path.basename(path)}", "table": table})
    return table


def face_mesh(meshes, chosen):
    """The mesh that shows the face: the one with the most keys the mapping drives for speech."""
    counts = {}
    for channel, targets in chosen.targets.items():
        if channel.startswith("viseme."):
            for obj, _key, _weight in targets:
                counts[obj] = counts.get(obj, 0) + 1
    by_name = {m.name: m for m in meshes}
    best = max(counts, key=lambda name: (counts[name], len(by_name[name].data.vertices)), default=None)
    return by_name[best] if best is not None else (meshes[0] if meshes else None)

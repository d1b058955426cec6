"""Writes RoVis's key plan into Blender without touching the user's animation.

Each shape-key datablock gets RoVis's own action, "RoVis: <object>". If the datablock has no
action (or RoVis's), RoVis's becomes its action; if the user has one, it stays active and
RoVis's plays from an NLA track beneath it, so the user's keys win where both animate a key.
Generating again replaces the F-curves of RoVis's action only. One code path serves Blender 3.x
and 4.x (Action.fcurves) and 4.4+/5.x (slotted actions: layer, keyframe strip, channelbag).
"""
import bpy
import numpy as np

GROUP = "RoVis"
NLA_TRACK = "RoVis"
_INTERPOLATION = {"LINEAR": 1, "BEZIER": 2}  # Blender's values, for foreach_set


def action_name(obj):
    return f"RoVis: {obj.name}"


def _slotted(action):
    return "fcurves" not in action.bl_rna.properties  # 5.0 removed Action.fcurves


def _slot(action, key):
    for slot in action.slots:
        if slot.target_id_type == "KEY":
            return slot
    return action.slots.new(id_type="KEY", name=key.name)


def _fcurves(action, key):
    """The collection that holds this action's F-curves for `key`, emptied."""
    if not _slotted(action):
        for fcurve in list(action.fcurves):
            action.fcurves.remove(fcurve)
        return action.fcurves, None
    slot = _slot(action, key)
    layer = action.layers[0] if action.layers else action.layers.new(GROUP)
    strip = layer.strips[0] if layer.strips else layer.strips.new(type="KEYFRAME")
    channelbag = strip.channelbag(slot, ensure=True)
    for fcurve in list(channelbag.fcurves):
        channelbag.fcurves.remove(fcurve)
    return channelbag.fcurves, (slot, channelbag)


def _attach(key, action, slot):
    """RoVis's action plays on `key`: as its action, or from an NLA track under the user's."""
    data = key.animation_data or key.animation_data_create()
    if data.action is None or data.action == action:
        data.action = action
        if slot is not None:
            data.action_slot = slot
        return
    track = data.nla_tracks.get(NLA_TRACK) or data.nla_tracks.new()
    track.name = NLA_TRACK
    for strip in list(track.strips):
        track.strips.remove(strip)
    strip = track.strips.new(action.name, int(action.frame_range[0]), action)
    if slot is not None and hasattr(strip, "action_slot"):
        strip.action_slot = slot


def curves(obj, action=None):
    """{shape key name: F-curve} of `action` (default: RoVis's) on `obj`'s shape keys."""
    action = action or bpy.data.actions.get(action_name(obj))
    if action is None:
        return {}
    if _slotted(action):
        fcurves = [fc for layer in action.layers for strip in layer.strips for bag in strip.channelbags for fc in bag.fcurves]
    else:
        fcurves = action.fcurves
    prefix, suffix = 'key_blocks["', '"].value'
    return {fc.data_path[len(prefix):-len(suffix)]: fc for fc in fcurves
            if fc.data_path.startswith(prefix) and fc.data_path.endswith(suffix)}


def playing_curves(obj):
    """{shape key name: the F-curve that plays it}: the shape keys' own action where it has the
    key (it sits above RoVis's NLA track and replaces it), else RoVis's."""
    playing = curves(obj)
    key = obj.data.shape_keys
    data = key.animation_data if key is not None else None
    if data is not None and data.action is not None and data.action.name != action_name(obj):
        playing.update(curves(obj, data.action))
    return playing


def key_weights(obj, names, frames):
    """[frame, key] values of `obj`'s shape keys `names` at `frames` as they play (the user's
    action over RoVis's), clamped to each key's slider range as Blender evaluates them; a key
    without a curve keeps its value."""
    playing = playing_curves(obj)
    blocks = obj.data.shape_keys.key_blocks
    columns = []
    for name in names:
        block = blocks[name]
        curve = playing.get(name)
        values = [curve.evaluate(f) for f in frames] if curve is not None else [block.value] * len(frames)
        columns.append(np.clip(values, block.slider_min, block.slider_max))
    return np.column_stack(columns).astype(np.float32) if columns else np.zeros((len(frames), 0), np.float32)


def write_curves(obj, plans):
    """Replaces RoVis's F-curves on `obj`'s shape keys with `plans` (logic.keyplan.CurvePlan)."""
    key = obj.data.shape_keys
    action = bpy.data.actions.get(action_name(obj)) or bpy.data.actions.new(action_name(obj))
    fcurves, slotted = _fcurves(action, key)
    group = None
    if slotted is not None:
        channelbag = slotted[1]
        group = next((g for g in channelbag.groups if g.name == GROUP), None) or channelbag.groups.new(GROUP)
    for plan in plans:
        path = f'key_blocks["{plan.key}"].value'
        if group is None:
            fcurve = fcurves.new(path, index=0, action_group=GROUP)
        else:
            fcurve = fcurves.new(path, index=0)
            fcurve.group = group
        n = len(plan.frames)
        points = fcurve.keyframe_points
        points.add(n)
        points.foreach_set("co", np.column_stack([plan.frames, plan.values]).astype(np.float32).ravel())
        if plan.interpolation == "BEZIER":
            # foreach_set ignores enum properties (measured on 3.4): free handles one by one, or
            # update() would recompute them as auto-clamped and bend the curve off the fit.
            for point in points:
                point.handle_left_type = point.handle_right_type = "FREE"
        points.foreach_set("handle_left", plan.left.astype(np.float32).ravel())
        points.foreach_set("handle_right", plan.right.astype(np.float32).ravel())
        points.foreach_set("interpolation", np.full(n, _INTERPOLATION[plan.interpolation], dtype=np.int32))
        fcurve.update()
    _attach(key, action, slotted[0] if slotted else None)
    return action


def remove_curves(obj):
    """Takes RoVis's animation off `obj`'s shape keys; the user's action and tracks stay."""
    key = obj.data.shape_keys if obj.type == "MESH" else None
    action = bpy.data.actions.get(action_name(obj))
    if key is not None and key.animation_data is not None:
        data = key.animation_data
        if action is not None and data.action == action:
            data.action = None
        track = data.nla_tracks.get(NLA_TRACK)
        if track is not None:
            data.nla_tracks.remove(track)
    if action is not None and action.users == 0:
        bpy.data.actions.remove(action)

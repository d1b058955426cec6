"""Writes RoVis's key plan into Blender so that no key of the user's is ever lost.

RoVis's curves live in RoVis's own actions, played from NLA tracks on the shape-key datablock,
and never in the active action: a key the user adds (the I key, the Dope Sheet, Python) goes to
the user's action, and Generate, Generate again and Clear leave it alone.

Where the user's animation keys a shape key that RoVis drives, the user's keys win only between
the first and the last of them. Blender plays the active action above the NLA and holds a curve's
end values for ever, so RoVis moves that action (unchanged) into an NLA track of its own below
RoVis's, and plays the key on a track above it from an action of its own whose influence is 0
from the user's first to the last key. Clear puts the user's action back as the active one.

RoVis finds its own actions by a mark on them (`rovis`), never by a name the user may also
use, so renaming the object, its data or its shape keys, copying or linking the file keep it.
One code path serves Blender 3.x-4.x (Action.fcurves) and 4.4+/5.x (slotted actions).
"""
import bpy
import numpy as np

GROUP = "RoVis"
MARK = "rovis"  # on RoVis's actions: "main" or "override"
PUSHED = "rovis_pushed_down"  # on a user's action that RoVis moved into the NLA
_INTERPOLATION = {"LINEAR": 1, "BEZIER": 2}  # Blender's values, for foreach_set
_PREFIX, _SUFFIX = 'key_blocks["', '"].value'


def _slotted(action):
    return "fcurves" not in action.bl_rna.properties  # 5.0 removed Action.fcurves


def is_rovis(action):
    return action is not None and action.get(MARK) in ("main", "override")


def _action_curves(action):
    if _slotted(action):
        return [fc for layer in action.layers for strip in layer.strips for bag in strip.channelbags for fc in bag.fcurves]
    return list(action.fcurves)


def curves(action):
    """{shape key name: F-curve} of `action`."""
    if action is None:
        return {}
    return {fc.data_path[len(_PREFIX):-len(_SUFFIX)]: fc for fc in _action_curves(action)
            if fc.data_path.startswith(_PREFIX) and fc.data_path.endswith(_SUFFIX)}


def rovis_tracks(key):
    """The NLA tracks of `key` that play only RoVis's actions."""
    data = key.animation_data if key is not None else None
    if data is None:
        return []
    return [t for t in data.nla_tracks if t.strips and all(is_rovis(s.action) for s in t.strips)]


def rovis_actions(obj):
    """RoVis's actions on `obj`'s shape keys, the main one first."""
    key = obj.data.shape_keys if obj.type == "MESH" else None
    actions = [s.action for t in rovis_tracks(key) for s in t.strips]
    return sorted(set(actions), key=lambda a: (a[MARK] != "main", a.name))


def rovis_curves(obj):
    """{shape key name: F-curve} RoVis wrote for `obj` (main and override actions)."""
    out = {}
    for action in rovis_actions(obj):
        out.update(curves(action))
    return out


def _strip_range(strip, first, last):
    """Scene frames of action frames `first`..`last` played by `strip` (no repeats assumed
    beyond the strip's own bounds)."""
    scale = strip.scale or 1.0
    start = strip.frame_start + (first - strip.action_frame_start) * scale
    end = strip.frame_start + (last - strip.action_frame_start) * scale
    return max(start, strip.frame_start), min(end, strip.frame_end)


def user_key_ranges(key):
    """{shape key name: (first, last)} scene frames of the user's keys on `key`: the active
    action (if it is not RoVis's) and the user's own NLA strips."""
    data = key.animation_data if key is not None else None
    ranges = {}

    def add(name, first, last):
        if name in ranges:
            first, last = min(first, ranges[name][0]), max(last, ranges[name][1])
        ranges[name] = (first, last)

    if data is None:
        return ranges
    if data.action is not None and not is_rovis(data.action):
        for name, fc in curves(data.action).items():
            if len(fc.keyframe_points) and not fc.mute:
                add(name, *fc.range())
    ours = rovis_tracks(key)
    for track in data.nla_tracks:
        if track.mute or track in ours:
            continue
        for strip in track.strips:
            if strip.mute or strip.action is None or is_rovis(strip.action):
                continue
            for name, fc in curves(strip.action).items():
                if len(fc.keyframe_points) and not fc.mute:
                    add(name, *_strip_range(strip, *fc.range()))
    return ranges


def _new_action(name, key, role):
    action = bpy.data.actions.new(name)
    action[MARK] = role
    action.use_fake_user = False
    if _slotted(action):
        slot = action.slots.new(id_type="KEY", name=key.name)
        layer = action.layers.new(GROUP)
        strip = layer.strips.new(type="KEYFRAME")
        return action, slot, strip.channelbag(slot, ensure=True)
    return action, None, None


def _fill(action, channelbag, plan):
    path = f'{_PREFIX}{plan.key}{_SUFFIX}'
    if channelbag is None:
        fcurve = action.fcurves.new(path, index=0, action_group=GROUP)
    else:
        fcurve = channelbag.fcurves.new(path, index=0)
        group = next((g for g in channelbag.groups if g.name == GROUP), None) or channelbag.groups.new(GROUP)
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
    return fcurve


def _play(data, action, slot, first, name):
    """A new NLA track at the top of the stack playing `action` from frame `first` on."""
    action.use_frame_range = True  # a whole-frame range, so that strip frames are scene frames
    start, end = float(np.floor(first)), float(np.ceil(max(action.frame_range[1], first + 1)))
    action.frame_start, action.frame_end = start, end
    track = data.nla_tracks.new()
    track.name = name
    strip = track.strips.new(action.name, int(start), action)
    if slot is not None and hasattr(strip, "action_slot"):
        strip.action_slot = slot
    strip.blend_type = "REPLACE"
    strip.extrapolation = "HOLD_FORWARD"  # the rest pose RoVis ends on stays; nothing before the start
    return strip


def _push_down(data):
    """Moves the user's active action, unchanged, to an NLA track of its own at the top of the
    stack, playing as it did (held both ways, the same blend and influence)."""
    action = data.action
    slot = getattr(data, "action_slot", None)
    track = data.nla_tracks.new()
    track.name = action.name
    start = float(np.floor(action.frame_range[0]))
    strip = track.strips.new(action.name, int(start), action)
    strip.action_frame_start = start  # scene frame = action frame, also for keys off whole frames
    if slot is not None and hasattr(strip, "action_slot"):
        strip.action_slot = slot
    strip.blend_type = data.action_blend_type
    strip.extrapolation = "HOLD"
    if data.action_influence < 1.0:  # a strip's own influence counts only when animated
        strip.use_animated_influence = True
        points = strip.fcurves[0].keyframe_points
        for point in points:
            point.co[1] = data.action_influence
    action[PUSHED] = True
    data.action = None
    return action


def _remove_rovis(key):
    """Takes RoVis's tracks and the actions only they used off `key`, and an action an older
    RoVis left active."""
    data = key.animation_data
    if data.action is not None and is_rovis(data.action):
        data.action = None
    actions = set()
    for track in rovis_tracks(key):
        actions.update(s.action for s in track.strips)
        data.nla_tracks.remove(track)
    for action in actions:
        if action.users == 0:
            bpy.data.actions.remove(action)


def _influence_outside(strip, first, last):
    """The strip plays fully except from `first` to `last`, where the user's keys play."""
    strip.use_animated_influence = True  # Blender adds a key at the current frame: replaced
    fcurve = strip.fcurves[0]
    points = fcurve.keyframe_points
    while len(points):
        points.remove(points[0])
    # Blender merges keys closer than 0.01 frame: the ramps take 0.02 (under a frame at any rate).
    eps = 0.02
    for frame, value in ((first - eps, 1.0), (first, 0.0), (last, 0.0), (last + eps, 1.0)):
        points.insert(frame, value, options={"FAST"}).interpolation = "LINEAR"
    fcurve.update()


def write_curves(obj, plans, overrides=None):
    """Replaces RoVis's animation on `obj`'s shape keys with `plans` (logic.keyplan.CurvePlan).
    `overrides` = {shape key: (first, last)}: the user's keys that win in that range. Returns
    RoVis's main action."""
    key = obj.data.shape_keys
    overrides = {k: r for k, r in (overrides or {}).items() if any(p.key == k for p in plans)}
    data = key.animation_data or key.animation_data_create()
    _remove_rovis(key)
    if data.action is not None and set(curves(data.action)) & set(overrides):
        _push_down(data)
    first = min((float(p.frames[0]) for p in plans if len(p.frames)), default=bpy.context.scene.frame_start)
    main, slot, bag = _new_action(f"RoVis: {key.name}", key, "main")
    for plan in plans:
        if plan.key not in overrides:
            _fill(main, bag, plan)
    _play(data, main, slot, first, "RoVis")
    for plan in plans:
        if plan.key in overrides:
            action, slot, bag = _new_action(f"RoVis: {key.name} {plan.key}", key, "override")
            _fill(action, bag, plan)
            strip = _play(data, action, slot, first, f"RoVis: {plan.key} outside your keys")
            _influence_outside(strip, *overrides[plan.key])
    return main


def remove_curves(obj):
    """Takes RoVis's animation off `obj`'s shape keys and puts back the user's action that
    RoVis moved into the NLA; every user action, track and key stays."""
    key = obj.data.shape_keys if obj.type == "MESH" else None
    if key is None or key.animation_data is None:
        return
    data = key.animation_data
    _remove_rovis(key)
    for track in list(data.nla_tracks):
        strips = list(track.strips)
        if len(strips) == 1 and strips[0].action is not None and strips[0].action.get(PUSHED):
            action = strips[0].action
            del action[PUSHED]
            if data.action is None:  # else the user has a new action: theirs stays where it plays
                slot = getattr(strips[0], "action_slot", None)
                data.nla_tracks.remove(track)
                data.action = action
                if slot is not None:
                    data.action_slot = slot


# --- the stack as Blender plays it, for export and bakes ---------------------------------------

def _strip_value(strip, fcurve, frames, held):
    """(values, weights) of `fcurve` played by `strip` at `frames`; weight 0 where it does not play."""
    before, after = frames < strip.frame_start, frames > strip.frame_end
    inside = ~(before | after)
    local = np.clip(frames, strip.frame_start, strip.frame_end)
    action_frames = strip.action_frame_start + (local - strip.frame_start) / (strip.scale or 1.0)
    length = strip.action_frame_end - strip.action_frame_start
    if strip.repeat > 1.0 and length > 0:
        action_frames = strip.action_frame_start + np.mod(action_frames - strip.action_frame_start, length)
    values = np.array([fcurve.evaluate(f) for f in action_frames])
    weight = inside.astype(np.float64)
    if held in ("HOLD", "HOLD_FORWARD"):
        weight[after] = 1.0
    if held == "HOLD":
        weight[before] = 1.0
    if strip.use_animated_influence and strip.fcurves:
        weight *= np.array([strip.fcurves[0].evaluate(f) for f in frames])
    else:  # Blender's own influence: the blend-in and blend-out ramps
        ramp = np.ones(len(frames))
        if strip.blend_in > 0:
            ramp = np.minimum(ramp, (frames - strip.frame_start) / strip.blend_in)
        if strip.blend_out > 0:
            ramp = np.minimum(ramp, (strip.frame_end - frames) / strip.blend_out)
        weight *= np.where(inside, np.clip(ramp, 0.0, 1.0), 1.0)
    return values, weight


def _blend(lower, values, weight, mode):
    """A layer's `values` over the `lower` result by its blend mode, at `weight`."""
    if mode in ("ADD", "COMBINE"):  # a shape key's default is 0: combine adds
        return lower + weight * values
    if mode == "SUBTRACT":
        return lower - weight * values
    if mode == "MULTIPLY":
        return lower * (1.0 - weight + weight * values)
    return lower + weight * (values - lower)  # REPLACE


def key_weights(obj, names, frames):
    """[frame, key] values of `obj`'s shape keys `names` at `frames` as Blender plays them: the
    NLA tracks bottom to top (RoVis's and the user's, with their ranges, influence and blend),
    then the active action; clamped to each key's slider range. A key nothing animates keeps
    its value."""
    frames = np.asarray(frames, dtype=np.float64)
    key = obj.data.shape_keys
    data = key.animation_data
    blocks = key.key_blocks
    layers = []  # (strip-like, {name: fcurve}, extrapolation, blend)
    if data is not None:
        for track in data.nla_tracks:
            if track.mute:
                continue
            strips = sorted(track.strips, key=lambda s: s.frame_start)
            for i, strip in enumerate(strips):
                if strip.mute or strip.action is None:
                    continue
                held = strip.extrapolation
                if held == "HOLD" and i > 0:
                    held = "HOLD_FORWARD"
                layers.append((strip, curves(strip.action), held, strip.blend_type))
        if data.action is not None:
            layers.append((None, curves(data.action), data.action_extrapolation, data.action_blend_type))
    columns = []
    for name in names:
        block = blocks[name]
        playing = [(strip, fcurves[name], held, mode) for strip, fcurves, held, mode in layers
                   if name in fcurves and not fcurves[name].mute]
        # The NLA starts a channel from its default (0 for a shape key); unanimated keys keep their value.
        value = np.zeros(len(frames)) if playing else np.full(len(frames), block.value, dtype=np.float64)
        for strip, fcurve, held, mode in playing:
            if strip is None:  # the active action: over its range, held as the animation data says
                values = np.array([fcurve.evaluate(f) for f in frames])
                weight = np.full(len(frames), data.action_influence)
                first, last = data.action.frame_range
                if held != "HOLD":
                    weight[frames < first] = 0.0
                if held == "NOTHING":
                    weight[frames > last] = 0.0
            else:
                values, weight = _strip_value(strip, fcurve, frames, held)
            value = _blend(value, values, weight, mode)
        columns.append(np.clip(value, block.slider_min, block.slider_max))
    return np.column_stack(columns).astype(np.float32) if columns else np.zeros((len(frames), 0), np.float32)


def animated_range(obj):
    """(first, last) frame of all animation on `obj`'s shape keys, or None."""
    key = obj.data.shape_keys
    data = key.animation_data if key is not None else None
    if data is None:
        return None
    ranges = []
    if data.action is not None:
        ranges += [fc.range() for fc in curves(data.action).values()]
    for track in data.nla_tracks:
        ranges += [(s.frame_start, s.frame_end) for s in track.strips if s.action is not None and not track.mute]
    if not ranges:
        return None
    return min(r[0] for r in ranges), max(r[1] for r in ranges)

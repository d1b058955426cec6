"""Generate and Clear: text to keys on a character's shape keys. Any part of the character may be
given (a face mesh, a sibling mesh, the armature): every mesh of it that carries mapped keys is
driven (adapters/character.py)."""
import bpy

from .. import native
from ..logic import caption, keyplan, limits, mapping
from . import animation, character, preview
from . import caption as caption_object


def character_meshes(obj, objects=None):
    """The meshes with shape keys of `obj`'s character (`objects`, if already gathered), or a
    MappingError saying there are none."""
    meshes = character.keyed_meshes(character.character_objects(obj) if objects is None else objects)
    if not meshes:
        raise mapping.MappingError(f"'{obj.name}' and its character have no shape keys for RoVis to animate; "
                                   f"add the RoVis head or a rig with visemes")
    return meshes


def _table_rows(objects):
    """The character's own mapping table: the rows of its first part (the given object) that has some."""
    for part in objects:
        rows = [(row.channel, row.key, row.weight, row.times, row.sealed) for row in getattr(part, "rovis_mapping", ())]
        if rows:
            return rows
    return []


def choose_preset(obj, preset=None, channels=None, use_table=True, objects=None):
    """(preset, RigKeys, reason) for `obj`'s character (`objects`, if already gathered): the
    character's own mapping table (unless `use_table` is False); else `preset` by id; else its
    VRM expression table; else the preset its keys fit best (by what they move, not only their
    names)."""
    objects = character.character_objects(obj) if objects is None else objects
    rig = character.rig_keys(character_meshes(obj, objects))
    presets = mapping.load_presets()
    rows = _table_rows(objects) if use_table else []
    if rows and preset is None:
        return mapping.custom_preset(rows, channels, rig), rig, "the character's own mapping table"
    if preset is not None:
        if preset == "vrm_table":
            table, source = character.vrm_expressions(objects)
            if not table:
                raise mapping.MappingError(f"'{obj.name}' has no VRM expression table (import it with the VRM add-on, "
                                           f"or read it from the .vrm file)")
            return mapping.vrm_table_preset(presets["vrm"], table, source), rig, source
        if preset not in presets:
            raise mapping.MappingError(f"unknown preset '{preset}'; use one of {', '.join([*presets, 'vrm_table'])}")
        return presets[preset], rig, "chosen"
    table, source = character.vrm_expressions(objects)
    if table:
        return mapping.vrm_table_preset(presets["vrm"], table, source), rig, source
    found = mapping.detect_preset(rig, presets)
    if found.preset is None:
        raise mapping.MappingError(f"no mapping preset fits the shape keys of '{obj.name}': {found.reason}")
    return presets[found.preset], rig, found.reason


def check_settings(*, rate=1.0, syllables_per_second=0.0, model="paper", emotion_intensity=1.0, blinks=True, seed=1,
                   fps=None, frame_start=None, density="bezier", tolerance=0.01, on_missing="error",
                   caption_mode="NONE", caption_display="OVERLAY", scene=None):
    """Generate's settings checked (logic/limits.py), before anything changes: keyplan.Settings
    with fps (the scene's own, even while a Preview plays slower) and frame_start filled in.
    ValueError naming the argument and its range."""
    scene = scene or bpy.context.scene
    limits.check_speech(rate=rate, syllables_per_second=syllables_per_second, model=model,
                        emotion_intensity=emotion_intensity, blinks=blinks, seed=seed, on_missing=on_missing)
    settings = keyplan.Settings(fps=preview.scene_fps(scene) if fps is None else fps,
                                frame_start=scene.frame_start if frame_start is None else frame_start,
                                density=density, tolerance=tolerance)
    settings.check()
    limits.choice(caption_mode, "caption_mode", caption.MODES)
    limits.choice(caption_display, "caption_display", [d[0] for d in caption_object.DISPLAYS])
    return settings


def require_editable(obj, scene=None):
    """`obj`'s character (its objects, `obj` first) and the scene Generate keys it in, or a
    ValueError when any of them is linked from a library (or a MappingError when the character
    has no keys): the check Generate makes before it, or Align for it, changes anything."""
    objects = character.character_objects(obj)
    character.require_editable([scene or bpy.context.scene], "animate in")
    character.require_editable([obj, *(o for o in objects if o.type == "ARMATURE"), *character_meshes(obj, objects)], "animate")
    return objects


def generate(obj, text, *, rate=1.0, syllables_per_second=0.0, model="paper", emotion_intensity=1.0, blinks=True, seed=1,
             fps=None, frame_start=None, density="bezier", tolerance=0.01, preset=None, on_missing="error",
             caption_mode="NONE", caption_display="OVERLAY", timing=None):
    """Animates the character of `obj` saying `text`. Everything is worked out first; Blender
    data changes only when it all succeeded. Raises the core's InputError (with line:column) for
    bad text, MappingError for a character that lacks keys, ValueError for bad settings (each
    named with its range, logic/limits.py) or a linked character. With `timing` (a rovis.Timing
    for this text) the phonemes follow a sound's times. Returns a summary: keys, curves, the
    meshes driven, the preset and why, what was skipped and lost, and the keys of yours that
    override RoVis's."""
    core = native.require_core()
    scene = bpy.context.scene
    settings = check_settings(rate=rate, syllables_per_second=syllables_per_second, model=model,
                              emotion_intensity=emotion_intensity, blinks=blinks, seed=seed, fps=fps,
                              frame_start=frame_start, density=density, tolerance=tolerance, on_missing=on_missing,
                              caption_mode=caption_mode, caption_display=caption_display, scene=scene)
    if not isinstance(text, str):
        raise ValueError(f"text must be a string, not {type(text).__name__}")
    tracks = core.animate(text, rate=rate, syllables_per_second=syllables_per_second, model=model,
                          emotion_intensity=emotion_intensity, blinks=blinks, seed=seed, timing=timing)
    limits.check_end_frame(settings.frame_start + keyplan.frame_count(tracks.duration, settings.fps) - 1)
    objects = require_editable(obj, scene)  # gathered once: the scene is scanned for its armature's meshes
    chosen, rig, reason = choose_preset(obj, preset, tracks.channels, objects=objects)
    mapped = mapping.resolve(chosen, tracks.channels, rig, on_missing, active=keyplan.active_channels(tracks))
    if not any(c.startswith("viseme.") for c in mapped.targets):
        raise mapping.MappingError(f"preset '{chosen.name}' finds no key on '{obj.name}' that moves the mouth; "
                                   f"pick another preset or fill the mapping table")
    plans = keyplan.plan_curves(tracks, mapped, settings, fit_samples=core.fit_samples)
    captions = caption.caption_timeline(tracks, text, caption_mode)
    meshes = {m.name: m for m in character_meshes(obj, objects)}
    overrides = {}
    for name in mapped.meshes:
        ranges = animation.user_key_ranges(meshes[name].data.shape_keys)
        driven = {p.key for p in plans if p.object == name}
        mine = {k: r for k, r in ranges.items() if k in driven}
        if mine:
            overrides[name] = mine
    if not preview.playing():  # a Preview that ended unseen (Blender 3.4): the scene's own speed back
        preview.restore(scene)
    window_manager = bpy.context.window_manager
    window_manager.progress_begin(0, len(mapped.meshes))
    try:
        for step, name in enumerate(mapped.meshes):
            animation.write_curves(meshes[name], [p for p in plans if p.object == name], overrides.get(name))
            window_manager.progress_update(step + 1)
    finally:
        window_manager.progress_end()
    face = character.face_mesh(list(meshes.values()), mapped)
    caption_object.set_caption(scene, captions, settings.frame_start, settings.fps, caption_display, anchor=face)
    result = keyplan.summary(tracks, mapped, plans, settings)
    result["reason"] = reason
    result["overrides"] = [f"{mesh}: {key} frames {first:g}-{last:g}" for mesh, keys in sorted(overrides.items())
                           for key, (first, last) in sorted(keys.items())]
    scene.frame_end = max(scene.frame_end, int(result["frame_end"]))
    return result


def chosen_preset(obj, preset=None):
    """(the preset, RigKeys) for `obj`'s character, as Generate would choose it."""
    chosen, rig, _reason = choose_preset(obj, preset)
    return chosen, rig


def fill_mapping_table(obj, preset=None):
    """Copies a preset's mapping (the detected one by default) into the object's table, to edit."""
    core = native.require_core()
    channels = core.animate("mama").channels
    chosen, rig, _reason = choose_preset(obj, preset, use_table=False)
    rows = [row for row in mapping.preset_rows(chosen, channels, rig) if rig.owners(row[1])]
    obj.rovis_mapping.clear()
    for channel, key, weight, times, sealed in rows:
        row = obj.rovis_mapping.add()
        row.channel, row.key, row.weight, row.times, row.sealed = channel, key, weight, times, sealed
    return len(rows)


def emotion_keys(obj, preset=None):
    """The object's shape keys that the (detected) preset drives from emotion channels only."""
    chosen, rig = chosen_preset(obj, preset)
    names = set(rig.names.get(obj.name, ()))
    if chosen.identity:
        return sorted(n for n in names if n.startswith("emotion."))
    # A key that speech also drives (ARKit's jawOpen) must stay unmasked, or the mask would stop speech.
    speech = {key for channel in chosen.channels if channel.startswith("viseme.") for key, _ in chosen.terms(channel)}
    return sorted({key for channel in chosen.channels if channel.startswith("emotion.")
                   for key, _ in chosen.terms(channel) if key in names and key not in speech})


def clear(obj):
    """Removes RoVis's animation from `obj`'s character; the user's stays (and an action of
    theirs that RoVis moved into the NLA is active again)."""
    meshes = character.keyed_meshes(character.character_objects(obj))
    character.require_editable(meshes, "clear")
    for o in meshes:
        animation.remove_curves(o)
    return [o.name for o in meshes]

"""Generate and Clear: text to keys on an object's shape keys (and its children's, so that the
bundled head's teeth and tongue move with it)."""
import bpy

from .. import native
from ..logic import caption, keyplan, mapping
from . import animation
from . import caption as caption_object


def animated_objects(obj):
    """The object and its mesh children that have shape keys."""
    objects = [o for o in (obj, *obj.children) if o.type == "MESH" and o.data.shape_keys is not None]
    if not objects:
        raise mapping.MappingError(f"'{obj.name}' has no shape keys for RoVis to animate; add the RoVis head or a rig with visemes")
    return objects


def generate(obj, text, *, rate=1.0, syllables_per_second=0.0, model="paper", emotion_intensity=1.0, blinks=True, seed=1,
             fps=None, frame_start=None, density="bezier", tolerance=0.01, preset=None, on_missing="error",
             caption_mode="NONE", caption_display="OVERLAY", timing=None):
    """Animates `obj` saying `text`. Everything is worked out first; Blender data changes only
    when it all succeeded. Raises the core's InputError (with line:column) for bad text,
    MappingError for a rig that lacks keys, ValueError for bad settings. With `timing` (a
    rovis.Timing for this text) the phonemes follow a sound's times. Returns a summary."""
    core = native.require_core()
    scene = bpy.context.scene
    settings = keyplan.Settings(fps=fps or scene.render.fps / scene.render.fps_base,
                                frame_start=scene.frame_start if frame_start is None else frame_start,
                                density=density, tolerance=tolerance)
    settings.check()
    objects = animated_objects(obj)
    table = [(row.channel, row.key, row.weight) for row in getattr(obj, "rovis_mapping", ())]
    if table and preset is None:  # the object's own table wins over detection
        chosen = mapping.custom_preset(table)
        keys_by_object = {o.name: [b.name for b in o.data.shape_keys.key_blocks[1:]] for o in objects}
    else:
        chosen, keys_by_object = chosen_preset(obj, preset)
    tracks = core.animate(text, rate=rate, syllables_per_second=syllables_per_second, model=model,
                          emotion_intensity=emotion_intensity, blinks=blinks, seed=seed, timing=timing)
    mapped = mapping.resolve(chosen, tracks.channels, keys_by_object, on_missing)
    plans = keyplan.plan_curves(tracks, mapped, settings, fit_samples=core.fit_samples)
    captions = caption.caption_timeline(tracks, text, caption_mode)
    if caption_display not in {d[0] for d in caption_object.DISPLAYS}:
        raise ValueError(f"caption_display must be OVERLAY or OBJECT, not {caption_display!r}")
    window_manager = bpy.context.window_manager
    window_manager.progress_begin(0, len(objects))
    try:
        for step, o in enumerate(objects):
            animation.write_curves(o, [p for p in plans if p.object == o.name])
            window_manager.progress_update(step + 1)
    finally:
        window_manager.progress_end()
    caption_object.set_caption(scene, captions, settings.frame_start, settings.fps, caption_display, anchor=obj)
    result = keyplan.summary(tracks, mapped, plans, settings)
    scene.frame_end = max(scene.frame_end, int(result["frame_end"]))
    return result


def chosen_preset(obj, preset=None):
    """(the preset, {object: key names}): `preset` by id, else the one detected from the keys."""
    keys_by_object = {o.name: [b.name for b in o.data.shape_keys.key_blocks[1:]] for o in animated_objects(obj)}
    presets = mapping.load_presets()
    preset_id = preset or mapping.detect_preset(keys_by_object, presets)
    if preset_id not in presets:
        raise mapping.MappingError(f"no mapping preset fits the shape keys of '{obj.name}'"
                                   if preset is None else f"unknown preset '{preset}'; use one of {', '.join(presets)}")
    return presets[preset_id], keys_by_object


def fill_mapping_table(obj, preset=None):
    """Copies a preset's mapping (the detected one by default) into the object's table, to edit."""
    core = native.require_core()
    chosen, keys_by_object = chosen_preset(obj, preset)
    rows = mapping.preset_rows(chosen, core.animate("mama").channels, keys_by_object)
    obj.rovis_mapping.clear()
    for channel, key, weight in rows:
        row = obj.rovis_mapping.add()
        row.channel, row.key, row.weight = channel, key, weight
    return len(rows)


def emotion_keys(obj, preset=None):
    """The object's shape keys that the (detected) preset drives from emotion channels only."""
    chosen, keys_by_object = chosen_preset(obj, preset)
    names = set(keys_by_object[obj.name])
    if chosen.identity:
        return sorted(n for n in names if n.startswith("emotion."))
    # A key that speech also drives (ARKit's jawOpen) must stay unmasked, or the mask would stop speech.
    speech = {key for channel, targets in chosen.channels.items() if channel.startswith("viseme.") for key in targets}
    return sorted({key for channel, targets in chosen.channels.items() if channel.startswith("emotion.")
                   for key in targets if key in names and key not in speech})


def clear(obj):
    """Removes RoVis's animation from `obj` (and its children); the user's stays."""
    for o in (obj, *obj.children):
        if o.type == "MESH":
            animation.remove_curves(o)

"""Preview: playback from the start frame at a fraction of the scene's speed, by a longer frame
(render.fps_base), and the speed put back when playback stops. Blender 4.x/5.x say so with
bpy.app.handlers.animation_playback_post; 3.4 has no such handler, so a timer polls whether
playback still runs. Whatever a preview left behind, the scene's own fps is scene_fps()."""
import bpy

SAVED = "rovis_fps_base"  # the scene's own fps_base while a preview plays slower
POLL_SECONDS = 0.25


def scene_fps(scene):
    """The scene's own frames a second, not a preview's slowed ones: what keys are timed in."""
    return scene.render.fps / scene.get(SAVED, scene.render.fps_base)


def playing():
    """Whether any window plays the animation."""
    windows = bpy.context.window_manager.windows if bpy.context.window_manager else ()
    return any(w.screen is not None and w.screen.is_animation_playing for w in windows)


def start(scene, speed):
    """Plays from the start frame at `speed` (0.05-1) of the scene's fps; speeds do not compound."""
    screen = bpy.context.screen
    if screen is not None and screen.is_animation_playing:
        bpy.ops.screen.animation_cancel(restore_frame=False)
    scene[SAVED] = scene.get(SAVED, scene.render.fps_base)
    scene.render.fps_base = scene[SAVED] / speed
    scene.frame_set(scene.rovis.frame_start)
    if screen is not None:
        bpy.ops.screen.animation_play()
    if not hasattr(bpy.app.handlers, "animation_playback_post") and not bpy.app.timers.is_registered(poll):
        bpy.app.timers.register(poll, first_interval=POLL_SECONDS)


@bpy.app.handlers.persistent
def restore(scene, *args):
    """The scene's own speed back (the end of playback, or the next Generate)."""
    base = scene.get(SAVED)
    if base is not None:
        scene.render.fps_base = base
        del scene[SAVED]


def poll():
    """Blender 3.4's end of playback: a timer that restores every slowed scene once nothing plays."""
    if playing():
        return POLL_SECONDS
    for scene in bpy.data.scenes:
        restore(scene)
    return None


def unregister():
    if bpy.app.timers.is_registered(poll):
        bpy.app.timers.unregister(poll)

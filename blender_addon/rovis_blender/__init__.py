# RoVis: Romanian text to a talking 3D character.
# This file only registers. bl_info is the project's single version number: CMake reads it
# (see the top CMakeLists.txt) and feeds the manifest, the Python package and `rovis --version`.
bl_info = {
    "name": "RoVis",
    "author": "RoVis developers",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "View3D > Sidebar > RoVis",
    "description": "Romanian text to visual speech: visemes, tongue, emotions and blinks",
    "category": "Animation",
}


def register():
    # Imported here so that the bpy-free parts (logic, native) import without Blender.
    import bpy

    from . import operators, properties, translations, ui
    from .adapters import caption, preview

    properties.register()
    for cls in (*operators.classes, *ui.classes):
        bpy.utils.register_class(cls)
    for name, prop in operators.properties.items():
        setattr(bpy.types.Object, name, prop)
    for menu, draw in operators.menus:
        menu.append(draw)
    caption.register()
    # Blender 3.4 has no animation_playback_post: there a Preview polls with a timer (adapters/preview.py).
    playback = getattr(bpy.app.handlers, "animation_playback_post", None)
    if playback is not None and preview.restore not in playback:
        playback.append(preview.restore)
    translations.register(__name__)


def unregister():
    import bpy

    from . import operators, properties, translations, ui
    from .adapters import caption, preview

    translations.unregister(__name__)
    playback = getattr(bpy.app.handlers, "animation_playback_post", None)
    if playback is not None and preview.restore in playback:
        playback.remove(preview.restore)
    preview.unregister()
    caption.unregister()
    for menu, draw in operators.menus:
        menu.remove(draw)
    for name in operators.properties:
        delattr(bpy.types.Object, name)
    for cls in reversed((*operators.classes, *ui.classes)):
        bpy.utils.unregister_class(cls)
    properties.unregister()

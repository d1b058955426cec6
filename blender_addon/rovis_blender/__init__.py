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

    from . import operators

    for cls in operators.classes:
        bpy.utils.register_class(cls)


def unregister():
    import bpy

    from . import operators

    for cls in reversed(operators.classes):
        bpy.utils.unregister_class(cls)

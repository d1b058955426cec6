"""Finds the native core bundled with the add-on, and says clearly when it is missing."""
import os
import platform
import sys

from .logic import native_modules

try:
    from . import rovis as core
    LOAD_ERROR = None
except ImportError as error:  # a build for another Python or platform, or a system that lacks what it needs
    core = None
    try:
        import bpy

        blender = f"Blender {bpy.app.version_string}"
    except ImportError:  # plain Python (the add-on's logic tests)
        blender = "this Python"
    from . import bl_info

    folder = os.path.join(os.path.dirname(__file__), "rovis")
    LOAD_ERROR = native_modules.load_failure_message(
        blender,
        f"{sys.version_info.major}.{sys.version_info.minor}",
        native_modules.this_platform(sys.platform, platform.machine()),
        native_modules.bundled_builds(os.listdir(folder) if os.path.isdir(folder) else []),
        str(error),
        ".".join(str(n) for n in bl_info["version"]),
    )


def require_core():
    """The `rovis` package, or a RuntimeError that tells the user how to get it."""
    if core is None:
        raise RuntimeError(LOAD_ERROR)
    return core

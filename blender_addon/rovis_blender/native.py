"""Finds the native core bundled with the add-on, and says clearly when it is missing."""
import sys

try:
    from . import rovis as core
    LOAD_ERROR = None
except ImportError as error:  # the add-on was copied without a build, or for another Python
    core = None
    LOAD_ERROR = (
        f"RoVis's native core is not built for this Blender's Python "
        f"{sys.version_info.major}.{sys.version_info.minor} ({error}). "
        f"Build it with scripts/build, or install the zip from build/dist/."
    )


def require_core():
    """The `rovis` package, or a RuntimeError that tells the user how to get it."""
    if core is None:
        raise RuntimeError(LOAD_ERROR)
    return core

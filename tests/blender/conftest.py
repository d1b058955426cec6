import importlib
import os

import pytest


@pytest.fixture(scope="session")
def addon():
    """The installed, enabled add-on module (rovis_blender, or bl_ext.user_default.rovis_blender)."""
    return importlib.import_module(os.environ["ROVIS_ADDON_MODULE"])


@pytest.fixture(scope="session")
def api(addon):
    """rovis_blender.api of the installed add-on."""
    return importlib.import_module(addon.__name__ + ".api")


@pytest.fixture(scope="session")
def evaluated():
    """A function: the evaluated mesh's vertex positions of an object at the current frame."""
    import bpy
    import numpy as np

    def positions(obj):
        depsgraph = bpy.context.evaluated_depsgraph_get()
        mesh = obj.evaluated_get(depsgraph).to_mesh()
        try:
            co = np.empty(len(mesh.vertices) * 3, dtype=np.float32)
            mesh.vertices.foreach_get("co", co)
            return co.reshape(-1, 3)
        finally:
            obj.evaluated_get(depsgraph).to_mesh_clear()

    return positions

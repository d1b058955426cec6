import importlib
import os

import pytest


@pytest.fixture(scope="session")
def addon():
    """The installed, enabled add-on module (rovis_blender, or bl_ext.user_default.rovis_blender)."""
    return importlib.import_module(os.environ["ROVIS_ADDON_MODULE"])

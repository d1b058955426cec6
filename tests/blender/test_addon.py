"""The add-on inside a real Blender: installed from the zip, enabled, reaching its native core."""
import os

import bpy


def test_installed_copy_is_used_not_the_source_tree(addon):
    # The zip must carry everything: the add-on runs from the user's scripts/extensions folder.
    # Compared as the system spells paths: Blender for Windows under Wine is given POSIX ones.
    def spelled(path):
        return os.path.normcase(os.path.abspath(path))
    installed = spelled(os.path.dirname(addon.__file__))
    assert any(installed.startswith(spelled(os.environ[v])) for v in ("BLENDER_USER_RESOURCES", "BLENDER_USER_SCRIPTS")), installed


def test_native_core_loads_for_this_blenders_python(addon):
    import addon_utils

    core = addon.native.require_core()
    assert core.__file__.startswith(os.path.dirname(addon.__file__))
    # module_bl_info reads bl_info for an add-on and blender_manifest.toml for an extension:
    # the version number must be the same through both doors.
    version = addon_utils.module_bl_info(addon)["version"]
    assert core.__version__ == ".".join(str(n) for n in version)


def test_core_normalizes_romanian_text_inside_blender(addon):
    core = addon.native.require_core()
    assert core.normalize_text("ţară şi ma\u0306r").text == "țară și măr"


def test_describe_operator_is_registered_and_reports(addon):
    assert hasattr(bpy.types, "ROVIS_OT_describe_text")
    assert bpy.ops.rovis.describe_text(text="Bună ziua!") == {"FINISHED"}


def test_disable_unregisters_and_enable_restores(addon):
    import addon_utils

    name = addon.__name__
    addon_utils.disable(name, default_set=True)
    try:
        assert not hasattr(bpy.types, "ROVIS_OT_describe_text")
    finally:
        addon_utils.enable(name, default_set=True, handle_error=lambda e: (_ for _ in ()).throw(e))
    assert hasattr(bpy.types, "ROVIS_OT_describe_text")

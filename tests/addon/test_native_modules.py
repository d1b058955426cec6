"""The add-on's choice of native core (logic/native_modules.py): which builds a release carries,
read from the module names, and what a user whose Blender none of them fits is told."""
import pytest

from rovis_blender.logic import native_modules as nm
from rovis_blender.logic.native_modules import NativeBuild

# (sys.platform, platform.machine(), Blender's platform name): the machines Blender runs on.
PLATFORMS = [
    ("linux", "x86_64", "linux-x64"),
    ("linux", "aarch64", "linux-arm64"),
    ("win32", "AMD64", "windows-x64"),  # Windows says AMD64, upper case
    ("win32", "ARM64", "windows-arm64"),
    ("darwin", "arm64", "macos-arm64"),
    ("darwin", "x86_64", "macos-x64"),
]


@pytest.mark.parametrize("sys_platform,machine,name", PLATFORMS)
def test_each_platform_has_blenders_extension_name(sys_platform, machine, name):
    assert nm.this_platform(sys_platform, machine) == name


def test_builds_are_read_from_the_module_names_and_nothing_else():
    names = [
        "_rovis.cpython-311-x86_64-linux-gnu.so",
        "_rovis.cpython-313-x86_64-linux-gnu.so",
        "_rovis.cp311-win_amd64.pyd",
        "_rovis.cpython-311-darwin.so",  # a universal macOS module: the name has no architecture
        "__init__.py", "__init__.pyi", "espeak-ng-data", "_rovis.so", "_rovis.cp311-win_amd64.pyd.partial",
    ]
    assert nm.bundled_builds(names) == [
        NativeBuild("3.11", "linux-x64"), NativeBuild("3.13", "linux-x64"),
        NativeBuild("3.11", "macos"), NativeBuild("3.11", "windows-x64"),
    ]


def test_python_versions_sort_as_numbers():
    names = ["_rovis.cpython-310-x86_64-linux-gnu.so", "_rovis.cpython-39-x86_64-linux-gnu.so"]
    assert [b.python for b in nm.bundled_builds(names)] == ["3.9", "3.10"]


def message(python, platform, builds, error="No module named 'rovis_blender.rovis._rovis'"):
    return nm.load_failure_message("Blender 5.1.0", python, platform, builds, error, "0.2.0")


def test_a_blender_with_a_newer_python_is_told_which_pythons_the_add_on_carries():
    """Blender 5.1 moved to Python 3.13: an add-on built for 3.11 cannot load there."""
    text = message("3.13", "linux-x64", [NativeBuild("3.11", "linux-x64")])
    assert "no build for Blender 5.1.0 (Python 3.13, linux-x64)" in text
    assert "carries Python 3.11 on linux-x64" in text
    assert "built for Python 3.13" in text


def test_another_platforms_zip_names_the_one_to_install():
    """The Linux zip installed on Windows."""
    text = message("3.11", "windows-x64", [NativeBuild("3.11", "linux-x64")])
    assert "rovis_blender-0.2.0-windows-x64.zip" in text


def test_a_build_that_fits_but_fails_to_load_says_so_with_the_reason():
    """An older glibc, or a system library missing: the module is there, so 'no build' would mislead."""
    error = "/lib/x86_64-linux-gnu/libc.so.6: version `GLIBC_2.34' not found"
    text = message("3.11", "linux-x64", [NativeBuild("3.11", "linux-x64")], error)
    assert "is here but did not load" in text and "GLIBC_2.34" in text
    assert "no build" not in text


def test_a_universal_macos_module_fits_both_macs():
    for mac in ("macos-arm64", "macos-x64"):
        assert "is here but did not load" in message("3.11", mac, [NativeBuild("3.11", "macos")])


def test_a_source_tree_without_a_build_points_at_the_build_script():
    text = message("3.11", "linux-x64", [])
    assert "carries no native core at all" in text and "scripts/build" in text


def test_the_add_on_without_its_core_loads_and_names_this_python(tmp_path):
    """native.py itself: an add-on copied without its rovis/ folder must still import, with the
    message ready for the panel (not a traceback at registration)."""
    import os
    import platform
    import shutil
    import subprocess
    import sys

    source = os.path.join(os.path.dirname(__file__), "..", "..", "blender_addon", "rovis_blender")
    shutil.copytree(source, tmp_path / "rovis_blender", ignore=shutil.ignore_patterns("rovis", "__pycache__"))
    done = subprocess.run([sys.executable, "-c", "from rovis_blender import native; print(native.LOAD_ERROR)"],
                          cwd=tmp_path, capture_output=True, text=True, env={**os.environ, "PYTHONPATH": str(tmp_path)})
    assert done.returncode == 0, done.stderr
    here = nm.this_platform(sys.platform, platform.machine())
    assert f"this Python (Python {sys.version_info.major}.{sys.version_info.minor}, {here})" in done.stdout
    assert "carries no native core at all" in done.stdout

"""Which native core builds an add-on carries, and what to tell a user whose Blender none fits.

A release carries one `_rovis` module per Python ABI and platform in its `rovis/` folder
(`_rovis.cpython-311-x86_64-linux-gnu.so`, `_rovis.cp311-win_amd64.pyd`, ...). Python's import
picks the one whose suffix matches the running interpreter, so choosing needs no code; what
needs code is the message when nothing matches, or when the match fails to load (an older glibc,
a missing system library). Blender's platform names are the extension platforms of
blender_manifest.toml: linux-x64, windows-x64, windows-arm64, macos-arm64, macos-x64."""
import re
from typing import NamedTuple

_MACHINES = {"x86_64": "x64", "amd64": "x64", "arm64": "arm64", "aarch64": "arm64"}

# Module suffixes: CPython's on Linux and macOS (cpython-311-x86_64-linux-gnu, cpython-311-darwin),
# the short form on Windows (cp311-win_amd64).
_POSIX_SUFFIX = re.compile(r"^_rovis\.cpython-(\d)(\d+)-(?:(x86_64|aarch64)-linux-gnu|darwin)\.so$")
_WINDOWS_SUFFIX = re.compile(r"^_rovis\.cp(\d)(\d+)-win_(amd64|arm64)\.pyd$")


class NativeBuild(NamedTuple):
    python: str    # "3.11"
    platform: str  # "linux-x64"; "macos" when the name does not say the architecture


def this_platform(sys_platform: str, machine: str) -> str:
    """Blender's name for the platform `sys.platform` and `platform.machine()` describe."""
    system = "windows" if sys_platform.startswith("win") else "macos" if sys_platform == "darwin" else "linux"
    return f"{system}-{_MACHINES.get(machine.lower(), machine.lower())}"


def bundled_builds(file_names) -> list:
    """The builds among a folder's file names, sorted; other files are ignored."""
    builds = set()
    for name in file_names:
        if match := _POSIX_SUFFIX.match(name):
            major, minor, machine = match.groups()
            platform = f"linux-{_MACHINES[machine]}" if machine else "macos"
        elif match := _WINDOWS_SUFFIX.match(name):
            major, minor, machine = match.groups()
            platform = f"windows-{_MACHINES[machine]}"
        else:
            continue
        builds.add(NativeBuild(f"{major}.{minor}", platform))
    return sorted(builds, key=lambda b: (b.platform, tuple(int(p) for p in b.python.split("."))))


def fits(build: NativeBuild, python: str, platform: str) -> bool:
    # A macOS module named without its architecture is universal (both slices in one file).
    return build.python == python and (build.platform == platform or (build.platform == "macos" and platform.startswith("macos-")))


def load_failure_message(blender: str, python: str, platform: str, builds: list, error: str, version: str) -> str:
    """What the panel says when `from . import rovis` failed with `error`: which Blender, Python
    and platform this is, what the add-on carries, and what to install instead."""
    here = f"{blender} (Python {python}, {platform})"
    if any(fits(b, python, platform) for b in builds):
        return (f"RoVis's native core for {here} is here but did not load: {error}. "
                f"The system may lack a library it needs, or be older than the build supports (docs/platforms.md).")
    carried = ", ".join(f"Python {b.python} on {b.platform}" for b in builds) or "no native core at all"
    if any(b.platform == platform or (b.platform == "macos" and platform.startswith("macos-")) for b in builds):
        advice = f"Install a RoVis release built for Python {python}, or a Blender whose Python is one of those."
    else:
        advice = f"Install rovis_blender-{version}-{platform}.zip, the release built for this platform."
    if not builds:  # a source tree's add-on before its first build
        advice += " In a source tree, scripts/build makes the core for this Python."
    return f"RoVis's native core has no build for {here}; this add-on carries {carried}. {advice}"

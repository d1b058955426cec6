"""The circular bake's point cache (adapters/circular.py): its file name and its size. bpy-free.
The core writes the file (rovis.CircularKeys.write_pc2, through rovis::write_file)."""
import hashlib
import re

PC2_HEADER = 32        # "POINTCACHE2\0", version, points, start frame, sample rate, samples
LARGE = 1 << 30        # 1 GiB: above it a bake needs allow_large=True (the operator asks first)


def pc2_bytes(frames, vertices):
    """A PC2 file's size: a float xyz (12 bytes) per vertex and frame, after the header."""
    return PC2_HEADER + int(frames) * int(vertices) * 12


def cache_file_name(name):
    """A file name for an object's cache: its name made safe for any file system, plus a short
    hash of the exact name, so that "Ana/1" and "Ana_1" never share (and overwrite) one file."""
    safe = re.sub(r"[^\w.-]", "_", name).strip(".") or "object"
    return f"{safe[:64]}-{hashlib.sha1(name.encode('utf-8')).hexdigest()[:8]}.pc2"


def check_size(frames, vertices, allow_large=False):
    """The bake's size in bytes; a ValueError above LARGE unless `allow_large`."""
    size = pc2_bytes(frames, vertices)
    if size > LARGE and not allow_large:
        raise ValueError(f"the circular bake would write {size / 1e9:.1f} GB ({frames} frames x {vertices} vertices); "
                         f"shorten the frame range, or pass allow_large=True to write it anyway")
    return size

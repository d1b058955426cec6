"""The circular bake's point cache (adapters/circular.py): its file name, its size, and the
writing of the file. bpy-free."""
import hashlib
import os
import re
import stat
import struct
import tempfile

import numpy as np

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


def write_file(path, write):
    """Writes `path` as rovis::write_file does (core/files.hpp): `write(file)` fills an
    unpredictable temporary beside it (tempfile.mkstemp: created exclusively, never through a
    link someone placed), which takes the existing file's mode and replaces the file when
    complete; on any failure (a stop included) the temporary is removed and the file is as it
    was. A symlink is written through: its target is replaced and the link stays. A FIFO or a
    device is written directly. Returns the path written."""
    path = os.path.realpath(path)  # through links: the target is what gets replaced
    try:
        existing = os.stat(path)
    except FileNotFoundError:
        existing = None
    if existing is not None and not stat.S_ISREG(existing.st_mode):
        with open(path, "wb") as file:
            write(file)
        return path
    folder, name = os.path.split(path)
    descriptor, temporary = tempfile.mkstemp(prefix=f".{name}.", suffix=".partial", dir=folder)
    try:
        if existing is not None:
            mode = stat.S_IMODE(existing.st_mode)
        else:  # mkstemp makes 0600; a new file gets what open() would give it, 0666 less the umask
            umask = os.umask(0o022)
            os.umask(umask)
            mode = 0o666 & ~umask
        os.fchmod(descriptor, mode)
        with os.fdopen(descriptor, "wb") as file:
            descriptor = None  # the file object closes it now
            write(file)
        os.replace(temporary, path)
    except BaseException:
        if descriptor is not None:
            os.close(descriptor)
        try:
            os.remove(temporary)
        except FileNotFoundError:
            pass
        raise
    return path


def pc2_header(points, start_frame, sample_rate, samples):
    """PC2's 32 bytes: "POINTCACHE2\\0", version 1, points, start frame, sample rate, samples."""
    return struct.pack("<12siiffi", b"POINTCACHE2", 1, int(points), float(start_frame), float(sample_rate), int(samples))


def write_pc2(path, points, frames, bake, start_frame=1.0, sample_rate=1.0):
    """A PC2 file of `frames` frames of `points` vertices into `path` (write_file: whole, or not
    at all). `bake(first, count)` gives frames first.. first+count-1 as (count, points, 3)
    positions; they come in blocks of about 64 MB, so memory stays bounded by the block."""
    block = max(1, (64 << 20) // max(1, int(points) * 12))

    def write(file):
        file.write(pc2_header(points, start_frame, sample_rate, frames))
        for first in range(0, int(frames), block):
            count = min(block, int(frames) - first)
            positions = np.ascontiguousarray(bake(first, count), dtype="<f4")
            if positions.shape != (count, int(points), 3):
                raise ValueError(f"the bake gave {positions.shape} positions, not {(count, int(points), 3)}")
            file.write(memoryview(positions).cast("B"))

    return write_file(path, write)

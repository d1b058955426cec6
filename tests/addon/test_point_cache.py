"""The circular bake's point-cache file as the add-on writes it (adapters/circular.py calls the
core's rovis.CircularKeys.write_pc2, which writes through rovis::write_file): its size as
logic/point_cache.py reckons it, whole or not at all, through links, with the mode kept, a FIFO
written in place. Plain pytest, no Blender."""
import os
import stat
import struct
import subprocess
import sys

import numpy as np
import pytest

import rovis
from rovis_blender.logic import point_cache

# One triangle whose key lifts it by 1: a frame's weight w puts every vertex at height w.
BASIS = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], np.float32)


def keys():
    return rovis.CircularKeys(BASIS, (BASIS + [0, 0, 1])[None], np.array([3], np.uint32), np.array([0, 1, 2], np.uint32))


def weights(frames):
    return np.arange(frames, dtype=np.float32)[:, None] / 4


def write_pc2(path, frames=5, start_frame=1.0):
    keys().write_pc2(str(path), weights(frames), start_frame=start_frame, sample_rate=1.0)


def test_a_pc2_file_is_its_header_then_every_frame_in_order(tmp_path):
    path = tmp_path / "cache.pc2"
    write_pc2(path, 5, start_frame=3.0)
    data = path.read_bytes()
    assert len(data) == point_cache.pc2_bytes(5, 3), "the size the bake checks against 1 GiB is what is written"
    assert struct.unpack("<12siiffi", data[:32]) == (b"POINTCACHE2\0", 1, 3, 3.0, 1.0, 5)
    positions = np.frombuffer(data[32:], "<f4").reshape(5, 3, 3)
    assert np.allclose(positions[:, :, 2], weights(5)), "frame f holds the weights of frame f"


FAILING_WRITE = """
import resource, signal, sys
import numpy as np
sys.path[:0] = sys.argv[2:]
from test_point_cache import write_pc2
signal.signal(signal.SIGXFSZ, signal.SIG_IGN)  # a write past the limit fails with EFBIG instead
resource.setrlimit(resource.RLIMIT_FSIZE, (1000, 1000))
try:
    write_pc2(sys.argv[1], frames=1000)
except RuntimeError as error:
    print(error)
"""


def test_a_failed_write_leaves_the_old_file_and_no_temporary(tmp_path):
    path = tmp_path / "cache.pc2"
    path.write_bytes(b"old")
    # The disk "fills up" after 1000 bytes: the header and a few frames are written, then the write fails.
    failed = subprocess.run([sys.executable, "-c", FAILING_WRITE, str(path), os.path.dirname(__file__), *sys.path],
                            capture_output=True, text=True, timeout=60)
    assert "cannot write" in failed.stdout and str(path) in failed.stdout, failed.stdout + failed.stderr
    assert path.read_bytes() == b"old"
    assert os.listdir(tmp_path) == ["cache.pc2"]


def test_the_temporary_is_unpredictable_and_never_a_placed_link(tmp_path):
    victim = tmp_path / "victim"
    victim.write_bytes(b"keep me")
    path = tmp_path / "cache.pc2"
    (tmp_path / "cache.pc2.partial").symlink_to(victim)  # the core's old fixed temporary name
    write_pc2(path, 1)
    assert victim.read_bytes() == b"keep me"
    assert path.stat().st_size == point_cache.pc2_bytes(1, 3) and not path.is_symlink()


def test_the_mode_is_kept_and_a_new_file_gets_the_umask(tmp_path):
    path = tmp_path / "cache.pc2"
    path.write_bytes(b"old")
    path.chmod(0o640)
    write_pc2(path, 1)
    assert stat.S_IMODE(path.stat().st_mode) == 0o640 and path.stat().st_size == point_cache.pc2_bytes(1, 3)
    umask = os.umask(0o027)
    try:
        write_pc2(tmp_path / "new.pc2", 1)
    finally:
        os.umask(umask)
    assert stat.S_IMODE((tmp_path / "new.pc2").stat().st_mode) == 0o640


def test_a_link_is_written_through_to_its_target(tmp_path):
    target = tmp_path / "real" / "cache.pc2"
    target.parent.mkdir()
    target.write_bytes(b"old")
    link = tmp_path / "cache.pc2"
    link.symlink_to(target)
    write_pc2(link, 2)
    assert link.is_symlink() and target.stat().st_size == point_cache.pc2_bytes(2, 3)
    assert sorted(os.listdir(target.parent)) == ["cache.pc2"]


def test_a_fifo_is_written_directly(tmp_path):
    fifo = tmp_path / "cache.pc2"
    os.mkfifo(fifo)
    read = os.open(fifo, os.O_RDONLY | os.O_NONBLOCK)
    try:
        write_pc2(fifo, 1)
        assert len(os.read(read, 1000)) == point_cache.pc2_bytes(1, 3)
    finally:
        os.close(read)
    assert stat.S_ISFIFO(fifo.lstat().st_mode)


def test_a_missing_folder_is_an_error_naming_the_path(tmp_path):
    path = tmp_path / "missing" / "cache.pc2"
    with pytest.raises(rovis.Error, match="cannot write .*missing/cache.pc2"):
        write_pc2(path, 1)
    assert not (tmp_path / "missing").exists()

"""The circular bake's point-cache file (logic/point_cache.py), written as rovis::write_file
writes: whole or not at all, through links, with the mode kept. Plain pytest, no Blender."""
import os
import stat
import struct

import numpy as np
import pytest

from rovis_blender.logic import point_cache


def frames_of(points):
    return lambda first, count: np.arange(first, first + count, dtype=np.float32)[:, None, None] * np.ones((1, points, 3), np.float32)


def test_a_pc2_file_is_its_header_then_every_frame_in_order(tmp_path):
    path = tmp_path / "cache.pc2"
    point_cache.write_pc2(str(path), 2, 5, frames_of(2), start_frame=3.0, sample_rate=1.0)
    data = path.read_bytes()
    assert len(data) == point_cache.pc2_bytes(5, 2)
    assert struct.unpack("<12siiffi", data[:32]) == (b"POINTCACHE2\0", 1, 2, 3.0, 1.0, 5)
    positions = np.frombuffer(data[32:], "<f4").reshape(5, 2, 3)
    assert (positions[:, 0, 0] == np.arange(5)).all()


def test_a_failed_write_leaves_the_old_file_and_no_temporary(tmp_path):
    path = tmp_path / "cache.pc2"
    path.write_bytes(b"old")

    def broken(first, count):
        raise KeyboardInterrupt  # a stop halfway, after the header is written

    with pytest.raises(KeyboardInterrupt):
        point_cache.write_pc2(str(path), 2, 5, broken)
    assert path.read_bytes() == b"old"
    assert os.listdir(tmp_path) == ["cache.pc2"]


def test_the_temporary_is_unpredictable_and_never_a_placed_link(tmp_path):
    victim = tmp_path / "victim"
    victim.write_bytes(b"keep me")
    path = tmp_path / "cache.pc2"
    (tmp_path / "cache.pc2.partial").symlink_to(victim)  # the core's old fixed temporary name
    point_cache.write_pc2(str(path), 1, 1, frames_of(1))
    assert victim.read_bytes() == b"keep me"
    assert path.stat().st_size == point_cache.pc2_bytes(1, 1) and not path.is_symlink()


def test_the_mode_is_kept_and_a_new_file_gets_the_umask(tmp_path):
    path = tmp_path / "cache.pc2"
    path.write_bytes(b"old")
    path.chmod(0o640)
    point_cache.write_pc2(str(path), 1, 1, frames_of(1))
    assert stat.S_IMODE(path.stat().st_mode) == 0o640
    umask = os.umask(0o027)
    try:
        point_cache.write_pc2(str(tmp_path / "new.pc2"), 1, 1, frames_of(1))
    finally:
        os.umask(umask)
    assert stat.S_IMODE((tmp_path / "new.pc2").stat().st_mode) == 0o640


def test_a_link_is_written_through_to_its_target(tmp_path):
    target = tmp_path / "real" / "cache.pc2"
    target.parent.mkdir()
    target.write_bytes(b"old")
    link = tmp_path / "cache.pc2"
    link.symlink_to(target)
    point_cache.write_pc2(str(link), 1, 2, frames_of(1))
    assert link.is_symlink() and target.stat().st_size == point_cache.pc2_bytes(2, 1)
    assert sorted(os.listdir(target.parent)) == ["cache.pc2"]


def test_a_fifo_is_written_directly(tmp_path):
    fifo = tmp_path / "cache.pc2"
    os.mkfifo(fifo)
    read = os.open(fifo, os.O_RDONLY | os.O_NONBLOCK)
    try:
        point_cache.write_pc2(str(fifo), 1, 1, frames_of(1))
        assert len(os.read(read, 1000)) == point_cache.pc2_bytes(1, 1)
    finally:
        os.close(read)
    assert stat.S_ISFIFO(fifo.lstat().st_mode)

"""A minimal GLB reader for the tests (numpy only): the JSON, accessors as arrays, and each
mesh's morph-weight animation, so that exports can be checked without Blender's importer."""
import json
import os
import shutil
import struct
import subprocess

import numpy as np

_COMPONENTS = {5120: np.int8, 5121: np.uint8, 5122: np.int16, 5123: np.uint16, 5125: np.uint32, 5126: np.float32}
_SIZES = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT4": 16}


class Glb:
    def __init__(self, path):
        with open(path, "rb") as f:
            data = f.read()
        magic, version, _ = struct.unpack_from("<4sII", data, 0)
        assert magic == b"glTF" and version == 2, "not a glTF 2.0 binary"
        length, kind = struct.unpack_from("<I4s", data, 12)
        assert kind == b"JSON"
        self.json = json.loads(data[20:20 + length])
        offset = 20 + length
        self.bin = b""
        if offset < len(data):
            bin_length, kind = struct.unpack_from("<I4s", data, offset)
            assert kind == b"BIN\0"
            self.bin = data[offset + 8:offset + 8 + bin_length]

    def _view(self, view_index, offset, count, dtype, width):
        view = self.json["bufferViews"][view_index]
        start = view.get("byteOffset", 0) + offset
        stride = view.get("byteStride", dtype.itemsize * width)
        rows = np.frombuffer(self.bin, dtype=np.uint8, count=stride * (count - 1) + dtype.itemsize * width, offset=start)
        out = np.lib.stride_tricks.as_strided(rows, shape=(count, dtype.itemsize * width), strides=(stride, 1))
        return np.ascontiguousarray(out).view(dtype).reshape(count, width)

    def accessor(self, index):
        """An accessor as a (count, components) array, sparse ones (5.x's morph targets) filled in."""
        acc = self.json["accessors"][index]
        dtype = np.dtype(_COMPONENTS[acc["componentType"]])
        width = _SIZES[acc["type"]]
        if "bufferView" in acc:
            values = self._view(acc["bufferView"], acc.get("byteOffset", 0), acc["count"], dtype, width)
        else:
            values = np.zeros((acc["count"], width), dtype=dtype)
        sparse = acc.get("sparse")
        if sparse:
            where, what = sparse["indices"], sparse["values"]
            rows = self._view(where["bufferView"], where.get("byteOffset", 0), sparse["count"],
                              np.dtype(_COMPONENTS[where["componentType"]]), 1)[:, 0]
            values = values.copy()
            values[rows] = self._view(what["bufferView"], what.get("byteOffset", 0), sparse["count"], dtype, width)
        return values

    def node_named(self, name):
        return next(i for i, n in enumerate(self.json["nodes"]) if n.get("name") == name)

    def target_names(self, node):
        return self.json["meshes"][self.json["nodes"][node]["mesh"]]["extras"]["targetNames"]

    def weights(self, node, animation=0):
        """(times, weights[time, target]) of the node's `weights` channel."""
        anim = self.json["animations"][animation]
        channel = next(c for c in anim["channels"] if c["target"] == {"node": node, "path": "weights"})
        sampler = anim["samplers"][channel["sampler"]]
        times = self.accessor(sampler["input"])[:, 0]
        values = self.accessor(sampler["output"]).reshape(len(times), -1)
        return times, values

    def primitives(self, node):
        """[(positions, {target name: position deltas})] of the node's mesh."""
        mesh = self.json["meshes"][self.json["nodes"][node]["mesh"]]
        names = mesh["extras"]["targetNames"]
        return [(self.accessor(p["attributes"]["POSITION"]),
                 {n: self.accessor(t["POSITION"]) for n, t in zip(names, p.get("targets", []))})
                for p in mesh["primitives"]]


TOP = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
CHECK_GLTF = os.path.join(TOP, "tests", "export", "check_gltf.mjs")


def check_gltf(path):
    """(exit code, summary) of tests/export/check_gltf.mjs (the Khronos validator, then three.js
    in node) on `path`, or a skip where this Blender runs without node (the sid chroot); the host
    lanes set ROVIS_REQUIRE_NODE, and there a missing node fails."""
    import pytest

    node = shutil.which("node")
    if node is None or not os.path.isdir(os.path.join(TOP, "node_modules", "three")):
        if os.environ.get("ROVIS_REQUIRE_NODE"):
            pytest.fail("node and the npm test tools (scripts/bootstrap) are needed for the glTF checks")
        pytest.skip("no node here for the glTF validator and three.js")
    run = subprocess.run([node, CHECK_GLTF, path], capture_output=True, text=True, timeout=120)
    lines = run.stdout.splitlines()
    assert run.returncode in (0, 1) and len(lines) == 1, f"not one JSON line:\n{run.stdout}{run.stderr}"
    return run.returncode, json.loads(lines[0])

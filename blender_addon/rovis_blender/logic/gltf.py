"""A .glb with a new morph-weight animation, without re-exporting its meshes: batches export a
character's meshes once and then only write each clip's weights. bpy-free (numpy only)."""
import copy
import json
import struct

import numpy as np

FLOAT = 5126


def read_glb(data):
    """(the JSON document, the BIN chunk) of a GLB's bytes."""
    magic, version, _ = struct.unpack_from("<4sII", data, 0)
    if magic != b"glTF" or version != 2:
        raise ValueError("not a glTF 2.0 binary")
    length, kind = struct.unpack_from("<I4s", data, 12)
    if kind != b"JSON":
        raise ValueError("a GLB starts with its JSON chunk")
    document = json.loads(data[20:20 + length])
    offset = 20 + length
    binary = b""
    if offset < len(data):
        size, kind = struct.unpack_from("<I4s", data, offset)
        binary = bytes(data[offset + 8:offset + 8 + size])
    return document, binary


def _padded(data, fill):
    return data + fill * (-len(data) % 4)


def write_glb(document, binary):
    """GLB bytes: the JSON (padded with spaces) and the BIN chunk (padded with zeros)."""
    text = _padded(json.dumps(document, separators=(",", ":")).encode("utf-8"), b" ")
    binary = _padded(binary, b"\0")
    chunks = struct.pack("<I4s", len(text), b"JSON") + text
    if binary:
        chunks += struct.pack("<I4s", len(binary), b"BIN\0") + binary
    return struct.pack("<4sII", b"glTF", 2, 12 + len(chunks)) + chunks


def target_names(document):
    """{node index: its mesh's target names} for every node with morph targets."""
    names = {}
    for index, node in enumerate(document.get("nodes", [])):
        mesh = document["meshes"][node["mesh"]] if "mesh" in node else None
        if mesh and mesh["primitives"][0].get("targets"):
            names[index] = mesh.get("extras", {}).get("targetNames", [])
    return names


CLIPS = ("merged", "separate")


def with_weights_animation(document, binary, name, times, weights_by_node, clips=None):
    """A copy of the glTF with an animation `name` of LINEAR `weights` at `times` (s) for each
    node, weights_by_node = {node index: array [time, target]}. The document must have no
    animation, unless `clips` says what to do with its own (a skeleton's): "merged", the weights
    join its first animation, renamed `name`, so that one clip plays both; "separate", they
    become a second animation beside it."""
    document = copy.deepcopy(document)
    if clips not in (None, *CLIPS):
        raise ValueError(f"clips must be one of {', '.join(CLIPS)}, not {clips!r}")
    if document.get("animations") and clips is None:
        raise ValueError("the template has animations already; export it without")
    times = np.ascontiguousarray(times, dtype=np.float32)
    blob = bytearray(_padded(binary, b"\0"))
    views, accessors = document.setdefault("bufferViews", []), document.setdefault("accessors", [])

    def add(array, kind, bounds=False):
        data = np.ascontiguousarray(array, dtype=np.float32).tobytes()
        views.append({"buffer": 0, "byteOffset": len(blob), "byteLength": len(data)})
        blob.extend(_padded(data, b"\0"))
        accessor = {"bufferView": len(views) - 1, "componentType": FLOAT, "count": int(len(array)), "type": kind}
        if bounds:  # required for an animation's input
            accessor.update(min=[float(array.min())], max=[float(array.max())])
        accessors.append(accessor)
        return len(accessors) - 1

    animation = {"name": name, "channels": [], "samplers": []}
    moments = add(times, "SCALAR", bounds=True)
    for node, weights in sorted(weights_by_node.items()):
        weights = np.asarray(weights, dtype=np.float32)
        if weights.shape[0] != len(times):
            raise ValueError(f"node {node}: {weights.shape[0]} rows of weights for {len(times)} times")
        output = add(weights.reshape(-1), "SCALAR")
        animation["samplers"].append({"input": moments, "output": output, "interpolation": "LINEAR"})
        animation["channels"].append({"sampler": len(animation["samplers"]) - 1, "target": {"node": node, "path": "weights"}})
    existing = document.get("animations") or []
    if clips == "merged" and existing:
        first = existing[0]
        offset = len(first["samplers"])
        first["samplers"] += animation["samplers"]
        first["channels"] += [{"sampler": c["sampler"] + offset, "target": c["target"]} for c in animation["channels"]]
        first["name"] = name
    else:
        document["animations"] = [*existing, animation]
    if not document.get("buffers"):
        document["buffers"] = [{}]
    document["buffers"][0]["byteLength"] = len(blob)
    return document, bytes(blob)


def write_gltf_separate(document, binary, path):
    """Writes `path` (.gltf JSON) and its buffer beside it (same name, .bin); returns both paths."""
    import os

    bin_path = os.path.splitext(path)[0] + ".bin"
    document = copy.deepcopy(document)
    if document.get("buffers"):
        document["buffers"][0]["uri"] = os.path.basename(bin_path)
        document["buffers"][0]["byteLength"] = len(binary)
    with open(bin_path, "wb") as f:
        f.write(binary)
    with open(path, "w", encoding="utf-8") as f:
        json.dump(document, f, separators=(",", ":"))
    return path, bin_path

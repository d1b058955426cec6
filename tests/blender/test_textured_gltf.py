"""A textured, skinned .glb as a game team receives it: Blender's glTF exporter writes a mesh with
a shape key, two bones and two materials whose Base Colors are a packed PNG and a JPEG; the
Khronos validator passes it and three.js (tests/export/check_gltf.mjs, in node) loads it with its
textures at their sizes. A file whose image bytes are broken fails the check with an image error,
not a crash. Needs no add-on: only Blender and, for the check, node with the npm test tools."""
import json
import os
import struct
import zlib

import bpy
import numpy as np
import pytest

from glb import check_gltf as check

PNG_SIZE = (64, 32)  # width, height: not square, so a swapped pair shows
JPEG_SIZE = (16, 32)  # and the other way


def image_material(name, image):
    material = bpy.data.materials.new(name)
    if not material.use_nodes:
        material.use_nodes = True
    nodes, links = material.node_tree.nodes, material.node_tree.links
    bsdf = next((n for n in nodes if n.type == "BSDF_PRINCIPLED"), None)
    if bsdf is None:
        bsdf = nodes.new("ShaderNodeBsdfPrincipled")
        output = next((n for n in nodes if n.type == "OUTPUT_MATERIAL"), None) or nodes.new("ShaderNodeOutputMaterial")
        links.new(bsdf.outputs["BSDF"], output.inputs["Surface"])
    texture = nodes.new("ShaderNodeTexImage")
    texture.image = image
    links.new(texture.outputs["Color"], bsdf.inputs["Base Color"])
    return material


def noise_image(name, size, seed):
    width, height = size
    image = bpy.data.images.new(name, width, height, alpha=True)
    pixels = np.random.default_rng(seed).random((height, width, 4), dtype=np.float32)
    pixels[..., 3] = 1.0
    image.pixels.foreach_set(pixels.ravel())
    return image


@pytest.fixture(scope="module")
def textured(tmp_path_factory):
    """The exported .glb: a cube (smooth, UVs) with the shape key "up", animated, skinned to two
    bones, its faces alternating between a packed-PNG material and a JPEG one."""
    folder = tmp_path_factory.mktemp("textured")
    bpy.ops.wm.read_homefile(use_empty=True)
    scene = bpy.context.scene

    bpy.ops.mesh.primitive_cube_add(size=1.0)
    cube = bpy.context.active_object
    cube.name = "Box"
    bpy.ops.object.shade_smooth()
    cube.shape_key_add(name="Basis")
    up = cube.shape_key_add(name="up", from_mix=False)
    for point in up.data:
        point.co.z += 0.25
    up.value = 0.0
    up.keyframe_insert("value", frame=1)
    up.value = 1.0
    up.keyframe_insert("value", frame=12)

    png = noise_image("rovis_png", PNG_SIZE, 0)
    png.pack()
    jpeg = noise_image("rovis_jpeg", JPEG_SIZE, 1)
    jpeg.filepath_raw = str(folder / "rovis_jpeg.jpg")
    jpeg.file_format = "JPEG"
    jpeg.save()
    cube.data.materials.append(image_material("PngMaterial", png))
    cube.data.materials.append(image_material("JpegMaterial", jpeg))
    for polygon in cube.data.polygons:
        polygon.material_index = polygon.index % 2

    armature = bpy.data.objects.new("Rig", bpy.data.armatures.new("Rig"))
    scene.collection.objects.link(armature)
    bpy.context.view_layer.objects.active = armature
    bpy.ops.object.mode_set(mode="EDIT")
    root = armature.data.edit_bones.new("root")
    root.head, root.tail = (0, 0, -0.5), (0, 0, 0)
    tip = armature.data.edit_bones.new("tip")
    tip.head, tip.tail, tip.parent = (0, 0, 0), (0, 0, 0.5), root
    bpy.ops.object.mode_set(mode="OBJECT")
    lower, upper = cube.vertex_groups.new(name="root"), cube.vertex_groups.new(name="tip")
    for vertex in cube.data.vertices:
        (upper if vertex.co.z > 0 else lower).add([vertex.index], 1.0, "REPLACE")
    cube.modifiers.new("Rig", "ARMATURE").object = armature
    cube.parent = armature

    path = str(folder / "textured.glb")
    bpy.ops.export_scene.gltf(filepath=path, export_format="GLB", export_morph=True)
    return path


def read_glb(path):
    with open(path, "rb") as f:
        data = f.read()
    magic, version, length = struct.unpack_from("<4sII", data, 0)
    assert magic == b"glTF" and version == 2 and length == len(data)
    json_length, kind = struct.unpack_from("<I4s", data, 12)
    assert kind == b"JSON"
    document = json.loads(data[20:20 + json_length])
    bin_length, kind = struct.unpack_from("<I4s", data, 20 + json_length)
    assert kind == b"BIN\0"
    start = 28 + json_length
    return document, bytearray(data[start:start + bin_length])


def write_glb(path, document, binary):
    text = json.dumps(document, separators=(",", ":")).encode()
    text += b" " * (-len(text) % 4)
    binary = bytes(binary) + b"\0" * (-len(binary) % 4)
    with open(path, "wb") as f:
        f.write(struct.pack("<4sII", b"glTF", 2, 12 + 8 + len(text) + 8 + len(binary)))
        f.write(struct.pack("<I4s", len(text), b"JSON") + text)
        f.write(struct.pack("<I4s", len(binary), b"BIN\0") + binary)


def image_view(document, mime_type):
    """The index of the image of `mime_type` and its (start, end) in the BIN chunk."""
    index, image = next((i, im) for i, im in enumerate(document["images"]) if im["mimeType"] == mime_type)
    view = document["bufferViews"][image["bufferView"]]
    start = view.get("byteOffset", 0)
    return index, start, start + view["byteLength"]


def test_textured_glb_validates_and_loads_in_three_with_its_textures(textured):
    document, _ = read_glb(textured)
    assert sorted(im["mimeType"] for im in document["images"]) == ["image/jpeg", "image/png"]
    assert all("bufferView" in im for im in document["images"]), "the images are in the .glb"

    code, report = check(textured)
    assert code == 0 and report["errors"] == 0 and report["three"] == "loaded", report
    assert report["imageErrors"] == []
    images = {im["mimeType"]: (im["width"], im["height"]) for im in report["textures"]["images"]}
    assert images == {"image/png": PNG_SIZE, "image/jpeg": JPEG_SIZE}
    assert report["textures"]["loaded"] == 2
    materials = {m["name"]: m for m in report["materials"]}
    assert set(materials) == {"PngMaterial", "JpegMaterial"}
    assert all(m["baseColorMap"] and "map" in m["maps"] for m in materials.values())

    assert report["meshes"] and all(m["targets"] == 1 for m in report["meshes"]), report["meshes"]
    assert all(m["skinned"] and m["bones"] == 2 for m in report["meshes"]), report["meshes"]
    assert report["bones"] == 2
    assert any(a["tracks"] >= 1 for a in report["animations"]), report["animations"]


def png_chunk(image, kind):
    """(start, length) of the data of the first `kind` chunk of a PNG."""
    at = 8
    while image[at + 4:at + 8] != kind:
        at += 12 + struct.unpack_from(">I", image, at)[0]
    return at + 8, struct.unpack_from(">I", image, at)[0]


@pytest.mark.parametrize("mime_type, damage", [
    ("image/png", "garbage"),     # not an image at all
    ("image/png", "crc"),         # one byte of the pixel data changed: its chunk fails its CRC
    ("image/png", "deflate"),     # the pixel data garbage, with a right CRC: it does not inflate
    ("image/jpeg", "garbage"),
    ("image/jpeg", "truncated"),  # the headers kept, the rest zeros: no end of image
])
def test_a_broken_image_is_an_error_not_a_crash(textured, tmp_path, mime_type, damage):
    document, binary = read_glb(textured)
    index, start, end = image_view(document, mime_type)
    image = bytearray(binary[start:end])
    rng = np.random.default_rng(7)
    if damage == "garbage":
        image[:] = rng.integers(0, 256, len(image), dtype=np.uint8).tobytes()
    elif damage == "crc":
        at, length = png_chunk(image, b"IDAT")
        image[at + length // 2] ^= 0x5A
    elif damage == "deflate":
        at, length = png_chunk(image, b"IDAT")
        image[at:at + length] = rng.integers(0, 256, length, dtype=np.uint8).tobytes()
        image[at + length:at + length + 4] = struct.pack(">I", zlib.crc32(bytes(image[at - 4:at + length])))
    else:
        keep = bytes(image).index(b"\xff\xda") + 16  # into the first scan
        image[keep:] = bytes(len(image) - keep)
    assert len(image) == end - start
    binary[start:end] = image
    broken = str(tmp_path / "broken.glb")
    write_glb(broken, document, binary)

    code, report = check(broken)
    assert code == 1, report
    assert report["three"] == "loaded", "the model loads, without the broken texture"
    assert len(report["imageErrors"]) == 1 and report["imageErrors"][0].startswith(f"image {index} "), report
    why = {"garbage": "that are not a PNG, JPEG", "crc": "fails its CRC", "deflate": "does not inflate",
           "truncated": "no EOI marker"}[damage]
    assert why in report["imageErrors"][0], report["imageErrors"]
    assert [im for im in report["textures"]["images"] if "error" in im][0]["image"] == index
    assert report["textures"]["loaded"] == 1
    material = "PngMaterial" if mime_type == "image/png" else "JpegMaterial"
    assert {m["name"]: m["baseColorMap"] for m in report["materials"]} == {
        "PngMaterial": material != "PngMaterial", "JpegMaterial": material != "JpegMaterial"}
    if damage in ("crc", "deflate", "truncated"):
        # The header is intact, so this is the checker's catch, not the validator's.
        assert report["errors"] == 0, report["messages"]

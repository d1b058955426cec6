// Checks a .glb (or a .gltf) as a game engine would see it: the Khronos glTF-Validator's report,
// then three.js's GLTFLoader (in node, no browser) with its materials and textures. Prints one
// JSON line; exits 1 on any error (a validator error, three.js failing to load, a bad image).
//     node tests/export/check_gltf.mjs FILE.glb
//
// three.js decodes images with the browser (self.URL, Blob URLs, createImageBitmap or <img>),
// which node lacks. Nothing here pretends to be a browser: a GLTFLoader plugin replaces the
// parser's image loading, reads each image's bytes (a bufferView, a data: URI or a file next to
// the model) and checks them as far as an engine's decoder needs them. PNG: the signature, IHDR,
// every chunk's CRC, and the IDAT data inflates to the rows its width, height and pixel format
// need. JPEG: the marker segments from SOI to EOI, a frame header (SOF) of a process browsers
// decode, quantization tables, a scan. WebP and KTX2 (EXT_texture_webp, KHR_texture_basisu):
// their headers. The image becomes a three.js DataTexture of its size (its pixels are not
// decoded). An image that fails is an error in the summary, `imageErrors`, not a crash, and
// three.js drops it from its material as it would in a browser. Buffers and images in files
// next to a .gltf, or in data: URIs, are read from disk or decoded, for three.js and the validator.
import { constants as bufferConstants } from "node:buffer";
import { readFile } from "node:fs/promises";
import { dirname, resolve as resolvePath } from "node:path";
import * as zlib from "node:zlib";
import validator from "gltf-validator";
import { DataTexture } from "three";
import { GLTFLoader } from "three/examples/jsm/loaders/GLTFLoader.js";

const path = process.argv[2];
if (!path) {
  console.error("usage: node tests/export/check_gltf.mjs FILE.glb");
  process.exit(2);
}
const baseDir = dirname(resolvePath(path));
const bytes = new Uint8Array(await readFile(path));

class ImageError extends Error {}
const fail = (message) => {
  throw new ImageError(message);
};

// A file next to the model (a relative URI), as bytes.
async function localFile(uri) {
  if (/^[a-z][a-z0-9+.-]*:/i.test(uri)) fail(`an external URI (${uri.slice(0, 40)}), not read`);
  try {
    return new Uint8Array(await readFile(resolvePath(baseDir, decodeURIComponent(uri.split(/[?#]/)[0]))));
  } catch (error) {
    fail(`cannot read ${uri}: ${error.code ?? error.message}`);
  }
}

const report = await validator.validateBytes(bytes, { maxIssues: 100, externalResourceFunction: localFile });
const issues = report.issues;

// --- image formats -----------------------------------------------------------------------

const PNG_SIGNATURE = [0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a];
const KTX2_IDENTIFIER = [0xab, 0x4b, 0x54, 0x58, 0x20, 0x32, 0x30, 0xbb, 0x0d, 0x0a, 0x1a, 0x0a];
const startsWith = (b, prefix, at = 0) => b.length >= at + prefix.length && prefix.every((v, i) => b[at + i] === v);
const ascii = (b, at, n) => String.fromCharCode(...b.subarray(at, at + n));
const hex = (b, n = 8) => [...b.subarray(0, n)].map((v) => v.toString(16).padStart(2, "0")).join(" ");

function sniff(b) {
  if (startsWith(b, PNG_SIGNATURE)) return "image/png";
  if (b.length >= 3 && b[0] === 0xff && b[1] === 0xd8 && b[2] === 0xff) return "image/jpeg";
  if (b.length >= 12 && ascii(b, 0, 4) === "RIFF" && ascii(b, 8, 4) === "WEBP") return "image/webp";
  if (startsWith(b, KTX2_IDENTIFIER)) return "image/ktx2";
  return null;
}

const CRC_TABLE = Array.from({ length: 256 }, (_, n) => {
  let c = n;
  for (let k = 0; k < 8; k++) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1;
  return c >>> 0;
});
const crc32 = zlib.crc32 ?? ((b) => {  // zlib.crc32 from node 20.15 and 22.2
  let c = 0xffffffff;
  for (let i = 0; i < b.length; i++) c = CRC_TABLE[(c ^ b[i]) & 0xff] ^ (c >>> 8);
  return (c ^ 0xffffffff) >>> 0;
});

const PNG_CHANNELS = { 0: 1, 2: 3, 3: 1, 4: 2, 6: 4 };
const PNG_DEPTHS = { 0: [1, 2, 4, 8, 16], 2: [8, 16], 3: [1, 2, 4, 8], 4: [8, 16], 6: [8, 16] };
const MAX_LENGTH = bufferConstants.MAX_LENGTH - 1;
const ADAM7 = [[0, 0, 8, 8], [4, 0, 8, 8], [0, 4, 4, 8], [2, 0, 4, 4], [0, 2, 2, 4], [1, 0, 2, 2], [0, 1, 1, 2]];

function readPng(b) {
  const view = new DataView(b.buffer, b.byteOffset, b.byteLength);
  let header = null;
  let palette = false;
  let ended = false;
  const idat = [];
  let idatClosed = false;
  let pos = 8;
  while (!ended) {
    if (pos + 12 > b.length) fail(`truncated: the chunk at byte ${pos} runs past the end (no IEND)`);
    const length = view.getUint32(pos);
    const type = ascii(b, pos + 4, 4);
    if (!/^[A-Za-z]{4}$/.test(type)) fail(`a chunk at byte ${pos} has no valid type (${hex(b.subarray(pos + 4), 4)})`);
    if (length > 0x7fffffff || pos + 12 + length > b.length) fail(`truncated: the ${type} chunk at byte ${pos} runs past the end`);
    if (crc32(b.subarray(pos + 4, pos + 8 + length)) !== view.getUint32(pos + 8 + length)) {
      fail(`the ${type} chunk at byte ${pos} fails its CRC`);
    }
    const data = b.subarray(pos + 8, pos + 8 + length);
    if (header === null && type !== "IHDR") fail(`the first chunk is ${type}, not IHDR`);
    if (idat.length && type !== "IDAT") idatClosed = true;
    if (type === "IHDR") {
      if (header !== null) fail("a second IHDR chunk");
      if (length !== 13) fail(`IHDR is ${length} bytes, not 13`);
      const dv = new DataView(data.buffer, data.byteOffset, 13);
      header = {
        width: dv.getUint32(0), height: dv.getUint32(4), depth: data[8], colorType: data[9],
        compression: data[10], filter: data[11], interlace: data[12],
      };
      const { width, height, depth, colorType } = header;
      if (width === 0 || height === 0 || width > 0x7fffffff || height > 0x7fffffff) fail(`bad size ${width}x${height}`);
      if (!(colorType in PNG_DEPTHS)) fail(`bad colour type ${colorType}`);
      if (!PNG_DEPTHS[colorType].includes(depth)) fail(`bit depth ${depth} is not allowed with colour type ${colorType}`);
      if (header.compression !== 0 || header.filter !== 0 || header.interlace > 1) fail("bad compression, filter or interlace method");
    } else if (type === "PLTE") {
      if (length === 0 || length % 3 !== 0 || length / 3 > 256) fail(`PLTE is ${length} bytes`);
      palette = true;
    } else if (type === "IDAT") {
      if (idatClosed) fail("the IDAT chunks are not consecutive");
      idat.push(data);
    } else if (type === "IEND") {
      ended = true;
    } else if (type.charCodeAt(0) < 0x61) {
      fail(`unknown critical chunk ${type}`);
    }
    pos += 12 + length;
  }
  const { width, height, depth, colorType, interlace } = header;
  if (colorType === 3 && !palette) fail("a palette image without PLTE");
  if (!idat.length) fail("no IDAT chunk");
  const bpp = PNG_CHANNELS[colorType] * depth;
  const pass = (x0, y0, dx, dy) => [width > x0 ? Math.ceil((width - x0) / dx) : 0, height > y0 ? Math.ceil((height - y0) / dy) : 0];
  const passes = (interlace ? ADAM7.map((p) => pass(...p)) : [[width, height]]).filter(([w, h]) => w && h);
  const expected = passes.reduce((sum, [w, h]) => sum + h * (1 + Math.ceil((w * bpp) / 8)), 0);
  if (expected > MAX_LENGTH) fail(`${width}x${height} needs ${expected} bytes of image data, too many to check here`);
  const limit = Math.min(MAX_LENGTH, Math.max(4 * expected, 1 << 20));
  let raw;
  try {
    raw = zlib.inflateSync(Buffer.concat(idat), { maxOutputLength: limit });
  } catch (error) {
    if (error.code === "ERR_BUFFER_TOO_LARGE") fail(`the image data inflates to over ${limit} bytes; ${width}x${height} needs ${expected}`);
    fail(`the image data does not inflate (${error.message})`);
  }
  if (raw.length < expected) fail(`the image data inflates to ${raw.length} bytes; ${width}x${height} needs ${expected}`);
  // libpng and browsers ignore data past the last row: a warning, not an error.
  const warning = raw.length > expected ? `${raw.length - expected} bytes of image data past the last row` : undefined;
  let row = 0;
  for (const [w, h] of passes) {
    const stride = 1 + Math.ceil((w * bpp) / 8);
    for (let y = 0; y < h; y++, row += stride) if (raw[row] > 4) fail(`bad filter type ${raw[row]} at byte ${row} of the image data`);
  }
  return { width, height, warning };
}

const SOF_NAMES = {
  0xc0: "baseline", 0xc1: "extended sequential", 0xc2: "progressive", 0xc3: "lossless", 0xc5: "differential sequential",
  0xc6: "differential progressive", 0xc7: "differential lossless", 0xc9: "arithmetic sequential",
  0xca: "arithmetic progressive", 0xcb: "arithmetic lossless", 0xcd: "arithmetic differential sequential",
  0xce: "arithmetic differential progressive", 0xcf: "arithmetic differential lossless",
};

function readJpeg(b) {
  if (!(b[0] === 0xff && b[1] === 0xd8)) fail("no SOI marker");
  let frame = null;
  let scans = 0;
  let quantization = false;
  let pos = 2;
  for (;;) {
    if (pos >= b.length) fail("truncated: no EOI marker");
    if (b[pos] !== 0xff) fail(`expected a marker at byte ${pos}, found 0x${b[pos].toString(16)}`);
    while (b[pos] === 0xff) pos++;
    if (pos >= b.length) fail("truncated: no EOI marker");
    const marker = b[pos++];
    const name = `0xFF${marker.toString(16).toUpperCase()}`;
    if (marker === 0xd9) break;
    if (marker === 0x00 || marker === 0xd8) fail(`an unexpected ${name} at byte ${pos - 2}`);
    if (marker === 0x01 || (marker >= 0xd0 && marker <= 0xd7)) continue;
    if (pos + 2 > b.length) fail(`truncated in the ${name} segment at byte ${pos - 2}`);
    const length = (b[pos] << 8) | b[pos + 1];
    if (length < 2 || pos + length > b.length) fail(`truncated: the ${name} segment at byte ${pos - 2} runs past the end`);
    const seg = b.subarray(pos + 2, pos + length);
    pos += length;
    if (marker in SOF_NAMES) {
      if (frame) fail("a second frame header (SOF)");
      if (seg.length < 6) fail("a short frame header (SOF)");
      frame = { precision: seg[0], height: (seg[1] << 8) | seg[2], width: (seg[3] << 8) | seg[4], components: seg[5] };
      if (marker > 0xc2) fail(`a ${SOF_NAMES[marker]} JPEG (${name}), which browsers and engines do not decode`);
      if (frame.precision !== 8) fail(`${frame.precision}-bit samples; browsers and engines decode 8-bit JPEGs`);
      if (frame.width === 0 || frame.height === 0) fail(`bad size ${frame.width}x${frame.height}`);
      if (![1, 3, 4].includes(frame.components)) fail(`${frame.components} components`);
      if (seg.length !== 6 + 3 * frame.components) fail("the frame header's length does not match its components");
      for (let c = 0; c < frame.components; c++) {
        const h = seg[7 + 3 * c] >> 4;
        const v = seg[7 + 3 * c] & 15;
        if (h < 1 || h > 4 || v < 1 || v > 4) fail(`component ${c} has sampling factors ${h}x${v}`);
      }
    } else if (marker === 0xdb) {
      quantization = true;
    } else if (marker === 0xda) {
      if (!frame) fail("a scan (SOS) before the frame header (SOF)");
      if (!quantization) fail("a scan (SOS) before any quantization table (DQT)");
      if (seg.length < 1 || seg.length !== 1 + 2 * seg[0] + 3) fail("a bad scan header (SOS)");
      scans++;
      // The entropy-coded data runs to the next marker that is not a stuffed 0xFF00 or a restart.
      while (pos < b.length) {
        if (b[pos] === 0xff && pos + 1 < b.length && b[pos + 1] !== 0x00 && b[pos + 1] !== 0xff && (b[pos + 1] < 0xd0 || b[pos + 1] > 0xd7)) break;
        pos++;
      }
    } else if (marker < 0xc0) {
      fail(`a reserved marker ${name} at byte ${pos - length - 2}`);
    }
  }
  if (!frame) fail("no frame header (SOF)");
  if (!scans) fail("no scan (SOS)");
  return { width: frame.width, height: frame.height };
}

function readWebp(b) {
  const view = new DataView(b.buffer, b.byteOffset, b.byteLength);
  if (b.length < 30) fail("truncated header");
  if (8 + view.getUint32(4, true) > b.length) fail("truncated: the RIFF size runs past the end");
  const chunk = ascii(b, 12, 4);
  if (chunk === "VP8 ") {
    if (b[20] & 1 || !startsWith(b, [0x9d, 0x01, 0x2a], 23)) fail("a VP8 chunk without a key frame");
    return { width: view.getUint16(26, true) & 0x3fff, height: view.getUint16(28, true) & 0x3fff };
  }
  if (chunk === "VP8L") {
    if (b[20] !== 0x2f) fail("a VP8L chunk without its signature");
    const bits = view.getUint32(21, true);
    return { width: (bits & 0x3fff) + 1, height: ((bits >>> 14) & 0x3fff) + 1 };
  }
  const u24 = (at) => b[at] | (b[at + 1] << 8) | (b[at + 2] << 16);
  if (chunk === "VP8X") return { width: 1 + u24(24), height: 1 + u24(27) };
  fail(`an unknown first WebP chunk "${chunk}"`);
}

function readKtx2(b) {
  if (b.length < 80) fail("truncated header");
  const view = new DataView(b.buffer, b.byteOffset, b.byteLength);
  const width = view.getUint32(20, true);
  const height = view.getUint32(24, true);
  if (width === 0) fail("width 0");
  return { width, height: Math.max(height, 1) };
}

const READERS = { "image/png": readPng, "image/jpeg": readJpeg, "image/webp": readWebp, "image/ktx2": readKtx2 };

// --- the images of the file ----------------------------------------------------------------

const URI_MIME = [[/\.png$/i, "image/png"], [/\.jpe?g$/i, "image/jpeg"], [/\.webp$/i, "image/webp"], [/\.ktx2$/i, "image/ktx2"]];

function dataUri(uri) {
  const match = /^data:([^,]*?)(;base64)?,(.*)$/s.exec(uri);
  if (!match) fail("a malformed data: URI");
  let body;
  if (match[2]) {
    const text = match[3].replace(/\s+/g, "");
    if (!/^[A-Za-z0-9+/]*={0,2}$/.test(text)) fail("a data: URI that is not valid base64");
    body = Buffer.from(text, "base64");
  } else {
    body = Buffer.from(decodeURIComponent(match[3]), "latin1");
  }
  return { bytes: new Uint8Array(body.buffer, body.byteOffset, body.byteLength), mimeType: match[1].split(";")[0] || undefined };
}

async function imageBytes(parser, def) {
  if (def.bufferView !== undefined) return new Uint8Array(await parser.getDependency("bufferView", def.bufferView));
  if (typeof def.uri !== "string") fail("neither a bufferView nor a uri");
  if (def.uri.startsWith("data:")) return dataUri(def.uri).bytes;
  return localFile(def.uri);
}

const uriMimeType = (uri) => (uri.startsWith("data:") ? /^data:([^,;]*)/.exec(uri)[1] || undefined
  : URI_MIME.find(([re]) => re.test(uri.split(/[?#]/)[0]))?.[1]);

// What the image is: { image, name, mimeType, width, height } or { image, name, mimeType, error }.
async function inspectImage(parser, index) {
  const def = parser.json.images?.[index] ?? {};
  const record = { image: index, name: def.name ?? "", mimeType: def.mimeType };
  try {
    if (typeof def.uri === "string") record.mimeType ??= uriMimeType(def.uri);
    const bytes = await imageBytes(parser, def);
    const found = sniff(bytes);
    if (found === null) fail(`${bytes.length} bytes that are not a PNG, JPEG, WebP or KTX2 image (they begin ${hex(bytes)})`);
    if (record.mimeType && record.mimeType !== found) fail(`declared ${record.mimeType}, but the bytes are ${found}`);
    record.mimeType = found;
    Object.assign(record, READERS[found](bytes));
  } catch (error) {
    record.error = error instanceof ImageError ? error.message : `could not be read (${error})`;
  }
  return record;
}

// The GLTFLoader plugin: the parser's image and buffer loading, in node.
function nodeResources(records) {
  return (parser) => {
    parser.loadImageSource = function (sourceIndex) {
      if (this.sourceCache[sourceIndex] !== undefined) return this.sourceCache[sourceIndex].then((texture) => texture.clone());
      const def = this.json.images[sourceIndex];
      const promise = inspectImage(this, sourceIndex).then((record) => {
        records[sourceIndex] = record;
        if (record.error) throw new Error(`image ${sourceIndex}: ${record.error}`);
        const texture = new DataTexture(null, record.width, record.height);
        if (def.extras && typeof def.extras === "object") Object.assign(texture.userData, def.extras);
        texture.userData.mimeType = record.mimeType;
        return texture;
      });
      this.sourceCache[sourceIndex] = promise;
      return promise;
    };
    const loadBuffer = parser.loadBuffer;
    parser.loadBuffer = function (bufferIndex) {
      const uri = this.json.buffers[bufferIndex].uri;
      if (typeof uri !== "string") return loadBuffer.call(this, bufferIndex);
      return (async () => {
        try {
          const b = uri.startsWith("data:") ? dataUri(uri).bytes : await localFile(uri);
          return b.buffer.slice(b.byteOffset, b.byteOffset + b.byteLength);
        } catch (error) {
          throw new Error(`buffer ${bufferIndex}: ${error.message}`);
        }
      })();
    };
    return { name: "rovis_node_resources" };
  };
}

// --- three.js ------------------------------------------------------------------------------

const records = [];
const loader = new GLTFLoader().register(nodeResources(records));
const buffer = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
// A loader callback that throws (three.js reaching for a browser API) fails the load, not the run.
const gltf = await new Promise((resolve, reject) => {
  process.once("uncaughtException", reject).once("unhandledRejection", reject);
  loader.parse(buffer, "", resolve, reject);
}).catch((error) => ({ error: String(error) }));
process.removeAllListeners("uncaughtException").removeAllListeners("unhandledRejection");
const imageError = (r) => `image ${r.image} "${r.name}" (${r.mimeType ?? "no type"}): ${r.error}`;

const summary = {
  errors: issues.numErrors,
  warnings: issues.numWarnings,
  messages: issues.messages.filter((m) => m.severity === 0).map((m) => `${m.code} ${m.pointer ?? ""}: ${m.message}`),
  three: gltf.error ?? "loaded",
};
const imageErrors = [];
if (!gltf.error) {
  const parser = gltf.parser;
  const json = parser.json;
  // Every texture and image, also those no material uses (or only an extension's fallback does).
  const textures = await (async () => parser.getDependencies("texture"))().catch(() => []);
  for (let i = 0; i < (json.images ?? []).length; i++) {
    records[i] ??= await inspectImage(parser, i);
  }
  for (const record of records) if (record.error) imageErrors.push(imageError(record));
  textures.forEach((texture, i) => {
    const def = json.textures[i];
    const sources = [def.source, ...Object.values(def.extensions ?? {}).map((e) => e?.source)];
    if (!texture && !sources.some((source) => records[source]?.error)) imageErrors.push(`texture ${i}: three.js did not load it`);
  });

  const meshes = [];
  let bones = 0;
  gltf.scene.traverse((o) => {
    if (o.isBone) bones++;
    if (o.isMesh) {
      meshes.push({
        name: o.name,
        targets: Object.keys(o.morphTargetDictionary ?? {}).length,
        skinned: o.isSkinnedMesh === true,
        bones: o.isSkinnedMesh ? o.skeleton.bones.length : 0,
      });
    }
  });
  summary.meshes = meshes;
  summary.bones = bones;
  const materials = await parser.getDependencies("material");
  summary.materials = materials.map((m) => ({
    name: m.name,
    baseColorMap: Boolean(m.map?.isTexture),
    maps: Object.keys(m).filter((key) => m[key]?.isTexture),
  }));
  summary.textures = {
    loaded: textures.filter(Boolean).length,
    images: records.map(({ image, name, mimeType, width, height, warning, error }) =>
      (error ? { image, name, mimeType, error } : { image, name, mimeType, width, height, ...(warning && { warning }) })),
  };
  summary.animations = gltf.animations.map((clip) => ({
    name: clip.name,
    duration: clip.duration,
    tracks: clip.tracks.filter((t) => t.name.endsWith(".morphTargetInfluences")).length,
  }));
} else {
  for (const record of records) if (record?.error) imageErrors.push(imageError(record));
}
summary.imageErrors = imageErrors;
console.log(JSON.stringify(summary));
process.exit(summary.errors === 0 && !gltf.error && imageErrors.length === 0 ? 0 : 1);

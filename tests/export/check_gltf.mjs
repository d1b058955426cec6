// Checks a .glb as a game engine would see it: the Khronos glTF-Validator's report, then
// three.js's GLTFLoader (in node, no browser). Prints one JSON line; exits 1 on any error.
//     node tests/export/check_gltf.mjs FILE.glb
import { readFile } from "node:fs/promises";
import validator from "gltf-validator";
import { GLTFLoader } from "three/examples/jsm/loaders/GLTFLoader.js";

const path = process.argv[2];
if (!path) {
  console.error("usage: node tests/export/check_gltf.mjs FILE.glb");
  process.exit(2);
}
const bytes = new Uint8Array(await readFile(path));
const report = await validator.validateBytes(bytes, { maxIssues: 100 });
const issues = report.issues;

const buffer = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
const gltf = await new Promise((resolve, reject) => new GLTFLoader().parse(buffer, "", resolve, reject))
  .catch((error) => ({ error: String(error) }));

const summary = {
  errors: issues.numErrors,
  warnings: issues.numWarnings,
  messages: issues.messages.filter((m) => m.severity === 0).map((m) => `${m.code} ${m.pointer ?? ""}: ${m.message}`),
  three: gltf.error ?? "loaded",
};
if (!gltf.error) {
  const meshes = [];
  gltf.scene.traverse((o) => {
    if (o.isMesh) meshes.push({ name: o.name, targets: Object.keys(o.morphTargetDictionary ?? {}).length });
  });
  summary.meshes = meshes;
  summary.animations = gltf.animations.map((clip) => ({
    name: clip.name,
    duration: clip.duration,
    tracks: clip.tracks.filter((t) => t.name.endsWith(".morphTargetInfluences")).length,
  }));
}
console.log(JSON.stringify(summary));
process.exit(summary.errors === 0 && !gltf.error ? 0 : 1);

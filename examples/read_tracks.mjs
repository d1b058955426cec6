#!/usr/bin/env node
// Read `rovis tracks` JSON in plain JavaScript (node, no packages), as a web or engine importer
// would:
//
//     build/bin/rovis tracks --keys "Bună ziua!" > speech.json
//     node examples/read_tracks.mjs speech.json 0.25 0.5
//
// prints the clip's duration, then for each time (seconds; default the middle of the clip) the
// strongest visemes and their weights, from `samples` (straight lines between frames) or `--keys`
// (cubic Bezier segments between keys). The same as examples/read_tracks.py; schema in
// docs/tracks.md.
import { readFileSync } from "node:fs";
import { pathToFileURL } from "node:url";

const FORMAT = "rovis.tracks";
const VERSION = 1; // the version this reader was written for; another one may mean other things

class FormatError extends Error {}

export function checkFormat(doc) {
  if (doc === null || typeof doc !== "object" || doc.format !== FORMAT)
    throw new FormatError(`not a ${FORMAT} document (no "format": "${FORMAT}")`);
  if (doc.version !== VERSION)
    throw new FormatError(`${FORMAT} version ${doc.version} is unknown to this reader, ` +
                          `which reads version ${VERSION}: use a reader for that version`);
}

function bezier(p0, p1, p2, p3, u) {
  const v = 1.0 - u;
  return v * v * v * p0 + 3.0 * v * v * u * p1 + 3.0 * v * u * u * p2 + u * u * u * p3;
}

function segmentAt(k0, k1, t) {
  // Time is itself a cubic in the curve's parameter u; RoVis keeps each handle between its two
  // keys, so time rises with u and bisection finds the u where it equals t.
  const [x0, x1, x2, x3] = [k0.time, k0.right[0], k1.left[0], k1.time];
  let lo = 0.0, hi = 1.0;
  for (let i = 0; i < 60; ++i) {
    const mid = 0.5 * (lo + hi);
    if (bezier(x0, x1, x2, x3, mid) < t) lo = mid;
    else hi = mid;
  }
  return bezier(k0.value, k0.right[1], k1.left[1], k1.value, 0.5 * (lo + hi));
}

function keysAt(keys, t) {
  // Constant before the first key and after the last; a channel without keys never moves.
  if (keys.length === 0) return 0.0;
  if (t <= keys[0].time) return keys[0].value;
  if (t >= keys[keys.length - 1].time) return keys[keys.length - 1].value;
  let k = 0;
  while (keys[k + 1].time <= t) ++k;
  return segmentAt(keys[k], keys[k + 1], t);
}

function samplesAt(samples, fps, t) {
  if (samples.length === 1) return samples[0];
  const x = Math.min(Math.max(t * fps, 0.0), samples.length - 1.0);
  const i = Math.min(Math.trunc(x), samples.length - 2);
  return samples[i] + (x - i) * (samples[i + 1] - samples[i]);
}

export function weightAt(channel, fps, t) {
  return "keys" in channel ? keysAt(channel.keys, t) : samplesAt(channel.samples, fps, t);
}

export function strongestVisemes(doc, t, top) {
  const weights = doc.channels.filter((c) => c.group === "viseme").map((c) => [c.name, weightAt(c, doc.fps, t)]);
  return weights.sort((a, b) => b[1] - a[1]).slice(0, top); // stable: ties keep the file's order
}

function usage(message) {
  process.stderr.write(`read_tracks.mjs: ${message}\nusage: node read_tracks.mjs [--top N] FILE [TIME ...]\n`);
  process.exit(2);
}

function main(argv) {
  let top = 3;
  const positional = [];
  for (let i = 0; i < argv.length; ++i) {
    if (argv[i] === "--top") {
      top = Number.parseInt(argv[++i], 10);
      if (!Number.isInteger(top)) usage("--top needs a whole number");
    } else positional.push(argv[i]);
  }
  if (positional.length === 0) usage("the JSON of `rovis tracks` is missing");
  const [file, ...rest] = positional;
  const times = rest.map(Number);
  if (times.some(Number.isNaN)) usage("times are seconds");
  let doc;
  try {
    doc = JSON.parse(readFileSync(file === "-" ? 0 : file, "utf8"));
    checkFormat(doc);
  } catch (error) {
    if (!(error instanceof FormatError || error instanceof SyntaxError || error.code)) throw error;
    process.stderr.write(`read_tracks.mjs: ${file}: ${error.message}\n`);
    return 1;
  }
  const form = doc.channels.some((c) => "keys" in c) ? "keys" : "samples";
  console.log(`duration: ${doc.duration.toFixed(3)} s (${FORMAT} ${doc.version}, ${form}, ${doc.fps} fps)`);
  for (const t of times.length ? times : [doc.duration / 2]) {
    const weights = strongestVisemes(doc, t, top).map(([name, w]) => `${name} ${w.toFixed(4)}`).join(", ");
    console.log(`at ${t.toFixed(3)} s: ${weights}`);
  }
  return 0;
}

// Run as a program; imported, it only lends its functions.
if (process.argv[1] && import.meta.url === pathToFileURL(process.argv[1]).href) process.exitCode = main(process.argv.slice(2));

"""Mapping presets (presets/*.json): which of a rig's shape keys each RoVis channel drives, and
with what weight. bpy-free: objects are given as {object name: its shape-key names}."""
import json
import os
from dataclasses import dataclass, field

PRESET_DIR = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "presets")


class MappingError(ValueError):
    """The rig lacks shape keys that the mapping needs; the message lists them."""


@dataclass(frozen=True)
class Preset:
    id: str
    name: str
    detect: tuple
    channels: dict  # channel -> {shape key: weight}
    identity: bool = False


@dataclass
class Mapping:
    """For each channel, the (object, shape key, weight) it drives; and what was skipped."""
    preset: str
    targets: dict = field(default_factory=dict)  # channel -> [(object, key, weight)]
    skipped: list = field(default_factory=list)  # "object: key" the rig lacks (on_missing="skip")

    def target_keys(self):
        """{(object, key): [(channel, weight)]}: what each shape key is the sum of."""
        out = {}
        for channel, targets in self.targets.items():
            for obj, key, weight in targets:
                out.setdefault((obj, key), []).append((channel, weight))
        return out


def load_presets(folder=PRESET_DIR):
    presets = {}
    for file in sorted(os.listdir(folder)):
        if not file.endswith(".json"):
            continue
        with open(os.path.join(folder, file), encoding="utf-8") as stream:
            data = json.load(stream)
        preset_id = file[:-len(".json")]
        presets[preset_id] = Preset(preset_id, data["name"], tuple(data["detect"]), data["channels"], data.get("identity", False))
    return presets


def custom_preset(rows):
    """A preset from the panel's mapping table: rows of (channel, shape key, weight)."""
    channels = {}
    for channel, key, weight in rows:
        if not channel or not key:
            raise MappingError("every row of the mapping table needs a channel and a shape key")
        if not 0.0 < weight <= 1.0:
            raise MappingError(f"the weight of {channel} -> {key} must be in (0, 1], not {weight}")
        channels.setdefault(channel, {})[key] = weight
    return Preset("custom", "Custom table", (), channels)


def preset_rows(preset, channels, keys_by_object):
    """The rows a preset gives for these channels and objects, to fill the table for editing."""
    if preset.identity:
        names = set().union(*keys_by_object.values()) if keys_by_object else set()
        return [(c, c, 1.0) for c in channels if c in names]
    return [(c, key, float(w)) for c in channels for key, w in preset.channels.get(c, {}).items()]


def detect_preset(keys_by_object, presets):
    """The preset whose detecting names the objects carry most of; None if none matches."""
    names = set().union(*keys_by_object.values()) if keys_by_object else set()
    scores = {pid: sum(name in names for name in p.detect) for pid, p in presets.items()}
    best = max(scores, key=lambda pid: (scores[pid], pid == "bundled_head"), default=None)
    return best if best is not None and scores[best] >= 2 else None


def resolve(preset, channels, keys_by_object, on_missing="error"):
    """The mapping of `channels` (the engine's) onto the objects' keys. A viseme's key that the
    preset names but no object has raises MappingError listing every such key, or with
    on_missing="skip" is left out and listed in `skipped`. Tongue, emotion, blink and cue
    channels map wherever the rig has their keys; a channel the preset does not map stays
    unmapped."""
    if on_missing not in ("error", "skip"):
        raise ValueError(f"on_missing must be 'error' or 'skip', not {on_missing!r}")
    mapping = Mapping(preset.id)
    missing = []
    for channel in channels:
        if preset.identity:
            hits = [(obj, channel, 1.0) for obj, keys in keys_by_object.items() if channel in keys]
            if hits:
                mapping.targets[channel] = hits
            continue
        wanted = preset.channels.get(channel, {})
        hits = []
        for key, weight in wanted.items():
            owners = [obj for obj, keys in keys_by_object.items() if key in keys]
            if not owners and channel.startswith("viseme."):  # the rest map wherever the rig has them
                missing.append(key)
            hits += [(obj, key, float(weight)) for obj in owners]
        if hits:
            mapping.targets[channel] = hits
    missing = sorted(set(missing))
    if missing and on_missing == "error":
        raise MappingError(f"the rig has no shape keys {', '.join(missing)} that preset '{preset.name}' maps to; "
                           f"add them, pick another preset, or skip missing keys")
    mapping.skipped = missing
    return mapping

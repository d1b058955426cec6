"""The key plan: every F-curve RoVis will write, worked out before Blender is touched, so that a
bad text or a bad setting leaves the scene as it was. bpy-free."""
import math
from dataclasses import dataclass

import numpy as np

DENSITIES = ("bezier", "frames")


@dataclass
class CurvePlan:
    object: str       # object name
    key: str          # shape key name
    frames: np.ndarray  # (n,) frame numbers
    values: np.ndarray  # (n,)
    left: np.ndarray    # (n, 2) left handles (frame, value); for LINEAR keys equal to the key
    right: np.ndarray   # (n, 2)
    interpolation: str  # "BEZIER" or "LINEAR"


@dataclass
class Settings:
    fps: float
    frame_start: float = 1.0
    density: str = "bezier"   # sparse editable Bezier keys, or a key on every frame
    tolerance: float = 0.01   # for "bezier": how far the keys may stray from the curve

    def check(self):
        if not self.fps > 0:
            raise ValueError(f"fps must be positive, not {self.fps}")
        if self.density not in DENSITIES:
            raise ValueError(f"key density must be one of {', '.join(DENSITIES)}, not {self.density!r}")
        if not self.tolerance > 0:
            raise ValueError(f"the key tolerance must be positive, not {self.tolerance}")


def frame_count(duration, fps):
    return int(math.floor(duration * fps + 1e-9)) + 1


def plan_curves(tracks, mapping, settings):
    """One CurvePlan per mapped shape key. A key driven by one channel takes that channel's
    Bezier keys scaled by the weight (exact: the sum is linear); a key that mixes channels, or
    any key at density "frames", gets a LINEAR key on every frame of the mix, clamped to [0, 1]."""
    settings.check()
    fps, start = settings.fps, settings.frame_start
    channels = list(tracks.channels)
    beziers = tracks.keys(settings.tolerance) if settings.density == "bezier" else {}
    samples = None
    plans = []
    for (obj, key), sources in sorted(mapping.target_keys().items()):
        if settings.density == "bezier" and len(sources) == 1:
            channel, weight = sources[0]
            rows = beziers.get(channel)
            if rows is None:  # the channel never moves: one key at rest
                rows = np.zeros((1, 6))
            frames = start + rows[:, 0] * fps
            plans.append(CurvePlan(obj, key, frames, weight * rows[:, 1],
                                   np.column_stack([start + rows[:, 2] * fps, weight * rows[:, 3]]),
                                   np.column_stack([start + rows[:, 4] * fps, weight * rows[:, 5]]), "BEZIER"))
            continue
        if samples is None:
            samples = tracks.sample(fps)
        mix = np.zeros(samples.shape[0], dtype=np.float64)
        for channel, weight in sources:
            mix += weight * samples[:, channels.index(channel)]
        np.clip(mix, 0.0, 1.0, out=mix)
        frames = start + np.arange(len(mix), dtype=np.float64)
        points = np.column_stack([frames, mix])
        plans.append(CurvePlan(obj, key, frames, mix, points.copy(), points.copy(), "LINEAR"))
    return plans


def summary(tracks, mapping, plans, settings):
    """What Generate reports: the API's return value and the operator's message."""
    return {
        "channels": len(mapping.targets),
        "keys": int(sum(len(p.frames) for p in plans)),
        "curves": len(plans),
        "duration": float(tracks.duration),
        "frame_start": settings.frame_start,
        "frame_end": settings.frame_start + frame_count(tracks.duration, settings.fps) - 1,
        "preset": mapping.preset,
        "skipped": list(mapping.skipped),
        "diagnostics": [f"{d.line}:{d.column} {d.message}" for d in tracks.diagnostics],
    }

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


# Mixed keys are fitted to the mix sampled this fast (then within the tolerance of that polyline).
MIX_RATE = 240.0


def plan_curves(tracks, mapping, settings, fit_samples=None):
    """One CurvePlan per mapped shape key. A key driven by one channel takes that channel's
    Bezier keys scaled by the weight (exact: the sum is linear). A key that mixes channels is
    the mix clamped to [0, 1]: fitted with Bezier keys by `fit_samples` (the core's), or, at
    density "frames", a LINEAR key on every frame."""
    settings.check()
    fps, start = settings.fps, settings.frame_start
    channels = list(tracks.channels)
    beziers = tracks.keys(settings.tolerance) if settings.density == "bezier" else {}
    cache = {}

    def mix(sources, rate):
        if rate not in cache:
            cache[rate] = tracks.sample(rate)
        samples = cache[rate]
        out = np.zeros(samples.shape[0], dtype=np.float64)
        for channel, weight in sources:
            out += weight * samples[:, channels.index(channel)]
        return np.clip(out, 0.0, 1.0, out=out)

    def bezier_plan(obj, key, rows, weight=1.0):
        return CurvePlan(obj, key, start + rows[:, 0] * fps, weight * rows[:, 1],
                         np.column_stack([start + rows[:, 2] * fps, weight * rows[:, 3]]),
                         np.column_stack([start + rows[:, 4] * fps, weight * rows[:, 5]]), "BEZIER")

    plans = []
    for (obj, key), sources in sorted(mapping.target_keys().items()):
        if settings.density == "bezier" and len(sources) == 1:
            channel, weight = sources[0]
            rows = beziers.get(channel)
            plans.append(bezier_plan(obj, key, np.zeros((1, 6)) if rows is None else rows, weight))
        elif settings.density == "bezier" and fit_samples is not None:
            plans.append(bezier_plan(obj, key, fit_samples(mix(sources, MIX_RATE).astype(np.float32), MIX_RATE, settings.tolerance)))
        else:
            values = mix(sources, fps)
            frames = start + np.arange(len(values), dtype=np.float64)
            points = np.column_stack([frames, values])
            plans.append(CurvePlan(obj, key, frames, values, points.copy(), points.copy(), "LINEAR"))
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

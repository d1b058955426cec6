"""Times baking circular interpolation (rovis.CircularKeys.bake) for 50k vertices x 1,440
frames beside a NumPy reference of the same formula, one run, and the scaling with threads.
The issue asks for >= 20x the NumPy reference.

    PYTHONPATH=build/python /usr/bin/python3 benchmarks/circular_bake.py
"""
import os
import time

import numpy as np

import rovis

FRAMES = 1440


def torus(segments=224, sides=224, major=0.1, minor=0.03):
    """A closed quad torus: segments x sides vertices (50,176 by default), and its faces."""
    u, v = np.meshgrid(np.linspace(0, 2 * np.pi, segments, endpoint=False),
                       np.linspace(0, 2 * np.pi, sides, endpoint=False), indexing="ij")
    points = np.stack([(major + minor * np.cos(v)) * np.cos(u), (major + minor * np.cos(v)) * np.sin(u),
                       minor * np.sin(v)], axis=-1).reshape(-1, 3).astype(np.float32)
    i, j = np.meshgrid(np.arange(segments), np.arange(sides), indexing="ij")
    corner = lambda a, b: ((a % segments) * sides + b % sides).ravel()  # noqa: E731
    quads = np.stack([corner(i, j), corner(i + 1, j), corner(i + 1, j + 1), corner(i, j + 1)], axis=-1)
    return points, np.full(len(quads), 4, np.uint32), quads.astype(np.uint32).ravel()


def rotated(points, degrees, hinge=(0.0, 0.15, 0.0), axis=0):
    """points turned about a hinge line through `hinge` along coordinate axis 0 (x) or 2 (z)."""
    a = np.radians(degrees)
    c, s = np.cos(a), np.sin(a)
    r = [[1, 0, 0], [0, c, -s], [0, s, c]] if axis == 0 else [[c, -s, 0], [s, c, 0], [0, 0, 1]]
    return ((points - hinge) @ np.array(r, np.float32).T + hinge).astype(np.float32)


def numpy_reference(basis, arcs, weights, out):
    """The formula of rovis/deform/circular.hpp, frame by frame, vectorised over vertices."""
    for f, row in enumerate(weights):
        frame = basis.copy()
        for arc, w in zip(arcs, row):
            phase = (w * arc["angle"])[:, None]
            frame += arc["arm"] * (np.cos(phase) - 1.0) + arc["tangent"] * np.sin(phase) + w * arc["line"]
        out[f] = frame


def best(seconds):
    return min(seconds)


def measure(case, basis, sizes, corners, targets, weights):
    keys = rovis.CircularKeys(basis, np.stack(targets), sizes, corners)
    arcs = [keys.arcs(k) for k in range(keys.key_count)]
    out = np.empty((FRAMES, len(basis), 3), np.float32)
    runs = []
    for _ in range(2):
        start = time.perf_counter()
        numpy_reference(basis, arcs, weights, out)
        runs.append(time.perf_counter() - start)
    reference = best(runs)
    print(f"circular_bake [{case}]: NumPy reference {reference:.2f} s (best of 2)")
    into = np.zeros_like(out)  # both write into memory that is already there
    for threads in (1, 2, 4):
        runs = []
        for _ in range(3):
            start = time.perf_counter()
            keys.bake(weights, threads=threads, out=into)
            runs.append(time.perf_counter() - start)
        error = np.abs(into - out).max()
        print(f"circular_bake [{case}]: C++ {threads} thread{'s' if threads > 1 else ''}: {best(runs):.3f} s (best of 3), "
              f"{reference / best(runs):.1f}x NumPy, max difference {error:.1e} m")
    start = time.perf_counter()
    keys.bake(weights)
    print(f"circular_bake [{case}]: C++ into a new array (page faults included): {time.perf_counter() - start:.3f} s")


basis, sizes, corners = torus()
t = np.arange(FRAMES) / 24.0
weights = np.stack([0.5 - 0.5 * np.cos(2 * np.pi * t / 2.0), 0.5 - 0.5 * np.cos(2 * np.pi * t / 3.0)], axis=1).astype(np.float32)
print(f"circular_bake: {len(basis)} vertices x {FRAMES} frames, 2 keys, {os.cpu_count()} cores")
# A jaw-like turn and a lift: the lift's vertices go straight, which the core bakes without
# trigonometry (NumPy computes the same formula for them).
measure("turn + lift", basis, sizes, corners,
        [rotated(basis, 40.0), basis + np.array([0.0, 0.0, 0.01], np.float32)], weights)
# The worst case: every vertex of both keys on an arc.
measure("two turns", basis, sizes, corners, [rotated(basis, 40.0), rotated(basis, 30.0, axis=2)], weights)

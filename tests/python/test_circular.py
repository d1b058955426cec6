"""rovis.CircularKeys from NumPy: a jaw opened 40 degrees stays on its circle, the arcs' formula
(as numpy writes it, the benchmark's reference) gives what the core evaluates, bakes use any
number of threads, and a PC2 cache holds every frame."""
import numpy as np
import pytest

import rovis


def jaw(n=8):
    """A closed box in front of a hinge on the X axis at the origin, and its faces."""
    grid = np.linspace(-1.0, 1.0, n + 1)
    points, index, faces = [], {}, []

    def vertex(p):
        key = tuple(np.round(p, 6))
        if key not in index:
            index[key] = len(points)
            points.append(p)
        return index[key]

    for axis in range(3):
        u, v = (axis + 1) % 3, (axis + 2) % 3
        for side in (-1.0, 1.0):
            for i in range(n):
                for j in range(n):
                    quad = []
                    for di, dj in ((0, 0), (1, 0), (1, 1), (0, 1)):
                        p = np.zeros(3)
                        p[axis], p[u], p[v] = side, grid[i + di], grid[j + dj]
                        quad.append(vertex(p))
                    faces.append(quad if side > 0 else quad[::-1])
    points = np.array(points) * [0.03, 0.1, 0.015] + [0.0, -0.12, -0.02]
    return points.astype(np.float32), np.full(len(faces), 4, np.uint32), np.array(faces, np.uint32).ravel()


def rotate_about_x(points, degrees):
    a = np.radians(degrees)
    r = np.array([[1, 0, 0], [0, np.cos(a), -np.sin(a)], [0, np.sin(a), np.cos(a)]])
    return (points @ r.T).astype(np.float32)


@pytest.fixture
def keys():
    basis, sizes, corners = jaw()
    return basis, rovis.CircularKeys(basis, rotate_about_x(basis, 40.0)[None], sizes, corners)


def test_an_opening_jaw_stays_on_its_circle(keys):
    basis, circular = keys
    rest = np.linalg.norm(basis[:, 1:], axis=1)
    for w in np.linspace(0.0, 1.0, 11):
        radius = np.linalg.norm(circular.evaluate(np.array([w]))[:, 1:], axis=1)
        assert np.abs(radius / rest - 1.0).max() < 0.01, w
    assert circular.linear_share(0).max() == 0.0, "every vertex turns"


def test_the_arcs_formula_in_numpy_is_what_the_core_evaluates(keys):
    basis, circular = keys
    arcs = circular.arcs(0)
    for w in (0.0, 0.3, 0.5, 1.0, 1.2, 5.0, -6.0):  # past half a turn the core reduces the angle first
        phase = (w * arcs["angle"])[:, None]
        reference = basis + arcs["arm"] * (np.cos(phase) - 1.0) + arcs["tangent"] * np.sin(phase) + w * arcs["line"]
        assert np.abs(circular.evaluate(np.array([w])) - reference).max() < 1e-6, w


def test_bakes_match_frame_by_frame_with_any_threads_and_fill_a_point_cache(keys, tmp_path):
    basis, circular = keys
    weights = np.linspace(0.0, 1.0, 9, dtype=np.float32)[:, None]
    one, two = circular.bake(weights, threads=1), circular.bake(weights, threads=2)
    assert one.shape == (9, len(basis), 3) and np.array_equal(one, two)
    into = np.zeros_like(one)
    assert circular.bake(weights, out=into) is into and np.array_equal(into, one)
    assert np.array_equal(one[4], circular.evaluate(weights[4]))
    path = tmp_path / "jaw.pc2"
    circular.write_pc2(path, weights, start_frame=1.0, sample_rate=1.0)
    data = path.read_bytes()
    assert data[:11] == b"POINTCACHE2" and np.frombuffer(data[16:20], np.int32)[0] == len(basis)
    assert np.array_equal(np.frombuffer(data[32:], np.float32).reshape(9, -1, 3), one)


def test_bad_shapes_are_value_errors(keys):
    basis, circular = keys
    with pytest.raises(ValueError, match="weights must have shape"):
        circular.bake(np.zeros((3, 2), np.float32))
    with pytest.raises(ValueError, match="targets must have shape"):
        rovis.CircularKeys(basis, basis, np.array([3], np.uint32), np.array([0, 1, 2], np.uint32))
    with pytest.raises(rovis.Error, match="names vertex"):
        rovis.CircularKeys(basis, basis[None], np.array([3], np.uint32), np.array([0, 1, 99999], np.uint32))

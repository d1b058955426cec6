"""Test characters built in code, shaped like real third-party rigs, and helpers that measure them.

RoVis has to animate characters it did not make: Ready Player Me avatars, VRoid Studio exports,
ARKit-only or Oculus-only heads, Rhubarb/Preston Blair mouth sets. Their files cannot be copied
into the repository, so this module rebuilds what matters about each one: the object and mesh
layout, the armature at the feet, the modifiers and vertex groups, the shape-key names, and HOW
the keys are sculpted (which mesh moves for which key, and by how much). The geometry is a
simple head, not a likeness; the structure is the real one.

Units are metres, Blender's Z is up and the face looks toward -Y (Blender's front view), so the
character's left is +X. Every builder returns a dict of the objects it made; the key "face" is
always the mesh carrying the lip landmarks.

All faces share one sculpt (`_skin`): a closed head surface of ~3,900 vertices with a real mouth
SLIT. Along the inner lip line the upper and lower lips have separate vertices at the same place
(the gap is 0 at rest), so the lips can open, and can pass through each other, just like on a real
avatar. Each shape key is a recipe made of a few geometric moves (rotate the jaw about the
temporomandibular hinge, lift the lower lip, pull a mouth corner...). A move reads per-vertex
masks from the mesh it is applied to, and a mesh lacking a mask does not move, which is how one
key name gives the right motion on the head, the teeth and the eyes.

Landmark vertex groups (named "rig.*", not after a bone, so the Armature modifier ignores them):
  rig.lip_upper_inner, rig.lip_lower_inner  the inner lip line within 5 mm of the midline
  rig.chin                                   the chin point
  rig.teeth_lower, rig.tongue                on the mesh holding the lower teeth / tongue
"""
import math

import bpy
import numpy as np

# --- Key names, spelled as their owners spell them -------------------------------------------

# Apple ARKit's ARFaceAnchor.BlendShapeLocation, in Apple's documented order. "Left" is the
# character's own left (+X here).
ARKIT = (
    "eyeBlinkLeft", "eyeLookDownLeft", "eyeLookInLeft", "eyeLookOutLeft", "eyeLookUpLeft",
    "eyeSquintLeft", "eyeWideLeft", "eyeBlinkRight", "eyeLookDownRight", "eyeLookInRight",
    "eyeLookOutRight", "eyeLookUpRight", "eyeSquintRight", "eyeWideRight",
    "jawForward", "jawLeft", "jawRight", "jawOpen",
    "mouthClose", "mouthFunnel", "mouthPucker", "mouthLeft", "mouthRight", "mouthSmileLeft",
    "mouthSmileRight", "mouthFrownLeft", "mouthFrownRight", "mouthDimpleLeft", "mouthDimpleRight",
    "mouthStretchLeft", "mouthStretchRight", "mouthRollLower", "mouthRollUpper", "mouthShrugLower",
    "mouthShrugUpper", "mouthPressLeft", "mouthPressRight", "mouthLowerDownLeft",
    "mouthLowerDownRight", "mouthUpperUpLeft", "mouthUpperUpRight",
    "browDownLeft", "browDownRight", "browInnerUp", "browOuterUpLeft", "browOuterUpRight",
    "cheekPuff", "cheekSquintLeft", "cheekSquintRight", "noseSneerLeft", "noseSneerRight",
    "tongueOut",
)
# Meta/Oculus OVRLipSync's 15 visemes, as Ready Player Me names its morph targets.
OCULUS = (
    "viseme_sil", "viseme_PP", "viseme_FF", "viseme_TH", "viseme_DD", "viseme_kk", "viseme_CH",
    "viseme_SS", "viseme_nn", "viseme_RR", "viseme_aa", "viseme_E", "viseme_I", "viseme_O", "viseme_U",
)
# VRoid Studio's face blend shapes on its "Face" mesh, in VRoid's order.
VROID = (
    "Fcl_ALL_Neutral", "Fcl_ALL_Angry", "Fcl_ALL_Fun", "Fcl_ALL_Joy", "Fcl_ALL_Sorrow", "Fcl_ALL_Surprised",
    "Fcl_BRW_Angry", "Fcl_BRW_Fun", "Fcl_BRW_Joy", "Fcl_BRW_Sorrow", "Fcl_BRW_Surprised",
    "Fcl_EYE_Natural", "Fcl_EYE_Angry", "Fcl_EYE_Close", "Fcl_EYE_Close_R", "Fcl_EYE_Close_L",
    "Fcl_EYE_Fun", "Fcl_EYE_Joy", "Fcl_EYE_Joy_R", "Fcl_EYE_Joy_L", "Fcl_EYE_Sorrow",
    "Fcl_EYE_Surprised", "Fcl_EYE_Spread", "Fcl_EYE_Iris_Hide", "Fcl_EYE_Highlight_Hide",
    "Fcl_MTH_Close", "Fcl_MTH_Up", "Fcl_MTH_Down", "Fcl_MTH_Angry", "Fcl_MTH_Small", "Fcl_MTH_Large",
    "Fcl_MTH_Neutral", "Fcl_MTH_Fun", "Fcl_MTH_Joy", "Fcl_MTH_Sorrow", "Fcl_MTH_Surprised",
    "Fcl_MTH_A", "Fcl_MTH_I", "Fcl_MTH_U", "Fcl_MTH_E", "Fcl_MTH_O",
    "Fcl_HA_Hide", "Fcl_HA_Fung1", "Fcl_HA_Short",
)
# Preston Blair's mouths as Rhubarb Lip Sync names them.
PRESTON_BLAIR = ("A", "B", "C", "D", "E", "F", "G", "H", "X")
# The ARKit keys RoVis drives that a "VRoid export with ARKit names" leaves empty.
VROID_DEAD_ARKIT = ("jawOpen", "mouthFunnel", "mouthPucker", "mouthStretchLeft", "mouthStretchRight",
                    "mouthLowerDownLeft", "mouthLowerDownRight", "mouthClose")

LIP_UPPER, LIP_LOWER, CHIN = "rig.lip_upper_inner", "rig.lip_lower_inner", "rig.chin"
TEETH_LOWER, TONGUE = "rig.teeth_lower", "rig.tongue"

# --- Face layout (metres; the feet at z=0) ---------------------------------------------------

Z_M = 1.585                 # the mouth line: where the lips meet at rest
HW = 0.025                  # half-width of the slit; the corners are the next column out (~25.5 mm)
EYE_X, EYE_Y, EYE_Z, EYE_R = 0.032, -0.058, 1.668, 0.012
JAW_OPEN_DEG = 13.5         # ARKit jawOpen: a real avatar's jaw turns ~12-14 degrees
SIDES = (("Left", "L", 1.0), ("Right", "R", -1.0))


def _ss(e0, e1, x):
    """Smoothstep from 0 at e0 to 1 at e1 (e0 > e1 gives the falling edge)."""
    t = np.clip((np.asarray(x, float) - e0) / (e1 - e0), 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t)


def _gauss(x, z, cx, cz, sx, sz):
    return np.exp(-((x - cx) / sx) ** 2 - ((z - cz) / sz) ** 2)


class _Part:
    """Vertices + faces + per-vertex masks (what the key recipes read) + vertex-group weights."""

    def __init__(self, co, faces, masks=None, groups=None):
        self.co = np.asarray(co, float).reshape(-1, 3)
        self.faces = [tuple(int(i) for i in f) for f in faces]
        self.masks = dict(masks or {})
        self.groups = dict(groups or {})

    def __len__(self):
        return len(self.co)

    def mask(self, name):
        return self.masks.get(name, np.zeros(len(self)))

    @staticmethod
    def join(*parts):
        """One mesh made of several parts (VRoid's Face holds skin, teeth, tongue and eyes)."""
        offsets = np.cumsum([0] + [len(p) for p in parts])
        names = lambda attr: {n for p in parts for n in getattr(p, attr)}
        stack = lambda attr, n: np.concatenate([getattr(p, attr).get(n, np.zeros(len(p))) for p in parts])
        return _Part(np.concatenate([p.co for p in parts]),
                     [tuple(i + o for i in f) for p, o in zip(parts, offsets) for f in p.faces],
                     {n: stack("masks", n) for n in names("masks")},
                     {n: stack("groups", n) for n in names("groups")})


def _grid_faces(rows, cols, start=0, wrap=True):
    """Quads of a rows x cols vertex grid, columns wrapping round when wrap."""
    faces = []
    for r in range(rows - 1):
        for c in range(cols if wrap else cols - 1):
            c2 = (c + 1) % cols
            faces.append((start + r * cols + c, start + r * cols + c2,
                          start + (r + 1) * cols + c2, start + (r + 1) * cols + c))
    return faces


def _ellipsoid(center, radii, n_u=16, n_v=10):
    """A UV ellipsoid (poles on Z): vertices and faces."""
    cx, cy, cz = center
    rx, ry, rz = radii
    co = [(cx, cy, cz - rz)]
    for j in range(1, n_v):
        el = -math.pi / 2 + math.pi * j / n_v
        for i in range(n_u):
            a = 2 * math.pi * i / n_u
            co.append((cx + rx * math.cos(el) * math.sin(a), cy - ry * math.cos(el) * math.cos(a),
                       cz + rz * math.sin(el)))
    co.append((cx, cy, cz + rz))
    top = len(co) - 1
    faces = [(0, 1 + (i + 1) % n_u, 1 + i) for i in range(n_u)]
    faces += _grid_faces(n_v - 1, n_u, start=1)
    last = 1 + (n_v - 2) * n_u
    faces += [(last + i, last + (i + 1) % n_u, top) for i in range(n_u)]
    return np.array(co), faces


# --- The head skin with its mouth slit --------------------------------------------------------

# Horizontal cross-sections: half-width, depth in front of the head's axis (without nose, lips,
# chin) and depth behind it, against z. Above 1.72 the skull rounds off to the crown at 1.78.
_WIDTH = ((1.50, .050), (1.53, .053), (1.55, .056), (1.58, .062), (1.62, .068), (1.66, .072),
          (1.70, .074), (1.72, .073))
_FRONT = ((1.50, .050), (1.53, .056), (1.542, .072), (1.555, .080), (1.575, .082), (1.59, .083),
          (1.62, .082), (1.65, .080), (1.67, .080), (1.69, .086), (1.72, .085))
_BACK = ((1.50, .045), (1.55, .065), (1.60, .085), (1.65, .098), (1.70, .100), (1.72, .098))
_NOSE = ((1.603, 0.0), (1.612, .012), (1.622, .022), (1.632, .018), (1.65, .010), (1.665, .004), (1.675, 0.0))


def _interp(table, z):
    zs, vs = zip(*table)
    return np.interp(z, zs, vs)


def _forward_bumps(x, z):
    """Relief added in front of the basic cross-section: lips, chin, nose, eye sockets, brows."""
    ax = np.abs(x)
    lips = 0.006 * np.exp(-((z - Z_M) / 0.008) ** 2) * np.exp(-(x / 0.024) ** 4)
    chin = 0.006 * _gauss(x, z, 0.0, 1.552, 0.02, 0.009)
    nose = _interp(_NOSE, z) * np.exp(-(x / _interp(((1.603, .016), (1.62, .011), (1.675, .007)), z)) ** 2)
    socket = -0.010 * _gauss(ax, z, EYE_X, EYE_Z, 0.013, 0.009)
    brow = 0.003 * _gauss(ax, z, 0.03, 1.69, 0.025, 0.006)
    return lips + chin + nose + socket + brow


def _skin_layout():
    """Vertices, faces and per-vertex lip side (+1 upper, -1 lower, 0 on the line) of the head.

    Rows are horizontal rings, 3 mm apart over the face, one of them exactly on the mouth line;
    columns are 3 degrees apart over the front (x spacing ~3 mm at the mouth, so the midline has
    vertices at x = 0 and +-3.3 mm) and 15 degrees behind. On the mouth row, every column inside
    the slit gets a second vertex: the original belongs to the upper lip's faces, the copy to the
    lower lip's. The corners (the first columns outside) are shared, closing the slit.
    """
    rows = [1.50, 1.515, 1.528] + [Z_M + 0.003 * k for k in range(-15, 45)]
    crown = [math.radians(a) for a in range(10, 90, 10)]
    z_rows = np.array(rows + [1.72 + 0.06 * math.sin(p) for p in crown])
    shrink = np.array([1.0] * len(rows) + [math.cos(p) for p in crown])[:, None]
    az = np.radians(np.r_[np.arange(-54, 55, 3), np.arange(60, 301, 15)])
    R, C = len(z_rows), len(az)
    z = np.repeat(z_rows[:, None], C, axis=1)
    zc = np.minimum(z, 1.72)
    A = np.repeat(az[None, :], R, axis=0)
    x = _interp(_WIDTH, zc) * shrink * np.sin(A)
    front = np.cos(A) > 0
    depth = np.where(front, _interp(_FRONT, zc) * shrink + _forward_bumps(x, z), _interp(_BACK, zc) * shrink)
    y = -depth * np.cos(A)
    co = np.stack([x, y, z], axis=-1).reshape(-1, 3)

    rs = rows.index(Z_M)
    slit = [c for c in range(C) if front[rs, c] and abs(x[rs, c]) < HW]
    pole = R * C
    lower = {c: pole + 1 + i for i, c in enumerate(slit)}
    co = np.concatenate([co, [(0.0, 0.005, 1.78)], co[[rs * C + c for c in slit]]])

    faces = []
    for r in range(R - 1):
        for c in range(C):
            c2 = (c + 1) % C
            top = (lambda cc: lower.get(cc, (r + 1) * C + cc)) if r + 1 == rs else (lambda cc: (r + 1) * C + cc)
            faces.append((r * C + c, r * C + c2, top(c2), top(c)))
    faces += [((R - 1) * C + c, (R - 1) * C + (c + 1) % C, pole) for c in range(C)]

    side = np.sign(co[:, 2] - Z_M)
    side[[rs * C + c for c in slit]] = 1.0
    side[list(lower.values())] = -1.0
    upper_mid = [rs * C + c for c in slit if abs(x[rs, c]) <= 0.005]
    lower_mid = [lower[c] for c in slit if abs(x[rs, c]) <= 0.005]
    chin_row = int(np.argmin(np.abs(z_rows - 1.552)))
    chin = [chin_row * C + c for c in range(C) if front[chin_row, c] and abs(x[chin_row, c]) <= 0.004]
    corner = co[rs * C + max(slit) + 1]
    return co, faces, side, upper_mid, lower_mid, chin, corner


_LAYOUT = _skin_layout()
# The jaw hinge (a left-right axis) sits like the temporomandibular joint: 9 cm behind and 3 cm
# above the mouth corner, just in front of the ear.
HINGE_Y, HINGE_Z = float(_LAYOUT[6][1]) + 0.09, Z_M + 0.03


def _skin_masks(co, side):
    """Where each facial region is, as smooth 0..1 weights on the skin's vertices."""
    x, y, z = co.T
    ax = np.abs(x)
    front = 1.0 - _ss(-0.075, -0.055, y)          # the face, not the back of the head
    m = {}
    # The jaw: everything below the mouth line turns with it, the lower lip fully. Inside the
    # slit the two lips are separated by a hard step (the lower copy weighs 1, the upper 0);
    # toward and beyond the corners the step softens into a ramp through the cheeks, and the
    # corner itself weighs 0.5 (why a real mouth opens as a lens). Nothing near the hinge, the
    # back of the head or the neck moves.
    kappa = 0.008 * (1.0 - _ss(0.5 * HW, 1.02 * HW, ax))
    delta = 0.001 + 0.015 * _ss(0.8 * HW, 1.6 * HW, ax)
    jaw = np.clip(0.5 + ((Z_M - z) - side * kappa) / (2.0 * delta), 0.0, 1.0)
    jaw *= 1.0 - _ss(HINGE_Y - 0.05, HINGE_Y - 0.01, y)
    jaw *= _ss(1.515, 1.545, z)
    m["jaw"] = jaw
    # The lips (both), then split by side; the corners count half for each lip.
    lips = np.exp(-((z - Z_M) / 0.009) ** 2) * (1.0 - _ss(0.8 * HW, 1.5 * HW, ax)) * front
    upper = np.where(side > 0, 1.0, np.where(side < 0, 0.0, 0.5))
    m["lips"], m["lip_u"], m["lip_l"] = lips, lips * upper, lips * (1.0 - upper)
    m["chin"] = _gauss(x, z, 0.0, 1.555, 0.022, 0.014) * front
    eye_front = 1.0 - _ss(-0.055, -0.035, y)
    for _, S, sx in SIDES:
        m["corner_" + S] = _gauss(x, z, sx * 0.0255, Z_M, 0.009, 0.009) * front
        m["side_" + S] = _ss(-0.6 * HW, 0.6 * HW, sx * x)
        m["lid_u_" + S] = _gauss(x, z, sx * EYE_X, 1.677, 0.012, 0.005) * eye_front
        m["lid_l_" + S] = _gauss(x, z, sx * EYE_X, 1.659, 0.011, 0.004) * eye_front
        m["brow_in_" + S] = _gauss(x, z, sx * 0.016, 1.695, 0.010, 0.007) * eye_front
        m["brow_out_" + S] = _gauss(x, z, sx * 0.045, 1.693, 0.011, 0.007) * eye_front
        m["cheek_" + S] = _gauss(x, z, sx * 0.040, 1.640, 0.012, 0.010) * eye_front
        m["puff_" + S] = _gauss(x, z, sx * 0.042, 1.597, 0.013, 0.014) * eye_front
        m["nose_" + S] = _gauss(x, z, sx * 0.011, 1.628, 0.006, 0.006) * front
    return m


def _skin(bone_groups):
    """The head skin as a part: masks, landmark groups and bone weights (bone_groups(z))."""
    co, faces, side, upper_mid, lower_mid, chin, _ = _LAYOUT
    n = len(co)
    groups = {name: _member(n, idx) for name, idx in ((LIP_UPPER, upper_mid), (LIP_LOWER, lower_mid), (CHIN, chin))}
    groups.update(bone_groups(co[:, 2]))
    return _Part(co.copy(), faces, _skin_masks(co, side), groups)


def _member(n, indices):
    w = np.zeros(n)
    w[list(indices)] = 1.0
    return w


# --- Teeth, tongue, eyes, body, hair -----------------------------------------------------------

def _arch(half_w, depth, y_front, z0, z1, thick, n=16):
    """A dental arch: a U-shaped closed band, incisors at the front (-Y), molars going back."""
    s = np.linspace(-1.0, 1.0, n) * math.pi / 2
    ox, oy = half_w * np.sin(s), y_front + depth * (1.0 - np.cos(s))
    ix, iy = ox * (1.0 - thick / half_w), oy + thick
    co = []
    for k in range(n):
        co += [(ox[k], oy[k], z0), (ox[k], oy[k], z1), (ix[k], iy[k], z1), (ix[k], iy[k], z0)]
    faces = [(4 * k + j, 4 * (k + 1) + j, 4 * (k + 1) + (j + 1) % 4, 4 * k + (j + 1) % 4)
             for k in range(n - 1) for j in range(4)]
    faces += [(0, 3, 2, 1), (4 * n - 4, 4 * n - 3, 4 * n - 2, 4 * n - 1)]
    return np.array(co), faces


def _mouth_parts(bone):
    """Upper teeth, lower teeth and tongue behind the lips. Teeth closed: the lower incisors sit
    just behind the upper ones, overlapping them by 3 mm. The lower teeth and the tongue ride on
    the jaw (mask "jaw" = 1); the upper teeth are fixed to the skull."""
    co, faces = _arch(0.024, 0.035, -0.079, Z_M - 0.002, Z_M + 0.010, 0.006)
    x = co[:, 0]
    fang = np.exp(-((np.abs(x) - 0.017) / 0.003) ** 2) * (co[:, 2] < Z_M)
    upper = _Part(co, faces, {"teeth_u": np.ones(len(co)), "fang": fang}, {bone: np.ones(len(co))})
    co, faces = _arch(0.021, 0.033, -0.073, Z_M - 0.012, Z_M + 0.001, 0.005)
    lower = _Part(co, faces, {"teeth_l": np.ones(len(co)), "jaw": np.ones(len(co))},
                  {bone: np.ones(len(co)), TEETH_LOWER: np.ones(len(co))})
    yc = -0.037
    co, faces = _ellipsoid((0.0, yc, Z_M - 0.009), (0.017, 0.029, 0.007), 12, 8)
    one = np.ones(len(co))
    tongue = _Part(co, faces, {"tongue": one, "jaw": one, "tongue_tip": _ss(yc, yc - 0.029, co[:, 1]),
                               "tongue_back": _ss(yc - 0.005, yc + 0.02, co[:, 1])},
                   {bone: one, TONGUE: one})
    return upper, lower, tongue


def _eyeball(S, sx, bone, vroid=False):
    """An eyeball; for VRoid also its iris and highlight, which VRoid's keys can hide."""
    center = (sx * EYE_X, EYE_Y, EYE_Z)
    co, faces = _ellipsoid(center, (EYE_R,) * 3, 16, 10)
    one = np.ones(len(co))
    parts = [_Part(co, faces, {"eye_" + S: one}, {bone: one})]
    if vroid:
        for name, r, dx, dz, dy in (("iris_", 0.0055, 0.0, 0.0, 0.0004), ("hl_", 0.0015, 0.002, 0.002, 0.0008)):
            c = np.array(center) + (dx, -EYE_R - dy, dz)
            ring = [c + (r * math.cos(t), 0.0, r * math.sin(t)) for t in np.linspace(0, 2 * math.pi, 12, endpoint=False)]
            disc = np.array([c] + ring)
            one = np.ones(len(disc))
            parts.append(_Part(disc, [(0, 1 + (i + 1) % 12, 1 + i) for i in range(12)],
                               {name + S: one, "eye_" + S: one}, {bone: one}))
    return _Part.join(*parts)


def _body(weights):
    """A plain body from the feet to the neck: a lofted ellipse, no shape keys."""
    zs = [0.0, 0.10, 0.45, 0.85, 0.95, 1.05, 1.20, 1.35, 1.42, 1.48, 1.53]
    rs = [0.10, 0.10, 0.12, 0.15, 0.16, 0.14, 0.16, 0.18, 0.10, 0.05, 0.046]
    n = 16
    co = [(1.2 * r * math.sin(2 * math.pi * i / n), -0.7 * r * math.cos(2 * math.pi * i / n), z)
          for z, r in zip(zs, rs) for i in range(n)]
    co = np.array(co)
    return _Part(co, _grid_faces(len(zs), n), groups=weights(co[:, 2]))


def _hair(bone):
    """A VRoid-like hair cap over the skull."""
    co, faces = _ellipsoid((0.0, 0.004, 1.69), (0.081, 0.103, 0.10), 24, 12)
    # The cap only: above the forehead in front (the face stays visible), lower at the sides
    # and back, like short hair.
    keep = (co[:, 2] > 1.705) | ((co[:, 1] > -0.03) & (co[:, 2] > 1.60))
    index = -np.ones(len(co), int)
    index[keep] = np.arange(keep.sum())
    faces = [tuple(index[list(f)]) for f in faces if keep[list(f)].all()]
    return _Part(co[keep], faces, groups={bone: np.ones(int(keep.sum()))})


def _blend(z, lo, hi, names):
    """Bone weights along z: names[0] below lo, names[1] above hi, a smooth blend between."""
    t = _ss(lo, hi, z)
    return {names[0]: 1.0 - t, names[1]: t}


# --- Moves the key recipes are made of -------------------------------------------------------

def _turn(p, mask, center, axis, deg):
    """Rotate the masked vertices about an axis (X or Z) through center, by deg x weight."""
    w = p.mask(mask)
    d = np.zeros_like(p.co)
    if not w.any():
        return d
    phi = np.radians(deg) * w
    c, s = np.cos(phi), np.sin(phi)
    r = p.co - center
    i, j = (1, 2) if axis == "X" else (0, 1)
    d[:, i] = r[:, i] * c - r[:, j] * s - r[:, i]
    d[:, j] = r[:, i] * s + r[:, j] * c - r[:, j]
    return d


def jaw(p, deg):
    """The jaw turning open about the hinge (positive = open: the chin goes down and back)."""
    return _turn(p, "jaw", np.array((0.0, HINGE_Y, HINGE_Z)), "X", deg)


def move(p, mask, v):
    return p.mask(mask)[:, None] * np.asarray(v, float)


def narrow(p, k, mask="lips"):
    """Draw the mouth toward the midline (rounding, k>0) or widen it (k<0)."""
    d = np.zeros_like(p.co)
    d[:, 0] = -k * p.co[:, 0] * p.mask(mask)
    return d


def pull(p, mask, target, k=1.0):
    """Collapse the masked vertices toward a point (VRoid hides the iris and teeth this way)."""
    return k * p.mask(mask)[:, None] * (np.asarray(target, float) - p.co)


def lips_apart(p, up, down):
    return move(p, "lip_u", (0, 0, up)) + move(p, "lip_l", (0, 0, -down))


def corners(p, out, up, back=0.0):
    return sum(move(p, "corner_" + S, (sx * out, back, up)) for _, S, sx in SIDES)


def on_side(p, S, d):
    """A lip move kept to one side of the mouth (weight 1 there, 0.5 at the midline)."""
    return d * p.mask("side_" + S)[:, None]


def eye_turn(p, S, axis, deg):
    sx = 1.0 if S == "L" else -1.0
    return _turn(p, "eye_" + S, np.array((sx * EYE_X, EYE_Y, EYE_Z)), axis, deg)


def _mouth_close(p):
    """ARKit's mouthClose is sculpted ON TOP OF jawOpen: it is the difference between "jaw open,
    lips closed" and jawOpen. So it carries the lips back by exactly what jawOpen moved them
    (the lower lip up ~2.3 cm) and then both lips down 2 mm to meet. jawOpen + mouthClose = closed
    lips over an open jaw; mouthClose alone pushes the lower lip up through the upper one."""
    return p.mask("lips")[:, None] * (-jaw(p, JAW_OPEN_DEG) + np.array((0.0, 0.0, -0.002)))


def _arkit_recipes():
    r = {
        "jawOpen": lambda p: jaw(p, JAW_OPEN_DEG),
        "jawForward": lambda p: move(p, "jaw", (0, -0.007, 0)),
        "mouthClose": _mouth_close,
        "mouthFunnel": lambda p: move(p, "lips", (0, -0.007, 0)) + narrow(p, 0.25) + lips_apart(p, 0.0035, 0.0035),
        "mouthPucker": lambda p: move(p, "lips", (0, -0.010, 0)) + narrow(p, 0.4),
        "mouthRollLower": lambda p: move(p, "lip_l", (0, 0.005, -0.001)),
        "mouthRollUpper": lambda p: move(p, "lip_u", (0, 0.005, 0.001)),
        "mouthShrugLower": lambda p: move(p, "lip_l", (0, -0.002, 0.002)) + move(p, "chin", (0, -0.002, 0.003)),
        "mouthShrugUpper": lambda p: move(p, "lip_u", (0, -0.001, 0.003)),
        "browInnerUp": lambda p: move(p, "brow_in_L", (0, 0, 0.006)) + move(p, "brow_in_R", (0, 0, 0.006)),
        "cheekPuff": lambda p: move(p, "puff_L", (0.007, -0.002, 0)) + move(p, "puff_R", (-0.007, -0.002, 0)),
        # The tongue slides forward out of the mouth; on the head the lower lip makes way.
        "tongueOut": lambda p: move(p, "tongue", (0, -0.018, -0.002)) + move(p, "tongue_tip", (0, -0.017, -0.003))
        + move(p, "lip_l", (0, 0, -0.003)),
    }
    for side, S, sx in SIDES:
        r.update({
            # The eyelids live on the head; the eyes' own rotation on the eye meshes.
            "eyeBlink" + side: lambda p, S=S: move(p, "lid_u_" + S, (0, -0.006, -0.014)) + move(p, "lid_l_" + S, (0, 0, 0.002)),
            "eyeLookDown" + side: lambda p, S=S: eye_turn(p, S, "X", 20) + move(p, "lid_u_" + S, (0, 0, -0.003)),
            "eyeLookUp" + side: lambda p, S=S: eye_turn(p, S, "X", -20) + move(p, "lid_u_" + S, (0, 0, 0.002)),
            "eyeLookIn" + side: lambda p, S=S, sx=sx: eye_turn(p, S, "Z", -sx * 20),
            "eyeLookOut" + side: lambda p, S=S, sx=sx: eye_turn(p, S, "Z", sx * 20),
            "eyeSquint" + side: lambda p, S=S: move(p, "lid_l_" + S, (0, 0, 0.003)) + move(p, "lid_u_" + S, (0, 0, -0.002)),
            "eyeWide" + side: lambda p, S=S: move(p, "lid_u_" + S, (0, 0.001, 0.003)),
            "jaw" + side: lambda p, sx=sx: move(p, "jaw", (sx * 0.008, 0, 0)),
            "mouth" + side: lambda p, sx=sx: move(p, "lips", (sx * 0.008, 0, 0)),
            "mouthSmile" + side: lambda p, S=S, sx=sx: move(p, "corner_" + S, (sx * 0.005, 0.003, 0.007))
            + move(p, "cheek_" + S, (0, 0, 0.002)),
            "mouthFrown" + side: lambda p, S=S, sx=sx: move(p, "corner_" + S, (sx * 0.001, 0, -0.006)),
            "mouthDimple" + side: lambda p, S=S, sx=sx: move(p, "corner_" + S, (sx * 0.002, 0.005, 0)),
            "mouthStretch" + side: lambda p, S=S, sx=sx: move(p, "corner_" + S, (sx * 0.009, 0.002, -0.003)),
            # One side of a lip, fading to half at the midline.
            "mouthPress" + side: lambda p, S=S: on_side(p, S, move(p, "lip_u", (0, 0.001, -0.001))
                                                        + move(p, "lip_l", (0, 0.001, 0.001))),
            "mouthLowerDown" + side: lambda p, S=S: on_side(p, S, move(p, "lip_l", (0, -0.001, -0.006))),
            "mouthUpperUp" + side: lambda p, S=S: on_side(p, S, move(p, "lip_u", (0, -0.001, 0.006))),
            "browDown" + side: lambda p, S=S, sx=sx: move(p, "brow_in_" + S, (-sx * 0.002, 0, -0.005))
            + move(p, "brow_out_" + S, (0, 0, -0.004)),
            "browOuterUp" + side: lambda p, S=S: move(p, "brow_out_" + S, (0, 0, 0.006)),
            "cheekSquint" + side: lambda p, S=S: move(p, "cheek_" + S, (0, 0, 0.004)),
            "noseSneer" + side: lambda p, S=S: move(p, "nose_" + S, (0, 0.001, 0.004)),
        })
    assert set(r) == set(ARKIT)
    return r


def _oculus_recipes():
    forward = lambda p, d: move(p, "lips", (0, -d, 0))
    tip = lambda p, v: move(p, "tongue_tip", v)
    return {
        "viseme_sil": lambda p: np.zeros_like(p.co),          # real avatars often ship an empty sil
        "viseme_PP": lambda p: lips_apart(p, -0.0005, -0.0005) + move(p, "lips", (0, 0.001, 0)),
        # f/v: the lower lip tucks up and back under the upper incisors.
        "viseme_FF": lambda p: jaw(p, 2) + move(p, "lip_l", (0, 0.007, 0.004)) + move(p, "lip_u", (0, 0, 0.002)),
        "viseme_TH": lambda p: jaw(p, 4) + tip(p, (0, -0.010, 0.003)),
        "viseme_DD": lambda p: jaw(p, 4) + corners(p, 0.002, 0) + tip(p, (0, -0.002, 0.006)),
        "viseme_kk": lambda p: jaw(p, 5) + corners(p, 0.002, 0) + move(p, "tongue_back", (0, 0, 0.007)),
        "viseme_CH": lambda p: jaw(p, 3) + forward(p, 0.005) + narrow(p, 0.15) + lips_apart(p, 0.002, 0.001)
        + tip(p, (0, 0, 0.005)),
        "viseme_SS": lambda p: jaw(p, 2) + corners(p, 0.004, 0) + lips_apart(p, 0.001, 0) + tip(p, (0, 0, 0.004)),
        "viseme_nn": lambda p: jaw(p, 3.5) + tip(p, (0, 0, 0.007)),
        "viseme_RR": lambda p: jaw(p, 3.5) + forward(p, 0.004) + narrow(p, 0.15) + tip(p, (0, 0.003, 0.004)),
        "viseme_aa": lambda p: jaw(p, 10) + lips_apart(p, 0.001, 0),
        "viseme_E": lambda p: jaw(p, 3) + corners(p, 0.005, 0.001) + lips_apart(p, 0.001, 0),
        "viseme_I": lambda p: jaw(p, 1.5) + corners(p, 0.006, 0.0015) + lips_apart(p, 0.001, 0),
        "viseme_O": lambda p: jaw(p, 3.5) + forward(p, 0.007) + narrow(p, 0.3) + lips_apart(p, 0.001, 0.001),
        "viseme_U": lambda p: jaw(p, 1.5) + forward(p, 0.010) + narrow(p, 0.45) + lips_apart(p, 0.0007, 0.0006),
    }


def _preston_blair_recipes():
    o = _oculus_recipes()
    return {
        "A": lambda p: lips_apart(p, -0.0005, -0.0005) + move(p, "lips", (0, 0.001, 0)),  # m b p, pressed
        "B": lambda p: jaw(p, 0.5) + lips_apart(p, 0.003, 0.003) + corners(p, 0.004, 0),   # teeth together
        "C": lambda p: jaw(p, 5) + lips_apart(p, 0.002, 0) + corners(p, 0.004, 0),          # e
        "D": lambda p: jaw(p, 12) + lips_apart(p, 0.003, 0) + corners(p, 0.003, 0),         # a, wide open
        "E": lambda p: jaw(p, 5) + move(p, "lips", (0, -0.006, 0)) + narrow(p, 0.3),        # o
        "F": lambda p: jaw(p, 1.5) + move(p, "lips", (0, -0.010, 0)) + narrow(p, 0.45) + lips_apart(p, 0.0007, 0.0006),  # u w
        "G": o["viseme_FF"],                                                                # f v
        "H": lambda p: jaw(p, 6) + move(p, "tongue_tip", (0, -0.002, 0.012)),               # l, tongue up
        "X": lambda p: np.zeros_like(p.co),                                                 # rest
    }


def _vroid_recipes():
    lids = lambda p, S, down, up, fwd=0.0: move(p, "lid_u_" + S, (0, -fwd, -down)) + move(p, "lid_l_" + S, (0, 0, up))
    both = lambda f: (lambda p: f(p, "L") + f(p, "R"))
    brows = lambda p, inner, outer: sum(move(p, "brow_in_" + S, (0, 0, inner)) + move(p, "brow_out_" + S, (0, 0, outer))
                                        for S in "LR")
    round_ = lambda p, fwd, k: move(p, "lips", (0, -fwd, 0)) + narrow(p, k)
    close = lambda p, S: lids(p, S, 0.014, 0.002, 0.006)
    joy = lambda p, S: lids(p, S, 0.012, 0.004, 0.005)
    teeth_c = np.array((0.0, -0.06, Z_M))
    r = {
        "Fcl_ALL_Neutral": lambda p: np.zeros_like(p.co),
        "Fcl_BRW_Angry": lambda p: sum(move(p, "brow_in_" + S, (-sx * 0.002, 0, -0.005)) for _, S, sx in SIDES)
        + brows(p, 0, 0.001),
        "Fcl_BRW_Fun": lambda p: brows(p, 0.002, 0.002),
        "Fcl_BRW_Joy": lambda p: brows(p, 0.004, 0.003),
        "Fcl_BRW_Sorrow": lambda p: brows(p, 0.006, -0.002),
        "Fcl_BRW_Surprised": lambda p: brows(p, 0.007, 0.007),
        "Fcl_EYE_Natural": both(lambda p, S: lids(p, S, 0.002, 0)),
        "Fcl_EYE_Angry": both(lambda p, S: lids(p, S, 0.005, 0.002)),
        "Fcl_EYE_Close": both(close),
        "Fcl_EYE_Close_R": lambda p: close(p, "R"),
        "Fcl_EYE_Close_L": lambda p: close(p, "L"),
        "Fcl_EYE_Fun": both(lambda p, S: lids(p, S, 0.004, 0.004)),
        "Fcl_EYE_Joy": both(joy),
        "Fcl_EYE_Joy_R": lambda p: joy(p, "R"),
        "Fcl_EYE_Joy_L": lambda p: joy(p, "L"),
        "Fcl_EYE_Sorrow": both(lambda p, S: lids(p, S, 0.006, 0)),
        "Fcl_EYE_Surprised": both(lambda p, S: lids(p, S, -0.003, -0.002)),
        "Fcl_EYE_Spread": both(lambda p, S: lids(p, S, -0.002, -0.002)),
        "Fcl_EYE_Iris_Hide": lambda p: sum(pull(p, "iris_" + S, (sx * EYE_X, EYE_Y, EYE_Z)) for _, S, sx in SIDES),
        "Fcl_EYE_Highlight_Hide": lambda p: sum(pull(p, "hl_" + S, (sx * EYE_X, EYE_Y, EYE_Z)) for _, S, sx in SIDES),
        "Fcl_MTH_Close": lambda p: lips_apart(p, -0.0005, -0.0005) + narrow(p, 0.1),
        "Fcl_MTH_Up": lambda p: move(p, "lips", (0, 0, 0.003)),
        "Fcl_MTH_Down": lambda p: move(p, "lips", (0, 0, -0.003)),
        "Fcl_MTH_Angry": lambda p: jaw(p, 1) + corners(p, 0, -0.004) + lips_apart(p, 0.002, 0),
        "Fcl_MTH_Small": lambda p: narrow(p, 0.3),
        "Fcl_MTH_Large": lambda p: jaw(p, 2) + narrow(p, -0.3),
        "Fcl_MTH_Neutral": lambda p: corners(p, 0, -0.001),
        "Fcl_MTH_Fun": lambda p: jaw(p, 3) + corners(p, 0.004, 0.005),
        "Fcl_MTH_Joy": lambda p: jaw(p, 7) + corners(p, 0.004, 0.006),
        "Fcl_MTH_Sorrow": lambda p: corners(p, 0, -0.005) + lips_apart(p, 0, 0.001),
        "Fcl_MTH_Surprised": lambda p: jaw(p, 7) + round_(p, 0.004, 0.25),
        # The vowels: VRoid opens the jaw by moving the lower lip and the lower teeth together.
        "Fcl_MTH_A": lambda p: jaw(p, 8) + lips_apart(p, 0.001, 0),
        "Fcl_MTH_I": lambda p: jaw(p, 1.5) + corners(p, 0.006, 0.001) + lips_apart(p, 0.001, 0),
        "Fcl_MTH_U": lambda p: jaw(p, 2) + round_(p, 0.008, 0.4),
        "Fcl_MTH_E": lambda p: jaw(p, 4.5) + corners(p, 0.004, 0),
        "Fcl_MTH_O": lambda p: jaw(p, 5) + round_(p, 0.006, 0.3) + lips_apart(p, 0.001, 0),
        "Fcl_HA_Hide": lambda p: pull(p, "teeth_u", teeth_c, 0.6) + pull(p, "teeth_l", teeth_c, 0.6),
        "Fcl_HA_Fung1": lambda p: move(p, "fang", (0, 0, -0.003)),
        # Shorter teeth: the upper ones shrink up toward the gum, the lower ones down.
        "Fcl_HA_Short": lambda p: (pull(p, "teeth_u", (0, 0, Z_M + 0.010), 0.4)
                                   + pull(p, "teeth_l", (0, 0, Z_M - 0.012), 0.4)) * (0, 0, 1),
    }
    for mood in ("Angry", "Fun", "Joy", "Sorrow", "Surprised"):
        parts = [r["Fcl_BRW_" + mood], r["Fcl_EYE_" + mood], r["Fcl_MTH_" + mood]]
        r["Fcl_ALL_" + mood] = lambda p, parts=parts: sum(f(p) for f in parts)
    assert set(r) == set(VROID)
    return r


# --- Building Blender objects -----------------------------------------------------------------

def _recipes(*sets):
    table = {"arkit": _arkit_recipes, "oculus": _oculus_recipes, "vroid": _vroid_recipes, "pb": _preston_blair_recipes}
    out = {}
    for s in sets:
        out.update(table[s]())
    return out


def _mesh_object(name, part, key_names=(), recipes=None, dead=(), parent=None):
    """A mesh object from a part, with Basis + the named keys (sculpted by the recipes, empty
    for dead keys), its vertex groups, and, under an armature, an Armature modifier."""
    me = bpy.data.meshes.new(name)
    me.from_pydata(part.co.tolist(), [], part.faces)
    me.update()
    ob = bpy.data.objects.new(name, me)
    bpy.context.scene.collection.objects.link(ob)
    for gname, w in part.groups.items():
        vg = ob.vertex_groups.new(name=gname)
        w = np.round(w, 3)
        for value in np.unique(w[w > 0]):
            vg.add(np.flatnonzero(w == value).tolist(), float(value), "REPLACE")
    if key_names:
        ob.shape_key_add(name="Basis", from_mix=False)
        for kname in key_names:
            kb = ob.shape_key_add(name=kname, from_mix=False)
            kb.value = 0.0  # Blender 5.x makes a new key at 1; a rig arrives at rest
            d = None if kname in dead else recipes[kname](part)
            if d is not None and np.abs(d).max() > 1e-7:
                kb.data.foreach_set("co", (part.co + d).astype(np.float32).ravel())
    if parent is not None:
        # Parented with an identity inverse, as the glTF/VRM importers do: the mesh's origin is
        # the armature's, at the feet, and its vertices carry the face's height.
        ob.parent = parent
        mod = ob.modifiers.new(name="Armature", type="ARMATURE")
        mod.object = parent
    return ob


def _armature(name, bones):
    """An armature object at the origin (the feet) with bones (name, head, tail, parent)."""
    data = bpy.data.armatures.new(name)
    arm = bpy.data.objects.new(name, data)
    bpy.context.scene.collection.objects.link(arm)
    view_layer = bpy.context.view_layer
    active = view_layer.objects.active
    if active is not None and active.mode != "OBJECT":
        bpy.ops.object.mode_set(mode="OBJECT")
    view_layer.objects.active = arm
    arm.select_set(True)
    bpy.ops.object.mode_set(mode="EDIT")
    for bname, head, tail, parent in bones:
        eb = data.edit_bones.new(bname)
        eb.head, eb.tail = head, tail
        if parent:
            eb.parent = data.edit_bones[parent]
    bpy.ops.object.mode_set(mode="OBJECT")
    arm.select_set(False)
    return arm


# Ready Player Me's skeleton (Mixamo names), the part of it the face needs.
_RPM_BONES = (
    ("Hips", (0, 0, 0.95), (0, 0, 1.05), None),
    ("Spine", (0, 0, 1.05), (0, 0, 1.45), "Hips"),
    ("Neck", (0, 0, 1.45), (0, 0, 1.60), "Spine"),
    ("Head", (0, 0, 1.60), (0, 0, 1.78), "Neck"),
    ("LeftEye", (EYE_X, EYE_Y, EYE_Z), (EYE_X, EYE_Y - 0.02, EYE_Z), "Head"),
    ("RightEye", (-EYE_X, EYE_Y, EYE_Z), (-EYE_X, EYE_Y - 0.02, EYE_Z), "Head"),
)
# VRoid's humanoid skeleton (VRM export names).
_VROID_BONES = (
    ("J_Bip_C_Hips", (0, 0, 0.95), (0, 0, 1.05), None),
    ("J_Bip_C_Spine", (0, 0, 1.05), (0, 0, 1.20), "J_Bip_C_Hips"),
    ("J_Bip_C_Chest", (0, 0, 1.20), (0, 0, 1.35), "J_Bip_C_Spine"),
    ("J_Bip_C_UpperChest", (0, 0, 1.35), (0, 0, 1.45), "J_Bip_C_Chest"),
    ("J_Bip_C_Neck", (0, 0, 1.45), (0, 0, 1.60), "J_Bip_C_UpperChest"),
    ("J_Bip_C_Head", (0, 0, 1.60), (0, 0, 1.78), "J_Bip_C_Neck"),
    ("J_Adj_L_FaceEye", (EYE_X, EYE_Y, EYE_Z), (EYE_X, EYE_Y - 0.02, EYE_Z), "J_Bip_C_Head"),
    ("J_Adj_R_FaceEye", (-EYE_X, EYE_Y, EYE_Z), (-EYE_X, EYE_Y - 0.02, EYE_Z), "J_Bip_C_Head"),
)


def ready_player_me(arkit=True, oculus=True, dead_keys=(), name_prefix=""):
    """A Ready Player Me avatar (GLB exported with morphTargets=ARKit,Oculus Visemes, imported).

    "Armature" at the feet; its children Wolf3D_Head, Wolf3D_Teeth (upper + lower teeth AND the
    tongue in one mesh), EyeLeft, EyeRight each carry the SAME keys (ARKit 52 then Oculus 15),
    every key moving only what that mesh has (jawOpen turns the chin on the head and the lower
    teeth + tongue on the teeth; the eye meshes only turn for eyeLook*). Wolf3D_Body has no
    keys. dead_keys exist everywhere but move nothing.
    """
    names = (ARKIT if arkit else ()) + (OCULUS if oculus else ())
    recipes = _recipes("arkit", "oculus")
    arm = _armature(name_prefix + "Armature", _RPM_BONES)
    neck_head = lambda z: _blend(z, 1.50, 1.54, ("Neck", "Head"))
    make = lambda name, part: _mesh_object(name_prefix + name, part, names, recipes, set(dead_keys), arm)
    head = make("Wolf3D_Head", _skin(neck_head))
    teeth = make("Wolf3D_Teeth", _Part.join(*_mouth_parts("Head")))
    eyes = [make("Eye" + side, _eyeball(S, sx, side + "Eye")) for side, S, sx in SIDES]
    body_w = lambda z: _body_weights(z, ("Hips", "Spine", "Neck"))
    body = _mesh_object(name_prefix + "Wolf3D_Body", _body(body_w), parent=arm)
    return {"armature": arm, "head": head, "face": head, "teeth": teeth, "eyes": eyes, "body": body,
            "keyed": [head, teeth, *eyes]}


def _body_weights(z, bones):
    hips, spine, neck = bones
    up, top = _ss(0.95, 1.15, z), _ss(1.42, 1.50, z)
    return {hips: 1.0 - up, spine: up * (1.0 - top), neck: up * top}


def oculus_only(name_prefix=""):
    """A Ready Player Me avatar exported with only the Oculus visemes: 15 keys, nothing else."""
    return ready_player_me(arkit=False, oculus=True, name_prefix=name_prefix)


def _loose(name_prefix, key_names, recipes, face_name="Face", teeth_name="Teeth"):
    """A face and a teeth mesh, no armature, both with their origins at the feet."""
    head_only = lambda z: {"Head": np.ones_like(z)}
    face = _mesh_object(name_prefix + face_name, _skin(head_only), key_names, recipes)
    teeth = _mesh_object(name_prefix + teeth_name, _Part.join(*_mouth_parts("Head")), key_names, recipes)
    return {"face": face, "head": face, "teeth": teeth, "keyed": [face, teeth]}


def arkit_only(name_prefix=""):
    """An ARKit-52 head (as exported from face-capture pipelines): a face mesh and a teeth mesh
    beside it, the same 52 keys on both, mouthClose sculpted as the jawOpen corrective."""
    return _loose(name_prefix, ARKIT, _recipes("arkit"))


def preston_blair(name_prefix=""):
    """A cartoon mouth set keyed A-H and X (Rhubarb's names for Preston Blair's mouths)."""
    return _loose(name_prefix, PRESTON_BLAIR, _recipes("pb"))


def _vroid(key_names, recipes, dead, name_prefix):
    arm = _armature(name_prefix + "Armature", _VROID_BONES)
    head_w = lambda z: _blend(z, 1.50, 1.54, ("J_Bip_C_Neck", "J_Bip_C_Head"))
    # VRoid's Face is ONE mesh: skin, teeth, tongue (the mouth interior) and the eyes.
    part = _Part.join(_skin(head_w), *_mouth_parts("J_Bip_C_Head"),
                      *[_eyeball(S, sx, f"J_Adj_{S}_FaceEye", vroid=True) for _, S, sx in SIDES])
    face = _mesh_object(name_prefix + "Face", part, key_names, recipes, set(dead), arm)
    body_w = lambda z: _body_weights(z, ("J_Bip_C_Hips", "J_Bip_C_Spine", "J_Bip_C_Neck"))
    body = _mesh_object(name_prefix + "Body", _body(body_w), parent=arm)
    hair = _mesh_object(name_prefix + "Hair", _hair("J_Bip_C_Head"), parent=arm)
    return {"armature": arm, "face": face, "head": face, "teeth": face, "body": body, "hair": hair, "keyed": [face]}


def vroid(name_prefix=""):
    """A VRoid Studio character (VRM imported): "Armature" at the feet, "Face" with VRoid's 44
    Fcl_* keys (teeth, tongue and eyes are inside Face), "Body" and "Hair" skinned, no keys."""
    return _vroid(VROID, _recipes("vroid"), (), name_prefix)


def vroid_with_arkit_names(fcl=True, name_prefix=""):
    """A VRoid face re-exported with ARKit 52 + Oculus 15 names added (as face-tracking tools
    do), where the 8 ARKit keys RoVis drives for speech (VROID_DEAD_ARKIT) are empty while the
    Oculus visemes and the other ARKit keys move. fcl keeps VRoid's own Fcl_* keys first."""
    names = (VROID if fcl else ()) + ARKIT + OCULUS
    return _vroid(names, _recipes("vroid", "arkit", "oculus"), VROID_DEAD_ARKIT, name_prefix)


# VRM 1.0's expression names, as some exporters write them onto a VRoid face's keys.
VRM_NAMES = {"Fcl_MTH_A": "aa", "Fcl_MTH_I": "ih", "Fcl_MTH_U": "ou", "Fcl_MTH_E": "ee", "Fcl_MTH_O": "oh",
             "Fcl_EYE_Close": "blink", "Fcl_ALL_Joy": "happy", "Fcl_ALL_Angry": "angry", "Fcl_ALL_Sorrow": "sad"}


def vrm_named(name_prefix=""):
    """A VRoid face whose mouth, blink and emotion keys carry VRM 1.0's expression names."""
    parts = vroid(name_prefix)
    for old, new in VRM_NAMES.items():
        parts["face"].data.shape_keys.key_blocks[old].name = new
    return parts


# --- Measuring ----------------------------------------------------------------------------------

def _world(obj, co):
    m = np.array(obj.matrix_world)
    return co @ m[:3, :3].T + m[:3, 3]


def group_indices(obj, group):
    """Indices of the vertices in a vertex group (weight > 0)."""
    gi = obj.vertex_groups[group].index
    return np.array([v.index for v in obj.data.vertices if any(g.group == gi and g.weight > 0 for g in v.groups)], int)


def evaluated_positions(obj):
    """World-space vertex positions of the evaluated mesh (keys + modifiers) at the current frame."""
    depsgraph = bpy.context.evaluated_depsgraph_get()
    ev = obj.evaluated_get(depsgraph)
    mesh = ev.to_mesh()
    try:
        co = np.empty(len(mesh.vertices) * 3, dtype=np.float64)
        mesh.vertices.foreach_get("co", co)
        return _world(ev, co.reshape(-1, 3))
    finally:
        ev.to_mesh_clear()


def basis_positions(obj, group=None):
    """World-space rest positions (the Basis key, else the mesh), of a group's vertices if given."""
    keys = obj.data.shape_keys
    data = keys.reference_key.data if keys else obj.data.vertices
    co = np.empty(len(data) * 3, dtype=np.float64)
    data.foreach_get("co", co)
    co = _world(obj, co.reshape(-1, 3))
    return co if group is None else co[group_indices(obj, group)]


def group_motion(obj, group=None):
    """Largest displacement (m) of the group's (or all) vertices from their rest positions."""
    d = evaluated_positions(obj) - basis_positions(obj)
    if group is not None:
        d = d[group_indices(obj, group)]
    return float(np.linalg.norm(d, axis=1).max()) if len(d) else 0.0


def inner_lip_gap(face):
    """Signed inner-lip opening (m): upper inner lip's mean z minus the lower's. 0 = touching,
    negative = the lips pass through each other."""
    p = evaluated_positions(face)
    return float(p[group_indices(face, LIP_UPPER), 2].mean() - p[group_indices(face, LIP_LOWER), 2].mean())


def jaw_drop(face):
    """How far (m) the chin landmark is below its rest position."""
    chin = group_indices(face, CHIN)
    return float(basis_positions(face)[chin, 2].mean() - evaluated_positions(face)[chin, 2].mean())


def key_motion(obj, key):
    """Largest displacement (m) a key's own sculpt gives any vertex (from the data, at value 1)."""
    keys = obj.data.shape_keys
    n = len(obj.data.vertices)
    a, b = np.empty(n * 3), np.empty(n * 3)
    keys.reference_key.data.foreach_get("co", a)
    keys.key_blocks[key].data.foreach_get("co", b)
    return float(np.linalg.norm((b - a).reshape(-1, 3), axis=1).max()) if n else 0.0


def set_keys(objs, values, update=True):
    """Set key values by name on every object that has the key; others are left as they are."""
    for ob in objs:
        blocks = ob.data.shape_keys.key_blocks if ob.data.shape_keys else {}
        for name, value in values.items():
            if name in blocks:
                blocks[name].value = value
    if update:
        bpy.context.view_layer.update()


def reset_keys(objs):
    """All keys back to 0."""
    for ob in objs:
        if ob.data.shape_keys:
            for kb in ob.data.shape_keys.key_blocks[1:]:
                kb.value = 0.0
    bpy.context.view_layer.update()


# --- Measuring speech on a rig ------------------------------------------------------------------

def phoneme_middles(core, text, symbols, fps=24, frame_start=1):
    """Frames at the middle of each phoneme of `text` whose IPA is in `symbols`, as RoVis times
    them (core: the `rovis` module)."""
    utterance, tracks = core.phonemize(text), core.animate(text)
    return [frame_start + fps * (start + end) / 2 for index, start, end in tracks.phonemes
            if utterance.phonemes[index].ipa in symbols]


def lips_and_jaw(face, core, text):
    """(the worst inner-lip gap at the middle of the text's m, p and b, in mm and signed; the
    largest jaw drop at the middle of its /a/s, mm) of the animated `face`, frame by frame."""
    scene = bpy.context.scene
    gaps, drops = [], []
    for frame in phoneme_middles(core, text, ("m", "p", "b")):
        scene.frame_set(int(frame), subframe=frame % 1)
        gaps.append(1000 * inner_lip_gap(face))
    for frame in phoneme_middles(core, text, ("a",)):
        scene.frame_set(int(frame), subframe=frame % 1)
        drops.append(1000 * jaw_drop(face))
    return max(gaps, key=abs), max(drops)

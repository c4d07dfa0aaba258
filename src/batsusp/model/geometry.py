"""Attachment points, faces and corners of the battery box (docs/model.md §2, thesis §5.1).

Frames: tray and body axes X forward, Y right, Z **down** (the aircraft convention of the
thesis); the body origin is the battery CG. No physics lives here.

Faces and their outward normals::

    face    axis  sign   fixed coordinate   points
    front   X     +1     x = +Lx/2          15 (5 rows z × 3 columns y)
    back    X     -1     x = -Lx/2          15
    right   Y     +1     y = +Ly/2          30 (5 rows z × 6 columns x)
    left    Y     -1     y = -Ly/2          30
    bottom  Z     +1     z = +Lz/2          30 (5 rows y × 6 columns x)
    top     Z     -1     z = -Lz/2          30

Numbering is column-major and 1-based: point k sits in column ``(k-1) // 5`` and row
``(k-1) % 5`` (Eq 5-4..5-7).

Corners are numbered 1..8: 1 front-right-top, 2 front-left-top, 3 front-left-bottom,
4 front-right-bottom, then 5..8 the same at the back.
"""

from __future__ import annotations

import functools

import numpy as np

_FACES = ("front", "back", "right", "left", "top", "bottom")
#: face -> (axis index, sign of the outward normal along that axis)
FACE_NORMAL = {
    "front": (0, +1),
    "back": (0, -1),
    "right": (1, +1),
    "left": (1, -1),
    "bottom": (2, +1),
    "top": (2, -1),
}
#: direction groups of the bump stop design (thesis C.5.1) -> the faces they cover
GROUP_FACES = {"x": ("front", "back"), "y": ("right", "left"), "top": ("top",), "bottom": ("bottom",)}
GROUPS = tuple(GROUP_FACES)


def face_point_count(face: str) -> int:
    """Number of attachment points on a face: 15 on front/back, 30 elsewhere."""
    return 15 if face in ("front", "back") else 30


def _spacings(size_m):
    lx, ly, lz = size_m
    a = 5.0 / 12.0 * lx  # Eq 5-1
    d = 2.0 / 5.0 * lz  # Eq 5-2
    f = 2.0 / 5.0 * ly  # Eq 5-3
    return a, d, f


def face_points(face: str, size_m) -> np.ndarray:
    """Body-frame coordinates (m) of every attachment point of a face, shape (n, 3).

    Row ``k-1`` is attachment point ``k``.
    """
    return _face_points(face, tuple(float(s) for s in size_m)).copy()


@functools.lru_cache(maxsize=256)
def _face_points(face: str, size_m: tuple) -> np.ndarray:
    if face not in FACE_NORMAL:
        raise ValueError(f"unknown face {face!r}; allowed: {', '.join(_FACES)}")
    lx, ly, lz = size_m
    a, d, f = _spacings(size_m)
    z_rows = np.array([-d, -d / 2, 0.0, d / 2, d])
    y_rows = np.array([f, f / 2, 0.0, -f / 2, -f])
    x_cols = np.array([-a, -3 * a / 5, -a / 5, a / 5, 3 * a / 5, a])
    y_cols = np.array([f, 0.0, -f])
    pts = []
    if face in ("front", "back"):
        x = lx / 2 if face == "front" else -lx / 2
        for col in range(3):
            for row in range(5):
                pts.append((x, y_cols[col], z_rows[row]))
    elif face in ("right", "left"):
        y = ly / 2 if face == "right" else -ly / 2
        for col in range(6):
            for row in range(5):
                pts.append((x_cols[col], y, z_rows[row]))
    else:
        z = lz / 2 if face == "bottom" else -lz / 2
        for col in range(6):
            for row in range(5):
                pts.append((x_cols[col], y_rows[row], z))
    return np.array(pts, dtype=float)


def point_coords(face: str, points, size_m) -> np.ndarray:
    """Coordinates (m) of the given 1-based attachment points of a face, shape (len(points), 3)."""
    allp = _face_points(face, tuple(float(s) for s in size_m))
    idx = np.asarray(points, dtype=int)
    n = face_point_count(face)
    if idx.size and (idx.min() < 1 or idx.max() > n):
        raise ValueError(f"points on the {face} face must be 1..{n}")
    return allp[idx - 1]


def corners(size_m) -> np.ndarray:
    """The 8 corners (m) in the numbering of the module docstring, shape (8, 3)."""
    lx, ly, lz = (s / 2 for s in size_m)
    # Z is down: top is -Lz/2
    signs = [(+1, +1, -1), (+1, -1, -1), (+1, -1, +1), (+1, +1, +1)]
    signs = signs + [(-1, y, z) for (_, y, z) in signs]
    return np.array([(sx * lx, sy * ly, sz * lz) for sx, sy, sz in signs], dtype=float)


def _face_area_m2(face: str, size_m) -> float:
    """Area of a face (m²)."""
    lx, ly, lz = size_m
    axis = FACE_NORMAL[face][0]
    return float({0: ly * lz, 1: lx * lz, 2: lx * ly}[axis])


def max_area_per_point_m2(face: str, size_m) -> float:
    """Largest bump stop area one attachment point can carry (Eq 5-34)."""
    return _face_area_m2(face, size_m) / face_point_count(face)


def inertia_kg_m2(mass_kg: float, size_m) -> np.ndarray:
    """Principal moments of inertia of a uniform box (Eq 4-1..4-3)."""
    lx, ly, lz = size_m
    return mass_kg / 12.0 * np.array([ly**2 + lz**2, lx**2 + lz**2, lx**2 + ly**2])


#: isolator layouts symmetric about the CG (docs/model.md §9). Stacked: bottom face points;
#: single: the same points on front and back, so count = 2 × points.
LAYOUTS = {
    "stacked": {6: [1, 3, 5, 26, 28, 30], 8: [1, 2, 4, 5, 26, 27, 29, 30],
                10: [1, 2, 3, 4, 5, 26, 27, 28, 29, 30],
                12: [1, 2, 3, 4, 5, 6, 10, 21, 25, 26, 27, 28, 29, 30]},
    "single": {4: [3, 13], 6: [3, 8, 13], 8: [1, 5, 11, 15]},
}
#: The thesis prints 14 points ("1-5, 6, 10, 21, 25, 26-30") for its 12-isolator stacked layout
#: (Table 7-1; its D_static 0.0532 in is that of 12). ``designs`` reports the printed list;
#: a simulation needs a consistent one, the 8-layout plus the four points 6, 10, 21, 25.
SIMULATED_LAYOUTS = {("stacked", 12): [1, 2, 4, 5, 6, 10, 21, 25, 26, 27, 29, 30]}


def layout_points(assembly: str, count: int) -> list:
    """The points a simulation uses for a layout count (consistent with the count)."""
    return SIMULATED_LAYOUTS.get((assembly, count), LAYOUTS[assembly][count])

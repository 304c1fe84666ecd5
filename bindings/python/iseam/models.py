"""Small GPP meshes generated with numpy, for tests, examples and benchmarks.

Each function returns (positions #V x 3, facets #F x k, uvs #corners x 2) with
facets counter-clockwise seen from outside and integer-grid UVs (grid unit 1,
one quad = one grid cell), so every transition is a quarter turn plus an
integer shift (DESIGN.md §2).
"""

import numpy as np


def torus(n=24, m=12, major=2.0, minor=0.7, triangles=True):
    """An n x m torus. Its GPP is one n x m rectangle of the integer grid whose
    opposite sides are glued by integer translations (no singular vertex)."""
    i, j = np.meshgrid(np.arange(n), np.arange(m), indexing="ij")
    u, v = 2 * np.pi * i / n, 2 * np.pi * j / m
    ring = major + minor * np.cos(v)
    positions = np.stack([ring * np.cos(u), ring * np.sin(u), minor * np.sin(v)], -1).reshape(-1, 3)

    def vid(a, b):
        return (a % n) * m + (b % m)

    facets, uvs = [], []
    for a in range(n):
        for b in range(m):
            quad = [(a, b), (a + 1, b), (a + 1, b + 1), (a, b + 1)]  # d/du x d/dv points outwards
            polys = [[quad[0], quad[1], quad[2]], [quad[0], quad[2], quad[3]]] if triangles else [quad]
            for poly in polys:
                facets.append([vid(x, y) for x, y in poly])
                uvs.extend(poly)
    return positions, np.array(facets, np.int64), np.array(uvs, np.float64)


# (normal, u axis, v axis) with u x v = normal, so quads are counter-clockwise from outside.
_CUBE_FACES = [
    ((1, 0, 0), (0, 1, 0), (0, 0, 1)),
    ((-1, 0, 0), (0, 0, 1), (0, 1, 0)),
    ((0, 1, 0), (0, 0, 1), (1, 0, 0)),
    ((0, -1, 0), (1, 0, 0), (0, 0, 1)),
    ((0, 0, 1), (1, 0, 0), (0, 1, 0)),
    ((0, 0, -1), (0, 1, 0), (1, 0, 0)),
]


def cube_sphere(n=6, triangles=False):
    """A cube whose faces are n x n quad grids, projected on the unit sphere.
    Each face keeps its own grid frame, so the transitions across cube edges
    are quarter turns; the 8 cube corners are singular vertices (valence 3)."""
    index = {}
    positions = []

    def vid(key):
        if key not in index:
            index[key] = len(positions)
            positions.append(key)
        return index[key]

    facets, uvs = [], []
    for normal, u_axis, v_axis in _CUBE_FACES:
        nrm, ua, va = (np.array(x, np.int64) for x in (normal, u_axis, v_axis))
        for a in range(n):
            for b in range(n):
                quad = [(a, b), (a + 1, b), (a + 1, b + 1), (a, b + 1)]
                # n * (point on the cube): integers, so shared vertices weld exactly.
                ids = [vid(tuple(n * nrm + (2 * x - n) * ua + (2 * y - n) * va)) for x, y in quad]
                if triangles:
                    for tri in ((0, 1, 2), (0, 2, 3)):
                        facets.append([ids[t] for t in tri])
                        uvs.extend(quad[t] for t in tri)
                else:
                    facets.append(ids)
                    uvs.extend(quad)
    p = np.array(positions, np.float64)
    p /= np.linalg.norm(p, axis=1, keepdims=True)
    return p, np.array(facets, np.int64), np.array(uvs, np.float64)


def randomize_gpp(facets, uvs, seed=0, shift=8):
    """Moves every facet's UVs by its own quarter turn and integer translation:
    still a GPP, with other seams (DESIGN.md §8)."""
    rng = np.random.default_rng(seed)
    facets = np.asarray(facets)
    k = facets.shape[1]
    out = np.asarray(uvs, np.float64).reshape(len(facets), k, 2).copy()
    turns = rng.integers(0, 4, len(facets))
    moves = rng.integers(-shift, shift + 1, (len(facets), 2))
    for _ in range(3):  # rotate (x, y) -> (-y, x) as many times as each facet's turn says
        rot = turns > 0
        out[rot] = np.stack([-out[rot, :, 1], out[rot, :, 0]], -1)
        turns = turns - rot
    out += moves[:, None, :]
    return out.reshape(-1, 2)


def write_obj(path, positions, facets, uvs=None):
    """An OBJ with one vt per corner (full double precision, so reading it back
    gives the same numbers)."""
    facets = np.asarray(facets)
    with open(path, "w") as f:
        for p in np.asarray(positions, np.float64).tolist():  # floats: repr round-trips
            f.write(f"v {p[0]!r} {p[1]!r} {p[2]!r}\n")
        if uvs is not None:
            for t in np.asarray(uvs, np.float64).tolist():
                f.write(f"vt {t[0]!r} {t[1]!r}\n")
        c = 0
        for facet in facets:
            if uvs is None:
                f.write("f " + " ".join(str(int(v) + 1) for v in facet) + "\n")
            else:
                f.write("f " + " ".join(f"{int(v) + 1}/{c + i + 1}" for i, v in enumerate(facet)) + "\n")
            c += len(facet)

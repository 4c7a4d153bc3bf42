"""Meshes for the tests, generated with numpy (no files, no other mesh library)."""

import numpy as np
import pytest


def torus(R=2.0, r=0.7, n=24, m=12, jitter=0.0, seed=0):
    """An n × m torus grid, each quad split along a diagonal (alternating with `jitter`:
    random diagonals and random moves of the vertices in the angles, an irregular mesh)."""
    rng = np.random.default_rng(seed)
    u = (np.arange(n)[:, None] + jitter * rng.uniform(-0.3, 0.3, (n, m))) * 2 * np.pi / n
    v = (np.arange(m)[None, :] + jitter * rng.uniform(-0.3, 0.3, (n, m))) * 2 * np.pi / m
    x = (R + r * np.cos(v)) * np.cos(u)
    y = (R + r * np.cos(v)) * np.sin(u)
    z = r * np.sin(v) * np.ones_like(u)
    V = np.stack([x, y, z], axis=-1).reshape(-1, 3)
    idx = lambda i, j: (i % n) * m + (j % m)  # noqa: E731
    F = []
    for i in range(n):
        for j in range(m):
            a, b, c, d = idx(i, j), idx(i + 1, j), idx(i + 1, j + 1), idx(i, j + 1)
            if jitter and rng.random() < 0.5:
                F += [[a, b, d], [b, c, d]]
            else:
                F += [[a, b, c], [a, c, d]]
    return V, np.array(F, dtype=np.int64)


def icosphere(levels=2):
    """The icosahedron subdivided `levels` times, projected to the unit sphere."""
    t = (1 + 5**0.5) / 2
    V = [[-1, t, 0], [1, t, 0], [-1, -t, 0], [1, -t, 0], [0, -1, t], [0, 1, t],
         [0, -1, -t], [0, 1, -t], [t, 0, -1], [t, 0, 1], [-t, 0, -1], [-t, 0, 1]]
    F = [[0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11], [1, 5, 9], [5, 11, 4],
         [11, 10, 2], [10, 7, 6], [7, 1, 8], [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8],
         [3, 8, 9], [4, 9, 5], [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1]]
    V = [np.array(p, float) / np.linalg.norm(p) for p in V]
    for _ in range(levels):
        mid = {}

        def midpoint(a, b):
            key = (min(a, b), max(a, b))
            if key not in mid:
                p = V[a] + V[b]
                V.append(p / np.linalg.norm(p))
                mid[key] = len(V) - 1
            return mid[key]

        G = []
        for a, b, c in F:
            ab, bc, ca = midpoint(a, b), midpoint(b, c), midpoint(c, a)
            G += [[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]
        F = G
    return np.array(V), np.array(F, dtype=np.int64)


def bumpy_sphere(seed=3):
    """An irregular, real-shaped closed surface: an icosphere with random radial bumps and
    an anisotropic stretch (obtuse triangles included)."""
    rng = np.random.default_rng(seed)
    V, F = icosphere(3)
    r = 1 + 0.15 * np.sin(3 * V[:, 0]) * np.cos(2 * V[:, 1]) + 0.03 * rng.standard_normal(len(V))
    V = V * r[:, None] * np.array([1.6, 1.0, 0.7])
    return V, F


def klein_bottle(n=8, m=6):
    """A triangulated Klein bottle: the n × m grid with (i, m) ≡ (−i mod n, 0)."""
    def vid(i, j):
        if j % (2 * m) >= m:
            i = -i
        return (i % n) * m + (j % m)

    F = []
    for i in range(n):
        for j in range(m):
            a, b, c, d = vid(i, j), vid(i + 1, j), vid(i + 1, j + 1), vid(i, j + 1)
            F += [[a, b, c], [a, c, d]]
    rng = np.random.default_rng(1)
    return rng.standard_normal((n * m, 3)), np.array(F, dtype=np.int64)


def cube_tets(k=3):
    """A k × k × k grid of cubes, each split into 6 tetrahedra (Kuhn)."""
    idx = lambda i, j, l: (i * (k + 1) + j) * (k + 1) + l  # noqa: E731
    V = np.array([[i, j, l] for i in range(k + 1) for j in range(k + 1) for l in range(k + 1)], float)
    T = []
    for i in range(k):
        for j in range(k):
            for l in range(k):
                c = [idx(i + a, j + b, l + e) for a in (0, 1) for b in (0, 1) for e in (0, 1)]
                # Kuhn: the 6 monotone paths from corner 000 to 111
                for p in ([4, 2, 1], [4, 1, 2], [2, 4, 1], [2, 1, 4], [1, 4, 2], [1, 2, 4]):
                    s, path = 0, [c[0]]
                    for bit in p:
                        s |= bit
                        path.append(c[s])
                    T.append(path)
    return V, np.array(T, dtype=np.int64)


@pytest.fixture
def torus_mesh():
    import stokes

    return stokes.Mesh(*torus())


@pytest.fixture
def irregular_mesh():
    import stokes

    return stokes.Mesh(*bumpy_sphere())

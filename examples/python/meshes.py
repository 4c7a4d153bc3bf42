"""Small meshes made with numpy, so that the examples run without data files."""

import numpy as np


def torus(R=2.0, r=0.7, n=48, m=24):
    """An n × m torus grid, each quad split into two triangles: (V (n·m, 3), F (2nm, 3))."""
    u = np.arange(n)[:, None] * 2 * np.pi / n
    v = np.arange(m)[None, :] * 2 * np.pi / m
    V = np.stack(
        [(R + r * np.cos(v)) * np.cos(u), (R + r * np.cos(v)) * np.sin(u), r * np.sin(v) + 0 * u],
        axis=-1,
    ).reshape(-1, 3)
    i, j = np.meshgrid(np.arange(n), np.arange(m), indexing="ij")
    a, b = i * m + j, ((i + 1) % n) * m + j
    c, d = ((i + 1) % n) * m + (j + 1) % m, i * m + (j + 1) % m
    F = np.concatenate([np.stack([a, b, c], -1).reshape(-1, 3), np.stack([a, c, d], -1).reshape(-1, 3)])
    return V, F


def sphere(n=32, m=16, stretch=(1.0, 1.0, 1.0), bumps=0.0):
    """A latitude–longitude sphere (poles as single vertices), optionally stretched and bumpy."""
    rows = [[0.0, 0.0, 1.0]]
    for j in range(1, m):
        t = np.pi * j / m
        for i in range(n):
            p = 2 * np.pi * i / n
            rows.append([np.sin(t) * np.cos(p), np.sin(t) * np.sin(p), np.cos(t)])
    rows.append([0.0, 0.0, -1.0])
    V = np.array(rows)
    V *= (1 + bumps * np.sin(4 * V[:, [0]]) * np.cos(3 * V[:, [1]])) * np.array(stretch)
    ring = lambda j, i: 1 + (j - 1) * n + i % n  # noqa: E731
    F = [[0, ring(1, i), ring(1, i + 1)] for i in range(n)]
    for j in range(1, m - 1):
        for i in range(n):
            F += [[ring(j, i), ring(j + 1, i), ring(j + 1, i + 1)], [ring(j, i), ring(j + 1, i + 1), ring(j, i + 1)]]
    last = len(V) - 1
    F += [[last, ring(m - 1, i + 1), ring(m - 1, i)] for i in range(n)]
    return V, np.array(F)

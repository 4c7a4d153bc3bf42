"""The Hodge decomposition of a tangent vector field on a torus.

    python hodge_decomposition.py

A vector field X becomes a primal 1-form by integrating along each edge,
ω([a, b]) = X((pₐ + p_b)/2) · (p_b − pₐ), in the edge order and orientation of
calc.cells(1). stokes.hodge_decomposition splits it into ω = dη + δΩ + h, three
⋆₁-orthogonal parts: a gradient (curl-free), a co-gradient (divergence-free) and a harmonic
part (both). Around the torus' two generator loops ∮dη = 0, so the closed part dη + h has
the periods of h: the harmonic part is what of ω's circulation no potential explains.
"""

import numpy as np

import stokes
from meshes import torus

V, F = torus(n=64, m=32)
mesh = stokes.Mesh(V, F)
calc = stokes.Calculus(mesh)
E = calc.cells(1)

# X: the flow around the big circle (harmonic), a gradient of z², and a rotational part
mid = 0.5 * (V[E[:, 0]] + V[E[:, 1]])
X = lambda p: (np.stack([-p[:, 1], p[:, 0], 0 * p[:, 2]], 1) / (p[:, 0] ** 2 + p[:, 1] ** 2)[:, None]  # noqa: E731
               + np.stack([0 * p[:, 0], 0 * p[:, 0], 2 * p[:, 2]], 1)
               + 0.3 * np.stack([np.sin(3 * p[:, 2]), 0 * p[:, 0], 0 * p[:, 0]], 1))
omega = np.einsum("ij,ij->i", X(mid), V[E[:, 1]] - V[E[:, 0]])

h = stokes.hodge_decomposition(mesh, omega)
star1 = stokes.Calculus(mesh, dual=h["dual"]).operator("star1").diagonal()
norm = lambda w: np.sqrt(w @ (star1 * w))  # noqa: E731
print(f"dual: {h['dual']}")
for part in ("exact", "coexact", "harmonic"):
    print(f"‖{part}‖ = {norm(h[part]):.4f}")
print(f"‖ω − (exact + coexact + harmonic)‖ = {norm(omega - h['exact'] - h['coexact'] - h['harmonic']):.2e}")
d0, d1 = calc.operator("d0"), calc.operator("d1")
print(f"max |d₁h| = {np.abs(d1 @ h['harmonic']).max():.2e}, max |d₀ᵀ⋆₁h| = {np.abs(d0.T @ (star1 * h['harmonic'])).max():.2e}")

# periods: the harmonic part carries ω's integral around each generator loop
for loop in stokes.homology_generators(mesh):
    edge = {tuple(e): i for i, e in enumerate(E.tolist())}
    def period(w):
        s = 0.0
        for a, b in zip(loop[:-1], loop[1:]):
            s += w[edge[(a, b)]] if a < b else -w[edge[(b, a)]]
        return s
    closed = h["exact"] + h["harmonic"]
    print(f"loop of {len(loop) - 1} edges: ∮ω = {period(omega):+.4f}, ∮(dη + h) = {period(closed):+.4f}, ∮h = {period(h['harmonic']):+.4f}")

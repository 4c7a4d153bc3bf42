"""Laplace–Beltrami eigenfunctions of a surface, drawn with matplotlib to a PNG.

    python eigenfunctions.py [mesh.obj] [out.png]

Solves L φ = λ M φ (L = d₀ᵀ⋆₁d₀ the cotangent Laplacian, M the mixed Voronoi areas) for the
smallest eigenvalues with stokes.eigenpairs, checks them against scipy's eigsh on the same
pencil (exported with stokes.Calculus), and draws the first eight non-constant
eigenfunctions on the surface.
"""

import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import scipy.sparse.linalg as spla  # noqa: E402

import stokes  # noqa: E402
from meshes import sphere  # noqa: E402

mesh = stokes.read_mesh(sys.argv[1]) if len(sys.argv) > 1 else stokes.Mesh(*sphere(48, 24, stretch=(1.6, 1.0, 0.7), bumps=0.1))
out = sys.argv[2] if len(sys.argv) > 2 else "eigenfunctions.png"

values, vectors = stokes.eigenpairs(mesh, k=9)
print("λ =", np.array2string(values, precision=4))

# the same pencil, exported: scipy agrees
L = stokes.Calculus(mesh).operator("laplacian")
M = stokes.Calculus(mesh, dual="mixed").operator("mass")
ref = np.sort(spla.eigsh(L, k=9, M=M, sigma=-1e-3)[0])
print("max |λ − λ_scipy| / λ_max =", np.abs(values - ref).max() / values.max())

V, F = mesh.vertices, mesh.faces
fig = plt.figure(figsize=(16, 8))
for t in range(8):
    phi = vectors[:, t + 1]
    ax = fig.add_subplot(2, 4, t + 1, projection="3d")
    colors = plt.cm.RdBu_r(0.5 + 0.5 * phi[F].mean(axis=1) / np.abs(phi).max())
    surf = ax.plot_trisurf(V[:, 0], V[:, 1], V[:, 2], triangles=F, linewidth=0, antialiased=False)
    surf.set_facecolor(colors)
    ax.set_title(f"λ{t + 1} = {values[t + 1]:.3f}")
    ax.set_box_aspect(np.ptp(V, axis=0))
    ax.set_axis_off()
fig.tight_layout()
fig.savefig(out, dpi=80)
print("wrote", out)

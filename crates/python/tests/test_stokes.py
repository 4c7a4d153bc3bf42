"""Tests of the Python package against independent references computed here with numpy."""

import numpy as np
import pytest
import scipy.sparse as sp
import scipy.sparse.linalg as spla

import stokes
from conftest import bumpy_sphere, cube_tets, icosphere, klein_bottle, torus


# --- libigl's formulas, written out with numpy -------------------------------------------


def cot_at(V, F, k):
    """cot of the angle at corner k of every face."""
    a = V[F[:, k]]
    b = V[F[:, (k + 1) % 3]]
    c = V[F[:, (k + 2) % 3]]
    u, w = b - a, c - a
    return np.einsum("ij,ij->i", u, w) / np.linalg.norm(np.cross(u, w), axis=1)


def igl_cotmatrix(V, F):
    """libigl's cotmatrix: C_ij = ½ Σ cot(opposite angles), C_ii = −Σ_j C_ij."""
    n = len(V)
    rows, cols, vals = [], [], []
    for k in range(3):
        i, j = F[:, (k + 1) % 3], F[:, (k + 2) % 3]
        w = 0.5 * cot_at(V, F, k)
        rows += [i, j, i, j]
        cols += [j, i, i, j]
        vals += [w, w, -w, -w]
    return sp.csc_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(n, n))


def face_areas(V, F):
    return 0.5 * np.linalg.norm(np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]]), axis=1)


def igl_mass_barycentric(V, F):
    m = np.zeros(len(V))
    np.add.at(m, F.reshape(-1), np.repeat(face_areas(V, F) / 3, 3))
    return m


def voronoi_corner_areas(V, F):
    """The circumcentric (Voronoi) area of each corner: ⅛(|e_ij|² cot γ_k + |e_ik|² cot γ_j)."""
    out = np.zeros(F.shape)
    for k in range(3):
        i, j, l = F[:, k], F[:, (k + 1) % 3], F[:, (k + 2) % 3]
        eij = np.sum((V[j] - V[i]) ** 2, axis=1)
        eil = np.sum((V[l] - V[i]) ** 2, axis=1)
        out[:, k] = (eij * cot_at(V, F, (k + 2) % 3) + eil * cot_at(V, F, (k + 1) % 3)) / 8
    return out


def igl_mass_voronoi(V, F):
    """libigl's MASSMATRIX_TYPE_VORONOI (Meyer, Desbrun, Schröder, Barr 2003): Voronoi corner
    areas where the triangle is not obtuse; else half the area at the obtuse corner and a
    quarter at the others."""
    A = face_areas(V, F)
    cots = np.stack([cot_at(V, F, k) for k in range(3)], axis=1)
    corner = voronoi_corner_areas(V, F)
    obtuse = cots < 0
    any_obtuse = obtuse.any(axis=1)
    corner[any_obtuse] = np.where(obtuse[any_obtuse], A[any_obtuse, None] / 2, A[any_obtuse, None] / 4)
    m = np.zeros(len(V))
    np.add.at(m, F.reshape(-1), corner.reshape(-1))
    return m


MESHES = {"torus": torus(), "irregular": bumpy_sphere(), "jittered torus": torus(jitter=1.0)}


@pytest.mark.parametrize("name", MESHES)
def test_laplacian_is_minus_libigl_cotmatrix(name):
    V, F = MESHES[name]
    L = stokes.Calculus(stokes.Mesh(V, F)).operator("laplacian")
    assert isinstance(L, sp.csc_matrix) and L.shape == (len(V), len(V))
    ref = -igl_cotmatrix(V, F)
    assert abs(L - ref).max() < 1e-12 * abs(ref).max()
    assert abs(L - L.T).max() < 1e-12


@pytest.mark.parametrize("name", MESHES)
def test_masses_are_libigl_masses(name):
    V, F = MESHES[name]
    mesh = stokes.Mesh(V, F)
    bary = stokes.Calculus(mesh, dual="barycentric").operator("mass").diagonal()
    mixed = stokes.Calculus(mesh, dual="mixed").operator("mass").diagonal()
    circ = stokes.Calculus(mesh).operator("star0").diagonal()
    np.testing.assert_allclose(bary, igl_mass_barycentric(V, F), rtol=1e-12)
    np.testing.assert_allclose(mixed, igl_mass_voronoi(V, F), rtol=1e-12)
    voronoi = np.zeros(len(V))
    np.add.at(voronoi, F.reshape(-1), voronoi_corner_areas(V, F).reshape(-1))
    np.testing.assert_allclose(circ, voronoi, rtol=1e-10, atol=1e-14)
    # the total is the surface area for all three
    assert abs(bary.sum() - face_areas(V, F).sum()) < 1e-10
    assert abs(mixed.sum() - face_areas(V, F).sum()) < 1e-10


def test_mixed_changes_only_vertex_areas(torus_mesh):
    circ = stokes.Calculus(torus_mesh)
    mixed = stokes.Calculus(torus_mesh, dual="mixed")
    assert abs(circ.operator("star1") - mixed.operator("star1")).max() == 0
    assert abs(circ.operator("laplacian") - mixed.operator("laplacian")).max() == 0


def test_d_and_cells_agree():
    V, F = bumpy_sphere()
    calc = stokes.Calculus(stokes.Mesh(V, F))
    E = calc.cells(1)
    assert E.dtype == np.int64 and (E[:, 0] < E[:, 1]).all()
    d0 = calc.operator("d0").toarray()
    expect = np.zeros_like(d0)
    expect[np.arange(len(E)), E[:, 0]] = -1
    expect[np.arange(len(E)), E[:, 1]] = 1
    assert (d0 == expect).all()
    d1 = calc.operator("d1")
    assert abs(d1 @ calc.operator("d0")).max() == 0
    assert calc.operator_cells("star1") == ({"degree": 1, "dual": True}, {"degree": 1, "dual": False})
    # every listed name builds on a triangle surface (the degree families for k = 0..2)
    for name in stokes.OPERATOR_NAMES:
        if name.startswith("wedge"):
            assert calc.operator(name, form=np.ones(len(E))).shape[0] > 0
            continue
        ks = range(3) if "k" in name else [None]
        for k in ks:
            op = name.replace("k", str(k)) if k is not None else name
            if (op.startswith("d") and k == 2) or op == "codiff0":
                continue
            assert calc.operator(op).nnz > 0, op


def test_eigsh_on_the_exported_pencil_agrees():
    V, F = bumpy_sphere()
    mesh = stokes.Mesh(V, F)
    L = stokes.Calculus(mesh).operator("laplacian")
    M = stokes.Calculus(mesh, dual="mixed").operator("mass")
    k = 12
    ref = np.sort(spla.eigsh(L, k=k, M=M, sigma=-1e-3, which="LM")[0])
    values, vectors = stokes.eigenpairs(mesh, k=k)
    assert values.shape == (k,) and vectors.shape == (len(V), k)
    assert abs(values[0]) < 1e-8
    np.testing.assert_allclose(values[1:], ref[1:], rtol=1e-7)
    # M-orthonormal eigenvectors of the same pencil
    np.testing.assert_allclose(vectors.T @ (M @ vectors), np.eye(k), atol=1e-8)
    res = L @ vectors - (M @ vectors) * values
    assert np.abs(res).max() < 1e-6 * max(1.0, values.max())


def test_homology():
    h = stokes.homology(stokes.Mesh(*klein_bottle()))
    assert h["betti"] == [1, 1, 0] and h["torsion"] == [[], [2], []]
    h = stokes.homology(stokes.Mesh(*torus()))
    assert h["betti"] == [1, 2, 1] and h["torsion"] == [[], [], []]
    assert stokes.homology(stokes.Mesh(*cube_tets()))["betti"] == [1, 0, 0, 0]
    # a solid torus of voxels: b = (1, 1, 0, 0); a square annulus of pixels: (1, 1, 0)
    z, y, x = np.mgrid[0:6, 0:12, 0:12]
    ring = (np.abs(x - 5.5) < 5) & (np.abs(y - 5.5) < 5) & ~((np.abs(x - 5.5) < 2) & (np.abs(y - 5.5) < 2))
    ring &= (z > 0) & (z < 5)
    assert stokes.volume(ring).homology()["betti"] == [1, 1, 0, 0]
    assert stokes.volume(ring[2]).homology()["betti"] == [1, 1, 0]


def test_info_keys():
    i = stokes.info(stokes.Mesh(*torus()))
    assert i["kind"] == "triangle surface" and i["euler_characteristic"] == 0
    assert i["manifold"] and i["orientable"] and i["boundary_loops"] == 0 and i["problems"] == []
    k = stokes.info(stokes.Mesh(*klein_bottle()))
    assert k["orientable"] is False
    t = stokes.info(stokes.Mesh(*cube_tets(2)))
    assert t["kind"] == "tetrahedral" and t["cells"][3] == 48 and t["boundary_loops"] is None


def test_homology_generators_are_closed_loops():
    V, F = torus()
    loops = stokes.homology_generators(stokes.Mesh(V, F))
    assert len(loops) == 2
    edges = {tuple(sorted(e)) for f in F for e in ((f[0], f[1]), (f[1], f[2]), (f[2], f[0]))}
    for loop in loops:
        assert loop[0] == loop[-1]
        assert all(tuple(sorted((a, b))) in edges for a, b in zip(loop[:-1], loop[1:]))


@pytest.mark.parametrize("jitter", [0.0, 1.0])
def test_harmonic_basis(jitter):
    V, F = torus(jitter=jitter, seed=5)
    mesh = stokes.Mesh(V, F)
    r = stokes.harmonic_basis(mesh, full_output=True)
    H = r["basis"]
    calc = stokes.Calculus(mesh, dual=r["dual"])
    star1 = calc.operator("star1").diagonal()
    if (stokes.Calculus(mesh).operator("star1").diagonal() <= 0).any():
        assert r["dual"] == "barycentric"
    assert H.shape == (2, calc.num_cells(1))
    scale = np.abs(H).max()
    assert np.abs(calc.operator("d1") @ H.T).max() < 1e-9 * scale
    assert np.abs(calc.operator("d0").T @ (star1[:, None] * H.T)).max() < 1e-9 * scale * star1.max()
    assert np.linalg.matrix_rank(H, tol=1e-6 * scale) == 2


def test_hodge_decomposition():
    V, F = torus(jitter=1.0, seed=2)
    mesh = stokes.Mesh(V, F)
    rng = np.random.default_rng(0)
    calc = stokes.Calculus(mesh, dual="barycentric")
    omega = rng.standard_normal(calc.num_cells(1))
    h = stokes.hodge_decomposition(mesh, omega, dual="barycentric")
    np.testing.assert_allclose(h["exact"] + h["coexact"] + h["harmonic"], omega, atol=1e-9)
    np.testing.assert_allclose(h["exact"], calc.operator("d0") @ h["potential"], atol=1e-9)
    s1 = calc.operator("star1").diagonal()
    ip = lambda a, b: a @ (s1 * b)  # noqa: E731
    n2 = ip(omega, omega)
    for a, b in (("exact", "coexact"), ("exact", "harmonic"), ("coexact", "harmonic")):
        assert abs(ip(h[a], h[b])) < 1e-9 * n2
    assert np.abs(calc.operator("d1") @ h["harmonic"]).max() < 1e-9


def test_denoise_gains_8_db():
    rng = np.random.default_rng(2024)
    y, x = np.mgrid[0:64, 0:64]
    clean = 0.2 + 0.6 * ((x - 20) ** 2 + (y - 24) ** 2 < 15**2) + 0.15 * ((x > 38) & (y > 30))
    clean = np.clip(clean, 0, 1)
    noisy = clean + 0.1 * rng.standard_normal(clean.shape)
    u, v = stokes.denoise(noisy)
    assert u.shape == noisy.shape and u.dtype == np.float64 and v.shape == (64, 64)
    psnr = lambda a: 10 * np.log10(1 / np.mean((a - clean) ** 2))  # noqa: E731
    assert psnr(u) - psnr(noisy) >= 8.0
    # v marks the discontinuities: low along the disk's rim, about 1 in flat parts
    r = np.hypot(x - 20, y - 24)
    rim, flat = np.abs(r - 15) < 1, (r > 18) & (x < 36)
    assert v[flat].mean() > 0.8 and v[rim].mean() < 0.6


def test_denoise_colour_and_mask():
    rng = np.random.default_rng(1)
    img = np.clip(0.5 + 0.05 * rng.standard_normal((24, 20, 3)), 0, 1)
    mask = np.ones((24, 20), bool)
    mask[8:12, 8:12] = False
    u, v = stokes.denoise(img, mask=mask, eps=(1.0, 0.5))
    assert u.shape == (24, 20, 3) and np.isfinite(u).all()
    assert np.abs(u[8:12, 8:12] - 0.5).max() < 0.1  # filled in from the surroundings


def test_cross_field_has_the_prescribed_indices():
    V, F = icosphere(2)
    mesh = stokes.Mesh(V, F)
    corners = np.array([[a, b, c] for a in (-1, 1) for b in (-1, 1) for c in (-1, 1)]) / 3**0.5
    cones = sorted({int(np.argmax(V @ c)) for c in corners})
    assert len(cones) == 8
    for method in ("flat-metric", "trivial-connection"):
        r = stokes.cross_field(mesh, singularities={v: 1 for v in cones}, method=method)
        got = sorted((s["vertex"], s["index"]) for s in r["singularities"])
        assert got == [(v, 1) for v in cones], method
        assert r["index_sum"] == r["n_chi"] == 8
        vec = r["vectors"]
        assert vec.shape == (len(F), 3)
        np.testing.assert_allclose(np.linalg.norm(vec, axis=1), 1, atol=1e-9)
        normals = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
        assert np.abs(np.einsum("ij,ij->i", vec, normals)).max() < 1e-9
    # another prescription: four half-turn (+2) cones at the corners of a tetrahedron
    tet = sorted({int(np.argmax(V @ c)) for c in corners[[0, 3, 5, 6]]})
    r = stokes.cross_field(mesh, singularities={v: 2 for v in tet}, method="trivial-connection")
    assert sorted((s["vertex"], s["index"]) for s in r["singularities"]) == [(v, 2) for v in tet]
    smooth = stokes.cross_field(mesh)
    assert smooth["index_sum"] == 8


def test_ricci_flow_flattens_a_torus():
    V, F = torus(jitter=0.5, seed=4)
    r = stokes.ricci_flow(stokes.Mesh(V, F))
    assert r["converged"] and r["max_curvature_error"] < 1e-9
    assert r["u"].shape == (len(V),) and r["uv"].shape == (r["layout_faces"].shape[0], 3, 2)
    stopped = stokes.ricci_flow(stokes.Mesh(V, F), max_iterations=1)
    assert stopped["converged"] is False and stopped["u"] is None


def test_mesh_denoise_keeps_faces():
    V, F = icosphere(2)
    rng = np.random.default_rng(0)
    noisy = V + 0.01 * rng.standard_normal(V.shape)
    out = stokes.mesh_denoise(stokes.Mesh(noisy, F))
    assert (out.faces == F).all()
    err = lambda P: np.abs(np.linalg.norm(P, axis=1) - 1).mean()  # noqa: E731
    assert err(out.vertices) < err(noisy)


def test_arrays_round_trip(tmp_path):
    V, F = torus()
    m = stokes.Mesh(V.astype(np.float32), F.astype(np.int32))  # lossless conversions
    assert m.vertices.dtype == np.float64 and m.faces.dtype == np.int64
    assert (m.faces == F).all()
    path = tmp_path / "t.obj"
    m.write(path)
    back = stokes.read_mesh(path)
    assert (back.faces == F).all() and np.allclose(back.vertices, V.astype(np.float32))


def test_threads_run_in_parallel_safely():
    from concurrent.futures import ThreadPoolExecutor

    meshes = [stokes.Mesh(*torus(n=16 + i, m=8)) for i in range(4)]
    with ThreadPoolExecutor(4) as pool:
        out = list(pool.map(lambda m: stokes.homology(m)["betti"], meshes))
    assert out == [[1, 2, 1]] * 4


# --- every bad input raises StokesError ---------------------------------------------------


def bad_cases():
    V, F = torus(n=8, m=6)
    mesh = stokes.Mesh(V, F)
    tets = stokes.Mesh(*cube_tets(1))
    calc = stokes.Calculus(mesh)
    img = np.full((8, 8), 0.5)
    nan_img = img.copy()
    nan_img[3, 4] = np.nan
    inf_img = img.copy()
    inf_img[1, 2] = np.inf
    F_out = F.copy()
    F_out[5, 1] = len(V)
    F_neg = F.copy()
    F_neg[2, 0] = -1
    return {
        "missing file": lambda: stokes.read_mesh("/nonexistent/bunny.obj"),
        "unknown extension": lambda: stokes.read_mesh(__file__),
        "path of a wrong type": lambda: stokes.read_mesh(3.5),
        "unknown operator": lambda: calc.operator("laplacian7"),
        "operator name not a string": lambda: calc.operator(3),
        "form for a non-form operator": lambda: calc.operator("d0", form=np.ones(3)),
        "form of the wrong length": lambda: calc.operator("wedge11", form=np.ones(3)),
        "wedge without form": lambda: calc.operator("wedge01"),
        "degree out of range": lambda: calc.operator("d2"),
        "cells degree": lambda: calc.cells(3),
        "cells degree negative": lambda: calc.cells(-1),
        "unknown dual": lambda: stokes.Calculus(mesh, dual="voronoi"),
        "weights without weighted": lambda: stokes.Calculus(mesh, weights=np.zeros(len(V))),
        "weights of the wrong length": lambda: stokes.Calculus(mesh, dual="weighted", weights=[0.0]),
        "intrinsic on tets": lambda: stokes.Calculus(tets, dual="intrinsic-delaunay"),
        "intrinsic non-vertex operator": lambda: stokes.Calculus(mesh, dual="intrinsic-delaunay").operator("d0"),
        "calculus of a list": lambda: stokes.Calculus([1, 2]),
        "face index out of range": lambda: stokes.Mesh(V, F_out),
        "negative face index": lambda: stokes.Mesh(V, F_neg),
        "float faces": lambda: stokes.Mesh(V, F.astype(float)),
        "bool faces": lambda: stokes.Mesh(V, F > 0),
        "vertices (n, 2)": lambda: stokes.Mesh(V[:, :2], F),
        "vertices 1-D": lambda: stokes.Mesh(V.reshape(-1), F),
        "complex vertices": lambda: stokes.Mesh(V.astype(complex), F),
        "string vertices": lambda: stokes.Mesh("abc", F),
        "ragged faces": lambda: stokes.Mesh(V, [[0, 1, 2], [0, 1]]),
        "faces 1-D": lambda: stokes.Mesh(V, F.reshape(-1)),
        "NaN vertex": lambda: stokes.Mesh(np.where(np.arange(len(V))[:, None] == 3, np.nan, V), F),
        "unknown kind": lambda: stokes.Mesh(V, F, kind="hexahedra"),
        "two-vertex faces": lambda: stokes.Mesh(V, F[:, :2], kind="polygons"),
        "uint64 overflow": lambda: stokes.Mesh(V, np.full((2, 3), 2**64 - 1, dtype=np.uint64)),
        "NaN in denoise": lambda: stokes.denoise(nan_img),
        "infinity in denoise": lambda: stokes.denoise(inf_img),
        "denoise 1-D": lambda: stokes.denoise(np.zeros(5)),
        "denoise 2 channels": lambda: stokes.denoise(np.zeros((4, 4, 2))),
        "denoise string": lambda: stokes.denoise("image.png"),
        "denoise negative alpha": lambda: stokes.denoise(img, alpha=-1),
        "denoise negative eps": lambda: stokes.denoise(img, eps=(1.0, -0.5)),
        "denoise increasing lam": lambda: stokes.denoise(img, lam=(0.01, 0.1)),
        "denoise mask shape": lambda: stokes.denoise(img, mask=np.ones((3, 3))),
        "denoise lam not a number": lambda: stokes.denoise(img, lam="x"),
        "eigenpairs k too large": lambda: stokes.eigenpairs(mesh, k=10**6),
        "eigenpairs k zero": lambda: stokes.eigenpairs(mesh, k=0),
        "eigenpairs k string": lambda: stokes.eigenpairs(mesh, k="ten"),
        "eigenpairs degree 2": lambda: stokes.eigenpairs(mesh, degree=2),
        "eigenpairs mixed degree 1": lambda: stokes.eigenpairs(mesh, degree=1, dual="mixed"),
        "homology of a string": lambda: stokes.homology("bunny.obj"),
        "generators of tets": lambda: stokes.homology_generators(tets),
        "hodge wrong length": lambda: stokes.hodge_decomposition(mesh, np.ones(3)),
        "hodge NaN": lambda: stokes.hodge_decomposition(mesh, np.full(calc.num_cells(1), np.nan)),
        "harmonic unknown dual": lambda: stokes.harmonic_basis(mesh, dual="hot"),
        "ricci cone vertex out of range": lambda: stokes.ricci_flow(mesh, cones={10**6: 1}),
        "ricci negative vertex": lambda: stokes.ricci_flow(mesh, cones={-1: 1}),
        "ricci cones not a dict": lambda: stokes.ricci_flow(mesh, cones=5),
        "ricci unknown scheme": lambda: stokes.ricci_flow(mesh, scheme="euclid"),
        "ricci Gauss-Bonnet": lambda: stokes.ricci_flow(stokes.Mesh(*icosphere(1))),
        "ricci on tets": lambda: stokes.ricci_flow(tets),
        "cross field vertex out of range": lambda: stokes.cross_field(mesh, singularities={10**6: 1}),
        "cross field unknown method": lambda: stokes.cross_field(mesh, singularities={0: 1}, method="x"),
        "cross field index not an integer": lambda: stokes.cross_field(mesh, singularities={0: 0.5}),
        "cross field n = 0": lambda: stokes.cross_field(mesh, n=0),
        "cross field Poincaré–Hopf": lambda: stokes.cross_field(stokes.Mesh(*icosphere(1)), singularities={0: 1}),
        "mesh_denoise of tets": lambda: stokes.mesh_denoise(tets),
        "volume 1-D": lambda: stokes.volume(np.ones(4)),
        "volume empty": lambda: stokes.volume(np.zeros((3, 3, 3), bool)).homology(),
        "volume of strings": lambda: stokes.volume(np.array([["a", "b"], ["c", "d"]])),
        "info of None": lambda: stokes.info(None),
    }


@pytest.mark.parametrize("case", list(bad_cases()))
def test_bad_input_raises_stokes_error(case):
    f = bad_cases()[case]
    with pytest.raises(stokes.StokesError) as e:
        f()
    assert isinstance(e.value, ValueError)
    assert str(e.value)  # carries a message


def test_error_messages_name_the_offender():
    V, F = torus(n=8, m=6)
    F[5, 1] = 999
    with pytest.raises(stokes.StokesError, match="999"):
        stokes.Mesh(V, F)
    with pytest.raises(stokes.StokesError, match="nonexistent"):
        stokes.read_mesh("/nonexistent/bunny.obj")
    img = np.full((8, 8), 0.5)
    img[3, 4] = np.nan
    with pytest.raises(stokes.StokesError, match="NaN"):
        stokes.denoise(img)


# --- the same matrices as `stokes operator` writes ----------------------------------------


def cli_binary():
    import os
    import pathlib

    if os.environ.get("STOKES_CLI"):
        return os.environ["STOKES_CLI"]
    root = pathlib.Path(__file__).resolve().parents[3]
    for profile in ("debug", "release"):
        p = root / "target" / profile / "stokes"
        if p.exists():
            return str(p)
    return None


@pytest.mark.skipif(cli_binary() is None, reason="no stokes binary (cargo build -p stokes-cli, or STOKES_CLI)")
@pytest.mark.parametrize("dual", ["circumcentric", "barycentric", "mixed"])
def test_operators_equal_the_cli_matrix_market_files(tmp_path, dual):
    import subprocess

    import scipy.io

    V, F = torus(n=10, m=6, jitter=1.0, seed=7)
    path = tmp_path / "t.obj"
    stokes.Mesh(V, F).write(path)
    mesh = stokes.read_mesh(path)  # the positions as the CLI reads them
    calc = stokes.Calculus(mesh, dual=dual)
    names = ["mass", "star0", "star0-inv"]
    if dual != "mixed":
        names += ["laplacian", "d0", "d1", "star1", "star2-inv", "codiff1", "hodge-laplacian1", "divergence", "curl", "m01", "dual-d0"]
    for name in names:
        out = tmp_path / f"{name}.mtx"
        cells = tmp_path / f"{name}.cells"
        subprocess.run(
            [cli_binary(), "--quiet", "operator", "--mesh", str(path), "--op", name, "--dual", dual, "--out", str(out), "--cells", str(cells)],
            check=True,
        )
        ref = sp.csc_matrix(scipy.io.mmread(out))
        A = calc.operator(name)
        assert A.shape == ref.shape and abs(A - ref).max() == 0, name
        rows, _ = calc.operator_cells(name)
        listed = [line.split() for line in cells.read_text().splitlines() if line and not line.startswith("#")]
        got = calc.cells(rows["degree"]).tolist()
        assert [list(map(int, c)) for c in listed[: len(got)]] == got, name


def test_the_other_duals():
    V, F = bumpy_sphere()
    mesh = stokes.Mesh(V, F)
    circ = stokes.Calculus(mesh)
    # the power dual of zero weights is the Voronoi (circumcentric) dual
    zero = stokes.Calculus(mesh, dual="weighted", weights=np.zeros(len(V)))
    for name in ("star1", "laplacian", "star0"):
        assert abs(zero.operator(name) - circ.operator(name)).max() < 1e-10 * abs(circ.operator(name)).max()
    # intrinsic Delaunay: a Laplacian with non-positive off-diagonal entries (Bobenko &
    # Springborn), the same as the circumcentric one where no edge flipped
    idt = stokes.Calculus(mesh, dual="intrinsic-delaunay")
    L = idt.operator("laplacian").tocoo()
    assert (L.data[L.row != L.col] <= 1e-12).all()
    assert np.abs(L @ np.ones(len(V))).max() < 1e-10
    if idt.report["flips"] == 0:
        assert abs(L - circ.operator("laplacian")).max() < 1e-10
    # HOT: no more negative ⋆₁ entries than before
    hot = stokes.Calculus(mesh, dual="hot")
    r = hot.report
    assert r["negative_star1_after"] <= r["negative_star1_before"]
    assert (hot.operator("star1").diagonal() > 0).sum() >= (circ.operator("star1").diagonal() > 0).sum()

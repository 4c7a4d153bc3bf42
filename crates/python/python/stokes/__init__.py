"""stokes: discrete exterior calculus on meshes, images and volumes, from numpy and scipy.

Arrays go in and come out as numpy arrays (vertices ``(n, 3)`` float64, cells int64, in file
order); operators come out as ``scipy.sparse.csc_matrix``, the exact matrices that
``stokes operator`` writes. The heavy work runs in Rust with the GIL released, so threads
(``concurrent.futures.ThreadPoolExecutor``) run in parallel.

Every bad input raises :class:`StokesError` (a subclass of ``ValueError``) carrying the
library's message, which names the offending element (a vertex, an edge ``(a, b)``, a face,
a pixel).

Conventions (as in the Rust crates): edges are oriented from the lower to the higher vertex
index, ∂[a, b] = b − a; faces are oriented by their vertex loop; d_k = ∂_{k+1}ᵀ; the Hodge
star ⋆_k = diag(|⋆σ| / |σ|) maps primal k-forms to dual (n−k)-forms; the bare Laplacian
``laplacian`` is L = d₀ᵀ ⋆₁ d₀, positive semidefinite, *without* the ⋆₀⁻¹ (libigl's
``cotmatrix`` is −L); Δ_k = dδ + δd is positive semidefinite.

References: A. N. Hirani, *Discrete Exterior Calculus*, PhD thesis, Caltech, 2003;
M. Desbrun, A. N. Hirani, M. Leok, J. E. Marsden, *Discrete exterior calculus*, 2005;
K. Crane, F. de Goes, M. Desbrun, P. Schröder, *Digital geometry processing with discrete
exterior calculus*, SIGGRAPH course, 2013.
"""

from __future__ import annotations

import functools
import operator as _operator
import os

import numpy as np
import scipy.sparse as _sparse

from . import _stokes
from ._stokes import StokesError

__all__ = [
    "StokesError",
    "Mesh",
    "read_mesh",
    "info",
    "Calculus",
    "OPERATOR_NAMES",
    "homology",
    "homology_generators",
    "harmonic_basis",
    "hodge_decomposition",
    "eigenpairs",
    "ricci_flow",
    "cross_field",
    "denoise",
    "mesh_denoise",
    "Volume",
    "volume",
]

__version__ = "0.1.0"

#: The operator names of ``stokes operator --list`` with their descriptions; ``k`` stands
#: for a degree digit (``d0``, ``star1``, ``star1-inv``, ``codiff2``, ``hodge-laplacian1``,
#: ``dual-d0``, ...). ``wedge01`` and ``wedge11`` need ``form=β``.
OPERATOR_NAMES = dict(_stokes.OPERATOR_NAMES)


# ---------------------------------------------------------------------------------------
# argument checking: everything a user can pass wrongly becomes a StokesError


def _guarded(f):
    """Re-raises what slipped past the checks (a TypeError from a conversion, ...) as a
    StokesError, so that bad input never surfaces as another exception type."""

    @functools.wraps(f)
    def wrapper(*args, **kwargs):
        try:
            return f(*args, **kwargs)
        except StokesError:
            raise
        except (TypeError, ValueError, IndexError, KeyError, OverflowError, AttributeError) as e:
            raise StokesError(f"{f.__name__}: {e}") from None

    return wrapper


def _array(x, what):
    try:
        return np.asarray(x)
    except Exception as e:  # ragged lists, objects numpy cannot read
        raise StokesError(f"{what}: not an array ({e})") from None


def _float_array(x, what, ndim=None):
    """float64 copy-free where possible; lossless conversions only (float16/32, integers up
    to 2**53); bool, complex, object and wider floats are refused."""
    a = _array(x, what)
    if ndim is not None and a.ndim not in (ndim if isinstance(ndim, tuple) else (ndim,)):
        raise StokesError(f"{what} must have {ndim} dimensions, got shape {a.shape}")
    k = a.dtype.kind
    if k == "f" and a.dtype.itemsize <= 8:
        return np.ascontiguousarray(a, dtype=np.float64)
    if k in "iu":
        if a.size and np.abs(a.astype(np.float64)).max() > 2.0**53:
            raise StokesError(f"{what}: integers beyond 2**53 do not convert to float64 exactly")
        return np.ascontiguousarray(a, dtype=np.float64)
    raise StokesError(f"{what} must be a real (float or integer) array, got dtype {a.dtype}")


def _index_array(x, what, ndim=2):
    """int64, from any integer dtype (values checked to fit); floats and bools are refused."""
    a = _array(x, what)
    if a.ndim != ndim:
        raise StokesError(f"{what} must have {ndim} dimensions, got shape {a.shape}")
    if a.dtype.kind not in "iu":
        raise StokesError(f"{what} must be an integer array, got dtype {a.dtype}")
    if a.dtype.kind == "u" and a.dtype.itemsize == 8 and a.size and a.max() > np.iinfo(np.int64).max:
        i = int(np.argmax(a.reshape(-1) > np.iinfo(np.int64).max))
        raise StokesError(f"{what}: index {a.reshape(-1)[i]} (entry {i}) is out of range")
    return np.ascontiguousarray(a, dtype=np.int64)


def _int(x, what):
    if isinstance(x, (bool, np.bool_)):
        raise StokesError(f"{what} must be an integer, got {x!r}")
    try:
        return _operator.index(x)
    except TypeError:
        raise StokesError(f"{what} must be an integer, got {x!r}") from None


def _nonneg(x, what):
    v = _int(x, what)
    if v < 0:
        raise StokesError(f"{what} must be non-negative, got {v}")
    return v


def _float(x, what):
    if isinstance(x, (bool, np.bool_)):
        raise StokesError(f"{what} must be a number, got {x!r}")
    try:
        return float(x)
    except (TypeError, ValueError):
        raise StokesError(f"{what} must be a number, got {x!r}") from None


def _floats(x, what):
    if np.isscalar(x):
        return [_float(x, what)]
    return [_float(v, what) for v in _array(x, what).reshape(-1).tolist()]


def _str(x, what):
    if not isinstance(x, str):
        raise StokesError(f"{what} must be a string, got {x!r}")
    return x


def _path(p):
    try:
        p = os.fspath(p)
    except TypeError:
        raise StokesError(f"a file path is a str or os.PathLike, got {p!r}") from None
    if isinstance(p, bytes):
        p = os.fsdecode(p)
    return p


def _vertex_map(d, what, value):
    """A {vertex: value} dict (or (vertex, value) pairs) as a list of pairs."""
    if d is None:
        return []
    items = d.items() if hasattr(d, "items") else d
    try:
        items = list(items)
    except TypeError:
        raise StokesError(f"{what} must be a dict {{vertex: value}}, got {d!r}") from None
    out = []
    for item in items:
        try:
            v, x = item
        except (TypeError, ValueError):
            raise StokesError(f"{what}: {item!r} is not a (vertex, value) pair") from None
        out.append((_int(v, f"{what}: vertex"), value(x, f"{what}[{v}]")))
    return out


def _handle(obj, what="the complex"):
    if isinstance(obj, (Mesh, Volume)):
        return obj._h
    raise StokesError(f"{what} must be a stokes.Mesh or a stokes.volume(...), got {type(obj).__name__}")


def _mesh_handle(obj, what="mesh"):
    if isinstance(obj, Mesh):
        return obj._h
    raise StokesError(f"{what} must be a stokes.Mesh, got {type(obj).__name__}")


# ---------------------------------------------------------------------------------------
# meshes


class Mesh:
    """A surface (triangles or polygons) or tetrahedral mesh, exactly as given or read:
    vertices and cells in file order, nothing merged, dropped or reoriented.

    ``Mesh(V, F)`` takes ``V`` of shape ``(n, 3)`` (any float or integer dtype, converted to
    float64 where that is exact) and ``F`` of shape ``(m, 3)`` triangles or ``(m, 4)``
    tetrahedra (any integer dtype); ``kind="polygons"`` reads an ``(m, k)`` array as
    k-gons (quads: ``kind="polygons"`` with ``k = 4``). Indices are 0-based; one out of range
    raises :class:`StokesError` naming the face.
    """

    __slots__ = ("_h",)

    @_guarded
    def __init__(self, vertices, faces, kind=None):
        v = _float_array(vertices, "vertices", ndim=2)
        f = _index_array(faces, "faces")
        if kind is None:
            kind = {3: "triangles", 4: "tetrahedra"}.get(f.shape[1], "polygons")
        kind = _str(kind, "kind")
        self._h = _stokes.MeshHandle.from_arrays(v, f, kind)

    @classmethod
    def _wrap(cls, handle):
        m = cls.__new__(cls)
        m._h = handle
        return m

    @property
    def vertices(self):
        """``(n, 3)`` float64 positions, in file order (a copy)."""
        return self._h.vertices()

    @property
    def faces(self):
        """``(m, 3)`` (or ``(m, k)``) int64 faces, or ``(m, 4)`` tetrahedra of a tetrahedral
        mesh, in file order (a copy); :class:`StokesError` for faces of mixed sizes (use
        :attr:`polygons`)."""
        return self._h.cells()

    @property
    def polygons(self):
        """The faces as a list of int64 arrays, whatever their sizes."""
        return self._h.polygons()

    @property
    def tetrahedral(self):
        """Whether the cells are tetrahedra."""
        return self._h.tetrahedral

    @property
    def num_vertices(self):
        return self._h.num_vertices

    @property
    def num_faces(self):
        """The number of faces (tetrahedra for a tetrahedral mesh)."""
        return self._h.num_cells

    @_guarded
    def write(self, path):
        """Writes the mesh (OBJ, PLY, OFF or MEDIT .mesh by the extension), atomically."""
        self._h.write(_path(path))

    @_guarded
    def with_vertices(self, vertices):
        """The same cells with new ``(n, 3)`` positions."""
        return Mesh._wrap(self._h.with_vertices(_float_array(vertices, "vertices", ndim=2)))

    def __repr__(self):
        what = "tetrahedra" if self.tetrahedral else "faces"
        return f"stokes.Mesh({self.num_vertices} vertices, {self.num_faces} {what})"


@_guarded
def read_mesh(path):
    """Reads a mesh file: OBJ, PLY (ascii or binary), OFF, MEDIT ``.mesh`` (the format from
    the extension), vertices and cells in file order. A missing or malformed file raises
    :class:`StokesError` naming the file (and the line)."""
    return Mesh._wrap(_stokes.MeshHandle.read(_path(path)))


@_guarded
def info(complex):
    """What a mesh or a volume is, topologically: a dict with the keys of
    ``stokes info --json`` (``kind``, ``dimension``, ``cells``, ``euler_characteristic``,
    ``orientable``, ``consistently_oriented``, ``manifold``, ``components``,
    ``boundary_loops``, ``boundary_loop_lengths``, ``boundary_facets``,
    ``unreferenced_vertices``, ``faces_set_aside``, ``problems``; for volumes ``size``,
    ``voxels`` and the ``surface`` of the voxel set). χ = Σ (−1)ᵏ nₖ counts every vertex,
    unreferenced ones included."""
    return _stokes.info(_handle(complex))


# ---------------------------------------------------------------------------------------
# volumes


class Volume:
    """A 2-D (pixels) or 3-D (voxels) binary set as a cubical complex: the closure of the
    set unit squares or cubes. Array axes are C order, the last axis x: ``a[y, x]``,
    ``a[z, y, x]`` (scikit-image's convention)."""

    __slots__ = ("_h",)

    @_guarded
    def __init__(self, array):
        a = _array(array, "volume")
        if a.ndim not in (2, 3):
            raise StokesError(f"a volume is a 2-D or 3-D array, got shape {a.shape}")
        if a.dtype.kind not in "biuf":
            raise StokesError(f"a volume is a boolean or numeric array, got dtype {a.dtype}")
        if a.dtype.kind == "f" and not np.isfinite(a).all():
            i = int(np.argmax(~np.isfinite(a).reshape(-1)))
            raise StokesError(f"volume: entry {np.unravel_index(i, a.shape)} is not finite")
        mask = np.ascontiguousarray((a != 0).reshape(-1))
        self._h = _stokes.VolumeHandle(list(a.shape), mask)

    @property
    def shape(self):
        return tuple(self._h.shape)

    @property
    def count(self):
        """The number of set pixels or voxels."""
        return self._h.count

    def homology(self):
        """Integer homology of the cubical complex (see :func:`homology`)."""
        return homology(self)

    def info(self):
        """See :func:`info`."""
        return info(self)

    def __repr__(self):
        return f"stokes.volume(shape={self.shape}, {self.count} set)"


def volume(array):
    """A numpy boolean (or 0/non-0 numeric) 2-D or 3-D array as a :class:`Volume`: every
    non-zero entry is a set pixel or voxel."""
    return Volume(array)


# ---------------------------------------------------------------------------------------
# the calculus


class Calculus:
    """The operators of discrete exterior calculus on a mesh or a volume.

    ``dual`` chooses the dual structure the Hodge stars come from, as ``stokes operator
    --dual``: ``"circumcentric"`` (Voronoi dual, signed volumes, cotangent weights; the
    default), ``"barycentric"`` (lumped mass, always positive), ``"mixed"`` (mixed Voronoi
    vertex areas, Meyer, Desbrun, Schröder, Barr 2003: changes only ``star0``,
    ``star0-inv`` and ``mass``; everything else is circumcentric), ``"weighted"`` (the power
    dual of ``weights``, one per vertex, power distance |x − pᵢ|² − wᵢ; de Goes, Memari,
    Mullen, Desbrun 2014), ``"intrinsic-delaunay"`` (the circumcentric dual of the intrinsic
    Delaunay triangulation, Bobenko & Springborn 2007, optionally ``mollify=ε``, Sharp & Crane
    2020; vertex-indexed operators only) and ``"hot"`` (Hodge-optimised weights, Mullen,
    Memari, de Goes, Desbrun 2011; triangle surfaces).
    """

    __slots__ = ("_h",)

    @_guarded
    def __init__(self, complex, dual="circumcentric", weights=None, mollify=None):
        h = _handle(complex)
        w = None if weights is None else _floats(weights, "weights")
        eps = None if mollify is None else _float(mollify, "mollify")
        self._h = _stokes.CalculusHandle(h, _str(dual, "dual"), w, eps)

    @_guarded
    def operator(self, name, form=None):
        """The operator called ``name`` (any of :data:`OPERATOR_NAMES`, ``k`` a degree
        digit) as a ``scipy.sparse.csc_matrix``: exactly the matrix ``stokes operator --op
        name`` writes, rows and columns indexed by the cells of :meth:`cells` (dual
        (n−k)-forms by the primal k-cells). Sign and scale conventions:

        - ``dk`` = ∂_{k+1}ᵀ, entries ±1; ``dual-dk`` = (−1)^{n−k} ∂_{n−k};
        - ``stark`` = diag(|⋆σ|/|σ|) (circumcentric: may be negative on obtuse meshes);
          ``stark-inv`` its inverse;
        - ``codiffk`` δ_k = ⋆_{k−1}⁻¹ d_{k−1}ᵀ ⋆_k; ``hodge-laplaciank`` Δ_k = dδ + δd
          (positive semidefinite);
        - ``laplacian`` L = d₀ᵀ ⋆₁ d₀: on triangles Lᵢⱼ = −½(cot αᵢⱼ + cot βᵢⱼ),
          Lᵢᵢ = −Σⱼ Lᵢⱼ (Pinkall & Polthier 1993; libigl's ``cotmatrix`` is −L);
        - ``mass`` ⋆₀ (vertex areas); ``gradient`` d₀; ``divergence`` −δ₁; ``curl`` ⋆₂d₁;
          ``m01`` ½|d₀|; ``whitney-mass1`` the Galerkin 1-form mass ∫ Wₐ·W_b;
        - ``wedge01``/``wedge11`` α ↦ α ∧ β for the primal 1-form ``form=β`` (one value
          per edge).
        """
        name = _str(name, "name")
        beta = None if form is None else _floats(form, "form")
        (m, n), r, c, v, _, _ = self._h.operator(name, beta)
        return _sparse.csc_matrix((v, (r, c)), shape=(m, n))

    @_guarded
    def operator_cells(self, name, form=None):
        """What indexes the rows and the columns of :meth:`operator`: two dicts
        ``{"degree": k, "dual": bool}`` (a dual form is indexed by the primal cells of
        degree ``degree``)."""
        beta = None if form is None else _floats(form, "form")
        _, _, _, _, rows, cols = self._h.operator(_str(name, "name"), beta)
        return rows, cols

    @_guarded
    def cells(self, k):
        """The k-cells as int64 vertex indices in their orientation (the rows of
        ``stokes operator --cells``): ``(num_cells, k + 1)`` for simplices, ``(num_cells,
        4)`` for squares, a list of arrays for polygons of mixed sizes. Edges are
        ``[low, high]``, in lexicographic order on meshes."""
        return self._h.cells(_int(k, "k"))

    def num_cells(self, k):
        """The number of k-cells (0 above the dimension)."""
        return self._h.num_cells(_nonneg(k, "k"))

    @property
    def dim(self):
        """The dimension n of the complex."""
        return self._h.dim

    @property
    def dual(self):
        return self._h.dual

    @property
    def report(self):
        """What building the dual reported: for ``"hot"`` the negative ⋆₁ entries before
        and after, the smallest ⋆₁, iterations, convergence; for ``"intrinsic-delaunay"`` the
        flips and the mollification δ. Empty otherwise."""
        return self._h.report()

    def __repr__(self):
        return f"stokes.Calculus(dim={self.dim}, dual={self.dual!r})"


# ---------------------------------------------------------------------------------------
# topology


@_guarded
def homology(complex):
    """Integer homology H_k(C; Z) in every degree, by the Smith normal form of the boundary
    matrices after reduction (Munkres, *Elements of Algebraic Topology*, 1984): a dict with
    ``betti`` (b_k = n_k − rank ∂_k − rank ∂_{k+1}), ``torsion`` (per degree the invariant
    factors > 1; the Klein bottle gives ``[[], [2], []]``) and ``euler_characteristic``.
    Takes surface meshes, tetrahedral meshes and volumes."""
    return _stokes.homology(_handle(complex))


@_guarded
def homology_generators(mesh):
    """A basis of H₁ of a surface mesh as closed vertex loops, by tree–cotree (Eppstein 2003;
    Erickson & Whittlesey 2005): 2g loops on a closed orientable genus-g surface. Each loop
    is an int64 array v₀, v₁, …, v₀ (first vertex repeated at the end)."""
    return _stokes.homology_generators(_mesh_handle(mesh))


@_guarded
def harmonic_basis(complex, dual="auto", seed=1, random=False, full_output=False):
    """A basis of the harmonic 1-forms: a ``(k, num_edges)`` float64 array whose rows h have
    d₁h = 0 and δ₁h = ⋆₀⁻¹d₀ᵀ⋆₁h = 0, in the edge order and orientation of
    ``Calculus(mesh).cells(1)`` and ``operator("d1")``; k = b₁.

    On a closed orientable surface the basis is the harmonic part of the closed forms dual to
    the tree–cotree loops (as ``stokes harmonic``); otherwise the ⋆₁-orthonormalised harmonic
    parts of random forms (``seed``; ``random=True`` forces this). ``dual="auto"`` uses the
    circumcentric ⋆₁ where it is positive and the barycentric one (always positive)
    where some circumcentric entry is not; ``"circumcentric"`` or ``"barycentric"`` force
    one. ``full_output=True`` returns a dict with ``basis``, ``dual``, ``method``,
    ``closed_residual`` and ``coclosed_residual``. Crane, de Goes, Desbrun, Schröder 2013."""
    r = _stokes.harmonic_basis(_handle(complex), _str(dual, "dual"), _nonneg(seed, "seed"), bool(random))
    return r if full_output else r["basis"]


@_guarded
def hodge_decomposition(complex, omega, dual="auto"):
    """The Hodge decomposition of a primal 1-form ω (one value per edge, in the order of
    ``cells(1)``): ω = dη + δΩ + h with the three parts ⋆₁-orthogonal, d₁h = 0 and δ₁h = 0.
    Returns a dict with the edge arrays ``exact`` (dη), ``coexact`` (δΩ = ⋆₁⁻¹d₁ᵀ⋆₂Ω),
    ``harmonic`` (h), the ``potential`` η (per vertex, ⋆₀-weighted mean zero per component),
    the ``copotential`` Ω (per face) and the ``dual`` used (as in :func:`harmonic_basis`).
    Crane, de Goes, Desbrun, Schröder 2013."""
    w = _float_array(omega, "omega", ndim=1)
    return _stokes.hodge_decomposition(_handle(complex), w, _str(dual, "dual"))


# ---------------------------------------------------------------------------------------
# spectra


@_guarded
def eigenpairs(complex, k=20, degree=0, dual=None, full_output=False):
    """The k smallest eigenpairs of the Laplace–Beltrami operator (``degree=0``) or of the
    Hodge Laplacian on 1-forms (``degree=1``), by shift-invert Krylov–Schur (Stewart 2001).

    degree 0: L φ = λ M φ with L = d₀ᵀ⋆₁d₀ (``operator("laplacian")``) and M the mixed
    Voronoi areas (``Calculus(mesh, dual="mixed").operator("mass")``) by default, or the
    ⋆₀ of ``dual`` ("circumcentric", "barycentric", "hot"); the constants of every component
    are deflated. degree 1: (⋆₁Δ₁) x = λ ⋆₁ x. Returns ``(values, vectors)``: values ``(k,)``
    ascending, the kernel's zeros included; vectors ``(n, k)``, M-orthonormal (φᵀMφ = I).
    ``full_output=True`` returns a dict also holding ``dual``, ``residuals``, ``shift``,
    ``solves`` and ``restarts``. Reuter, Wolter, Peinecke 2006 (Shape-DNA)."""
    d = None if dual is None else _str(dual, "dual")
    degree = _int(degree, "degree")
    if degree not in (0, 1):
        raise StokesError(f"degree must be 0 (functions) or 1 (1-forms), got {degree}")
    r = _stokes.eigenpairs(_handle(complex), _nonneg(k, "k"), degree, d)
    return r if full_output else (r["values"], r["vectors"])


# ---------------------------------------------------------------------------------------
# fields


@_guarded
def ricci_flow(
    mesh,
    cones=None,
    angles=None,
    scheme="yamabe",
    boundary="fixed",
    tolerance=1e-10,
    max_iterations=50,
    flips=True,
):
    """Discrete Ricci flow to prescribed cone curvatures: Newton's method with Armijo line
    search on the convex discrete conformal energy, lengths ℓᵢⱼ = e^{(uᵢ+uⱼ)/2} ℓ⁰ᵢⱼ
    (``scheme="yamabe"``; "tangential" and "inversive" circle patterns), with Ptolemy flips
    keeping the triangulation Delaunay (Springborn, Schröder, Pinkall 2008; Jin, Kim, Luo, Gu
    2008; Gillespie, Springborn, Crane 2021).

    ``cones={vertex: λ}`` sets target angle defects K̄ = λπ/2 (quarter turns, as ``stokes
    ricci --cones``), ``angles={vertex: radians}`` in radians; every other interior vertex is
    flat (K̄ = 0). Gauss–Bonnet: Σ K̄ = 2πχ on a closed surface. ``boundary="fixed"`` keeps the
    boundary lengths (u = 0 there), ``"geodesic"`` frees them. Returns a dict: ``converged``,
    ``u`` (per vertex), ``iterations``, ``max_curvature_error`` (max |K − K̄|), ``energy``,
    ``flips``, ``layout_faces`` ``(m, 3)`` and ``uv`` ``(m, 3, 2)`` (the flat layout by corner,
    the surface cut open along a tree). At the iteration cap ``converged`` is False and ``u``
    and ``uv`` are None (with ``tolerance`` and the ``limiting_face``)."""
    c = _vertex_map(cones, "cones", _float)
    a = _vertex_map(angles, "angles", _float)
    return _stokes.ricci_flow(
        _mesh_handle(mesh),
        c,
        a,
        _str(scheme, "scheme"),
        _str(boundary, "boundary"),
        _float(tolerance, "tolerance"),
        _nonneg(max_iterations, "max_iterations"),
        bool(flips),
    )


@_guarded
def cross_field(mesh, singularities=None, method="flat-metric", n=4):
    """An n-direction field on the faces of a triangle mesh (a cross field for n = 4).

    Without ``singularities``, the smoothest field (Knöppel, Crane, Pinkall, Schröder 2013),
    singularities placed where it needs them. With ``singularities={vertex: k}`` (indices in
    1/n turns, signed, summing to nχ on a closed surface: Poincaré–Hopf), the field with
    exactly those singularities: ``method="flat-metric"`` (Gu 2024, *Cross field construction
    algorithm*: Ricci flow to the cone metric, then parallel transport; n = 4) or
    ``"trivial-connection"`` (Crane, Desbrun, Schröder 2010; any n). Returns a dict as
    ``stokes crossfield --json``: ``vectors`` ``(m, 3)`` (the first arm per face, unit,
    tangent), ``angles`` (per face, from each face's reference edge), ``indices`` (per
    vertex), ``singularities`` ``[{"vertex": v, "index": k}, ...]``, ``index_sum``, ``n_chi``,
    ``n``, ``method``, ``details``."""
    s = None if singularities is None else _vertex_map(singularities, "singularities", _int)
    n = _nonneg(n, "n")
    return _stokes.cross_field(_mesh_handle(mesh), s, _str(method, "method"), n)


# ---------------------------------------------------------------------------------------
# phase fields


def _image(image):
    a = _array(image, "image")
    if a.ndim not in (2, 3):
        raise StokesError(f"image must be (h, w) or (h, w, c), got shape {a.shape}")
    if a.dtype.kind == "u" and a.dtype.itemsize <= 2:
        # like skimage.img_as_float: 0..255 (0..65535) to [0, 1]
        a = a.astype(np.float64) / float(np.iinfo(a.dtype).max)
    elif a.dtype.kind == "b":
        a = a.astype(np.float64)
    a = _float_array(a, "image")
    return a


@_guarded
def denoise(
    image,
    alpha=0.1,
    lam=0.01,
    eps=(2.0, 1.0, 0.5, 0.25),
    mask=None,
    variant="u2v0",
    max_iter=10,
    tol=1e-4,
):
    """Ambrosio–Tortorelli restoration of an image (Ambrosio & Tortorelli 1990; in discrete
    calculus, Foare, Lachaud, Talbot 2016): minimises
    αΣ(u − g)² + Σ v²|∇u|² + λ Σ (ε|∇v|² + (1 − v)²/(4ε)) over u and the phase field v,
    alternating the two linear solves, for each ε of ``eps`` (decreasing) and each λ of
    ``lam`` (a number or a decreasing list: a scale space).

    ``image`` is ``(h, w)`` or ``(h, w, c)`` (c = 1 or 3), float in [0, 1] (uint8 and uint16
    are scaled to [0, 1]); NaN or infinity raises :class:`StokesError` naming the pixel.
    ``mask`` ``(h, w)``: 0 where a pixel is unknown (inpainted), non-zero where known.
    ``variant``: "u2v0" (u on pixels, v on vertices) or "u0v1". Returns ``(u, v)``: u with the
    input's shape, float64 (unclamped); v ``(h, w)`` per pixel, about 1 in flat regions and
    near 0 on discontinuities."""
    a = _image(image)
    shape = a.shape
    if a.ndim == 2:
        a = a[:, :, None]
    m = None
    if mask is not None:
        mk = _array(mask, "mask")
        if mk.dtype.kind == "b":
            mk = mk.astype(np.float64)
        m = _float_array(mk, "mask", ndim=2)
        if not np.isfinite(m).all():
            raise StokesError("mask: entries must be finite")
    u, v = _stokes.denoise(
        np.ascontiguousarray(a),
        _float(alpha, "alpha"),
        _floats(lam, "lam"),
        _floats(eps, "eps"),
        m,
        _str(variant, "variant"),
        _nonneg(max_iter, "max_iter"),
        _float(tol, "tol"),
    )
    return u.reshape(shape), v


@_guarded
def mesh_denoise(
    mesh,
    alpha=0.02,
    lam=0.05,
    eps=(2.0, 1.0, 0.5, 0.25),
    iterations=8,
    vertex_iterations=20,
    tol=0.01,
    dual="barycentric",
    full_output=False,
):
    """Ambrosio–Tortorelli denoising of a triangle mesh (Bonneel, Coeurjolly, Gueth, Lachaud
    2018): per round, regularise the face normals with AT (v marks the sharp edges), then
    move the vertices to fit the new normals; lengths in units of the mean edge length.
    Returns a new :class:`Mesh` with the same faces (``full_output=True``: a dict with
    ``mesh``, ``v`` per vertex, ``face_v``, ``normals``, ``iterations``, ``converged``)."""
    r = _stokes.mesh_denoise(
        _mesh_handle(mesh),
        _float(alpha, "alpha"),
        _float(lam, "lam"),
        _floats(eps, "eps"),
        _nonneg(iterations, "iterations"),
        _nonneg(vertex_iterations, "vertex_iterations"),
        _float(tol, "tol"),
        _str(dual, "dual"),
    )
    r["mesh"] = Mesh._wrap(r["mesh"])
    return r if full_output else r["mesh"]

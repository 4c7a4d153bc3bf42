"""Type stubs of the stokes package (docstrings with formulas, signs and references live in
stokes/__init__.py and docs/python.md)."""

from os import PathLike
from typing import Any, Literal, Mapping, Sequence, TypedDict, overload

import numpy as np
import numpy.typing as npt
import scipy.sparse

__version__: str

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int64]
ArrayLike = npt.ArrayLike
StrPath = str | PathLike[str]

Dual = Literal["circumcentric", "barycentric", "mixed", "weighted", "intrinsic-delaunay", "hot"]

#: operator name -> description, as `stokes operator --list`
OPERATOR_NAMES: dict[str, str]

class StokesError(ValueError):
    """Every bad input and every failure: the library's message, naming the offending element."""

class Mesh:
    def __init__(
        self,
        vertices: ArrayLike,
        faces: ArrayLike,
        kind: Literal["triangles", "polygons", "tetrahedra"] | None = None,
    ) -> None: ...
    @property
    def vertices(self) -> FloatArray: ...
    @property
    def faces(self) -> IntArray: ...
    @property
    def polygons(self) -> list[IntArray]: ...
    @property
    def tetrahedral(self) -> bool: ...
    @property
    def num_vertices(self) -> int: ...
    @property
    def num_faces(self) -> int: ...
    def write(self, path: StrPath) -> None: ...
    def with_vertices(self, vertices: ArrayLike) -> Mesh: ...

def read_mesh(path: StrPath) -> Mesh: ...

class Volume:
    def __init__(self, array: ArrayLike) -> None: ...
    @property
    def shape(self) -> tuple[int, ...]: ...
    @property
    def count(self) -> int: ...
    def homology(self) -> Homology: ...
    def info(self) -> dict[str, Any]: ...

def volume(array: ArrayLike) -> Volume: ...

Complex = Mesh | Volume

def info(complex: Complex) -> dict[str, Any]: ...

class CellIndex(TypedDict):
    degree: int
    dual: bool

class Calculus:
    def __init__(
        self,
        complex: Complex,
        dual: Dual = "circumcentric",
        weights: ArrayLike | None = None,
        mollify: float | None = None,
    ) -> None: ...
    def operator(self, name: str, form: ArrayLike | None = None) -> scipy.sparse.csc_matrix: ...
    def operator_cells(self, name: str, form: ArrayLike | None = None) -> tuple[CellIndex, CellIndex]: ...
    def cells(self, k: int) -> IntArray | list[IntArray]: ...
    def num_cells(self, k: int) -> int: ...
    @property
    def dim(self) -> int: ...
    @property
    def dual(self) -> str: ...
    @property
    def report(self) -> dict[str, float | int | bool]: ...

class Homology(TypedDict):
    betti: list[int]
    torsion: list[list[int]]
    euler_characteristic: int

def homology(complex: Complex) -> Homology: ...
def homology_generators(mesh: Mesh) -> list[IntArray]: ...

class HarmonicBasis(TypedDict):
    basis: FloatArray
    dual: str
    method: str
    closed_residual: float
    coclosed_residual: float

@overload
def harmonic_basis(
    complex: Complex,
    dual: Literal["auto", "circumcentric", "barycentric"] = "auto",
    seed: int = 1,
    random: bool = False,
    full_output: Literal[False] = False,
) -> FloatArray: ...
@overload
def harmonic_basis(
    complex: Complex,
    dual: Literal["auto", "circumcentric", "barycentric"] = "auto",
    seed: int = 1,
    random: bool = False,
    *,
    full_output: Literal[True],
) -> HarmonicBasis: ...

class HodgeDecomposition(TypedDict):
    exact: FloatArray
    coexact: FloatArray
    harmonic: FloatArray
    potential: FloatArray
    copotential: FloatArray
    dual: str

def hodge_decomposition(
    complex: Complex,
    omega: ArrayLike,
    dual: Literal["auto", "circumcentric", "barycentric"] = "auto",
) -> HodgeDecomposition: ...

class EigenPairs(TypedDict):
    values: FloatArray
    vectors: FloatArray
    dual: str
    residuals: FloatArray
    shift: float | None
    solves: int
    restarts: int

@overload
def eigenpairs(
    complex: Complex,
    k: int = 20,
    degree: Literal[0, 1] = 0,
    dual: str | None = None,
    full_output: Literal[False] = False,
) -> tuple[FloatArray, FloatArray]: ...
@overload
def eigenpairs(
    complex: Complex,
    k: int = 20,
    degree: Literal[0, 1] = 0,
    dual: str | None = None,
    *,
    full_output: Literal[True],
) -> EigenPairs: ...
def ricci_flow(
    mesh: Mesh,
    cones: Mapping[int, float] | None = None,
    angles: Mapping[int, float] | None = None,
    scheme: Literal["yamabe", "tangential", "inversive"] = "yamabe",
    boundary: Literal["fixed", "geodesic"] = "fixed",
    tolerance: float = 1e-10,
    max_iterations: int = 50,
    flips: bool = True,
) -> dict[str, Any]: ...
def cross_field(
    mesh: Mesh,
    singularities: Mapping[int, int] | None = None,
    method: Literal["flat-metric", "trivial-connection"] = "flat-metric",
    n: int = 4,
) -> dict[str, Any]: ...
def denoise(
    image: ArrayLike,
    alpha: float = 0.1,
    lam: float | Sequence[float] = 0.01,
    eps: Sequence[float] = (2.0, 1.0, 0.5, 0.25),
    mask: ArrayLike | None = None,
    variant: Literal["u2v0", "u0v1"] = "u2v0",
    max_iter: int = 10,
    tol: float = 1e-4,
) -> tuple[FloatArray, FloatArray]: ...
@overload
def mesh_denoise(
    mesh: Mesh,
    alpha: float = 0.02,
    lam: float = 0.05,
    eps: Sequence[float] = (2.0, 1.0, 0.5, 0.25),
    iterations: int = 8,
    vertex_iterations: int = 20,
    tol: float = 0.01,
    dual: Literal["barycentric", "circumcentric"] = "barycentric",
    full_output: Literal[False] = False,
) -> Mesh: ...
@overload
def mesh_denoise(
    mesh: Mesh,
    alpha: float = 0.02,
    lam: float = 0.05,
    eps: Sequence[float] = (2.0, 1.0, 0.5, 0.25),
    iterations: int = 8,
    vertex_iterations: int = 20,
    tol: float = 0.01,
    dual: Literal["barycentric", "circumcentric"] = "barycentric",
    *,
    full_output: Literal[True],
) -> dict[str, Any]: ...

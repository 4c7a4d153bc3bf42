"""A batch over many meshes with concurrent.futures.

    python batch.py [mesh files...]

For each mesh (the files given, or generated tori and spheres): its topology (stokes.info,
stokes.homology) and its first Laplace–Beltrami eigenvalues (a "Shape-DNA", Reuter, Wolter,
Peinecke 2006). stokes releases the GIL while it computes, so a ThreadPoolExecutor runs the
meshes in parallel on all cores without copying them between processes; every failure is a
stokes.StokesError, caught per mesh so that one bad file does not stop the batch.

Many machines: the function `describe` is plain Python on plain arguments (a path) returning
plain data (a dict), so the same script scales out by swapping the executor. With Dask,
`client = dask.distributed.Client(address)` and `client.map(describe, paths)` then
`client.gather(...)` (or `dask.bag.from_sequence(paths).map(describe).compute()`); with Ray,
`describe = ray.remote(describe)` and `ray.get([describe.remote(p) for p in paths])`. Each
worker needs `pip install ./crates/python` (or the wheel built once with `maturin build`);
pass file paths or (V, F) arrays, not stokes.Mesh objects, which are not picklable.
"""

import sys
import time
from concurrent.futures import ThreadPoolExecutor, as_completed

import numpy as np

import stokes
from meshes import sphere, torus


def describe(source):
    """The report of one mesh: a path, or a (name, V, F) triple."""
    if isinstance(source, str):
        name, mesh = source, stokes.read_mesh(source)
    else:
        name, V, F = source
        mesh = stokes.Mesh(V, F)
    info = stokes.info(mesh)
    h = stokes.homology(mesh)
    values, _ = stokes.eigenpairs(mesh, k=6)
    return {
        "mesh": name,
        "vertices": mesh.num_vertices,
        "chi": info["euler_characteristic"],
        "betti": h["betti"],
        "shape_dna": np.round(values[1:] / values[1], 4).tolist(),
    }


if __name__ == "__main__":
    if len(sys.argv) > 1:
        sources = sys.argv[1:]
    else:
        sources = [(f"torus R={R}", *torus(R=R, n=96, m=48)) for R in (1.5, 2.0, 3.0, 4.0)]
        sources += [(f"sphere stretch {s}", *sphere(96, 48, stretch=(s, 1, 1))) for s in (1.0, 1.5, 2.0, 3.0)]
        sources.append("/nonexistent/broken.obj")  # a failure, reported and skipped
    start = time.perf_counter()
    with ThreadPoolExecutor() as pool:
        futures = {pool.submit(describe, s): s for s in sources}
        for f in as_completed(futures):
            try:
                print(f.result())
            except stokes.StokesError as e:
                print(f"skipped: {e}")
    print(f"{len(sources)} meshes in {time.perf_counter() - start:.2f} s")

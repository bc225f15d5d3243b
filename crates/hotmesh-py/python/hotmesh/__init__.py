"""hotmesh: HOT-type energies of meshes for Discrete Exterior Calculus, with rigorous error
bounds, in f64, MPFR and exact rationals; regular triangulations with exact predicates; Hodge
stars; mesh generation. numpy arrays in and out.

    >>> import numpy as np, hotmesh
    >>> m = hotmesh.Mesh(np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]), np.array([[0, 1, 2]]))
    >>> e = m.energy(star=1, precision="exact")
    >>> e.exact
    Fraction(1, 6)

Every library error is a ValueError with the library's message (file and line for a bad file).
"""

import numpy as _np

from ._hotmesh import Energy, Mesh, __version__, generate, load, regular

__all__ = ["Energy", "Mesh", "from_meshio", "generate", "load", "regular", "to_meshio", "__version__"]


def from_meshio(m, weight="weight"):
    """A `Mesh` from a `meshio.Mesh`: its points (z dropped), its "triangle" cells, and the
    point data named `weight` as the weights (zeros when absent). Other cell types are ignored;
    a mesh without triangles raises ValueError."""
    triangles = [c.data for c in m.cells if c.type == "triangle"]
    if not triangles:
        raise ValueError("the meshio mesh has no triangle cells")
    points = _np.ascontiguousarray(_np.asarray(m.points, dtype=_np.float64)[:, :2])
    weights = m.point_data.get(weight)
    if weights is not None:
        weights = _np.ascontiguousarray(_np.asarray(weights, dtype=_np.float64).reshape(-1))
    return Mesh(points, _np.ascontiguousarray(_np.concatenate(triangles).astype(_np.int64)), weights)


def to_meshio(mesh, weight="weight", point_data=None, cell_data=None):
    """The `Mesh` as a `meshio.Mesh` (z = 0), with the weights as point data named `weight`,
    plus any `point_data` / `cell_data` given (arrays per point / per triangle)."""
    import meshio

    pts = mesh.points
    data = {weight: mesh.weights}
    data.update(point_data or {})
    cells = {k: [v] for k, v in (cell_data or {}).items()}
    return meshio.Mesh(_np.column_stack([pts, _np.zeros(len(pts))]), [("triangle", mesh.triangles)], point_data=data, cell_data=cells)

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

from ._hotmesh import Energy, Mesh, __version__, generate, load, regular

__all__ = ["Energy", "Mesh", "generate", "load", "regular", "__version__"]

//! `hotmesh` for Python: the library's meshes, energies with their rigorous error bounds,
//! gradients, regular triangulations, mesh generation and Hodge stars, with numpy arrays in and
//! out. The Python package (`python/hotmesh`) re-exports this module (`hotmesh._hotmesh`).
//!
//! Every library error becomes a `ValueError` carrying the library's message; a Rust panic is
//! caught at the boundary and raised as `RuntimeError` (it never unwinds into Python); long
//! computations release the GIL.

use hotmesh::energy::{evaluate_with, EnergySpec, Evaluated, Parts, Precision};
use hotmesh::mesh::LabeledMesh;
use numpy::ndarray::{Array1, Array2};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// Runs `f` without the GIL and with panics caught: a library error is `ValueError`, a panic
/// `RuntimeError` (never an unwind across the boundary).
fn guarded<T: Send, E: std::fmt::Display>(py: Python<'_>, f: impl FnOnce() -> Result<T, E> + Send) -> PyResult<T> {
    let outcome = py.allow_threads(|| catch_unwind(AssertUnwindSafe(|| f().map_err(|e| e.to_string()))));
    match outcome {
        Ok(Ok(v)) => Ok(v),
        Ok(Err(e)) => Err(PyValueError::new_err(e.to_string())),
        Err(panic) => {
            let what = panic.downcast_ref::<&str>().map(|s| s.to_string()).or_else(|| panic.downcast_ref::<String>().cloned()).unwrap_or_default();
            Err(PyRuntimeError::new_err(format!("hotmesh internal error (please report): {what}")))
        }
    }
}

/// `obj` as a float64 numpy array, converted only where that is lossless (floats; integers
/// below 2^53 in magnitude; booleans are refused), any memory layout.
fn as_float64<'py>(py: Python<'py>, obj: &Bound<'py, PyAny>, what: &str) -> PyResult<Bound<'py, PyAny>> {
    let np = py.import("numpy")?;
    let arr = np.call_method1("asarray", (obj,))?;
    let kind: String = arr.getattr("dtype")?.getattr("kind")?.extract()?;
    match kind.as_str() {
        "f" => np.call_method1("asarray", (arr, np.getattr("float64")?)),
        "i" | "u" => {
            let big: bool = np.call_method1("any", (np.call_method1("abs", (&arr,))?.call_method1("__ge__", (1u64 << 53,))?,))?.extract()?;
            if big {
                return Err(pyo3::exceptions::PyTypeError::new_err(format!("{what}: integers of 2^53 or more do not convert to float64 exactly")));
            }
            arr.call_method1("astype", (np.getattr("float64")?,))
        }
        _ => Err(pyo3::exceptions::PyTypeError::new_err(format!("{what} must be numeric, not of dtype {}", arr.getattr("dtype")?))),
    }
}

/// `obj` as an int64 numpy array: integers as they are (unsigned ones that fit), floats only
/// when every one is an integer exactly.
fn as_int64<'py>(py: Python<'py>, obj: &Bound<'py, PyAny>, what: &str) -> PyResult<Bound<'py, PyAny>> {
    let np = py.import("numpy")?;
    let arr = np.call_method1("asarray", (obj,))?;
    let kind: String = arr.getattr("dtype")?.getattr("kind")?.extract()?;
    let integral = match kind.as_str() {
        "i" | "u" => true,
        "f" => np.call_method1("all", (np.call_method1("equal", (&arr, np.call_method1("trunc", (&arr,))?))?,))?.extract()?,
        _ => false,
    };
    if !integral {
        return Err(pyo3::exceptions::PyTypeError::new_err(format!("{what} must be integer vertex indices, not of dtype {}", arr.getattr("dtype")?)));
    }
    // `asarray`, not `astype`: an int64 array is borrowed as it is, never copied.
    np.call_method1("asarray", (arr, np.getattr("int64")?))
}

/// A float64 vector of length `n` from any array-like (converted where lossless).
fn float_vector(py: Python<'_>, what: &str, obj: &Bound<'_, PyAny>, n: usize) -> PyResult<Vec<f64>> {
    let arr = as_float64(py, obj, what)?;
    let arr: PyReadonlyArray1<'_, f64> = arr.extract().map_err(|_| PyValueError::new_err(format!("{what} must be a 1-D array of shape (n,)")))?;
    let v = arr.as_array().to_vec();
    if v.len() != n {
        return Err(PyValueError::new_err(format!("{what} needs one value per vertex ({n}), got {}", v.len())));
    }
    Ok(v)
}

/// A library enum from its serialized name ("1", "formula", "positive-only", "area2", ...).
fn parse<T: serde::de::DeserializeOwned>(what: &str, name: &str) -> PyResult<T> {
    serde_json::from_value(serde_json::Value::String(name.to_string())).map_err(|_| PyValueError::new_err(format!("unknown {what} {name:?}")))
}

/// The energy an argument list names: star (0, 1, 2), family, boundary policy (default: signed
/// for formula, theory for theory), normalization.
fn spec_of(star: u8, family: &str, boundary: Option<&str>, normalize: Option<&str>) -> PyResult<EnergySpec> {
    let star = parse("star", &star.to_string())?;
    let family: hotmesh::energy::Family = parse("family", family)?;
    let boundary = match boundary {
        Some(b) => parse("boundary policy", b)?,
        None => match family {
            hotmesh::energy::Family::Formula => hotmesh::energy::BoundaryPolicy::Signed,
            hotmesh::energy::Family::Theory => hotmesh::energy::BoundaryPolicy::Theory,
        },
    };
    let normalization = parse("normalization", normalize.unwrap_or("none"))?;
    Ok(EnergySpec { star, family, boundary, normalization })
}

/// A triangle mesh with weighted vertices: `points` (n, 2) float64, `triangles` (m, 3) integer
/// vertex indices, `weights` (n,) float64 (zeros when omitted). Triangles are reoriented
/// counter-clockwise as the library requires.
#[pyclass(module = "hotmesh", frozen)]
struct Mesh {
    inner: LabeledMesh,
}

#[pymethods]
impl Mesh {
    #[new]
    #[pyo3(signature = (points, triangles, weights=None))]
    fn new(py: Python<'_>, points: &Bound<'_, PyAny>, triangles: &Bound<'_, PyAny>, weights: Option<&Bound<'_, PyAny>>) -> PyResult<Self> {
        let points = as_float64(py, points, "points")?;
        let points: PyReadonlyArray2<'_, f64> = points.extract().map_err(|_| PyValueError::new_err("points must be a 2-D array of shape (n, 2)"))?;
        let triangles = as_int64(py, triangles, "triangles")?;
        let triangles: PyReadonlyArray2<'_, i64> = triangles.extract().map_err(|_| PyValueError::new_err("triangles must be a 2-D array of shape (m, 3)"))?;
        let weights = weights.map(|w| as_float64(py, w, "weights")).transpose()?;
        let weights: Option<PyReadonlyArray1<'_, f64>> = weights.map(|w| w.extract()).transpose().map_err(|_| PyValueError::new_err("weights must be a 1-D array of shape (n,)"))?;
        let p = points.as_array();
        if p.ncols() != 2 {
            return Err(PyValueError::new_err(format!("points must have shape (n, 2), not {:?}", p.shape())));
        }
        let t = triangles.as_array();
        if t.ncols() != 3 {
            return Err(PyValueError::new_err(format!("triangles must have shape (m, 3), not {:?}", t.shape())));
        }
        // The borrowed arrays are read once, into the mesh's own storage: row by row from a
        // C-contiguous buffer (the common case), through ndarray's strides otherwise.
        let pts: Vec<[f64; 2]> = match p.as_slice() {
            Some(flat) => flat.chunks_exact(2).map(|r| [r[0], r[1]]).collect(),
            None => p.rows().into_iter().map(|r| [r[0], r[1]]).collect(),
        };
        let index = |k: usize, v: i64| {
            usize::try_from(v)
                .ok()
                .filter(|&v| v < pts.len())
                .ok_or_else(|| PyValueError::new_err(format!("triangle {k}: vertex {v} is not in 0..{}", pts.len())))
        };
        let row = |(k, r): (usize, [i64; 3])| -> PyResult<[usize; 3]> { Ok([index(k, r[0])?, index(k, r[1])?, index(k, r[2])?]) };
        let tris: Vec<[usize; 3]> = match t.as_slice() {
            Some(flat) => flat.chunks_exact(3).map(|r| [r[0], r[1], r[2]]).enumerate().map(row).collect::<PyResult<_>>()?,
            None => t.rows().into_iter().map(|r| [r[0], r[1], r[2]]).enumerate().map(row).collect::<PyResult<_>>()?,
        };
        let w: Option<Vec<f64>> = weights.map(|w| w.as_array().to_vec());
        if let Some(w) = &w {
            if w.len() != pts.len() {
                return Err(PyValueError::new_err(format!("{} weights for {} points", w.len(), pts.len())));
            }
        }
        // The owned constructors: the vectors read from Python become the mesh's storage, with
        // no second copy.
        let n = pts.len();
        let err = |e: hotmesh::mesh::MeshError| PyValueError::new_err(e.to_string());
        let labels = hotmesh::mesh::Labels::new(pts, w.unwrap_or_else(|| vec![0.0; n])).map_err(err)?;
        let topology = hotmesh::mesh::Topology::from_indices(n, &tris).map_err(err)?;
        let mut inner = LabeledMesh::new(topology, labels).map_err(err)?;
        inner.normalize_orientation().map_err(|e| PyValueError::new_err(e.to_string()))?;
        Ok(Mesh { inner })
    }

    /// A `Mesh` from a `meshio.Mesh` (see `hotmesh.from_meshio`: points with z dropped,
    /// triangle cells, the point data named `weight` as the weights).
    #[staticmethod]
    #[pyo3(signature = (m, weight="weight"))]
    fn from_meshio<'py>(py: Python<'py>, m: &Bound<'py, PyAny>, weight: &str) -> PyResult<Bound<'py, PyAny>> {
        py.import("hotmesh")?.getattr("from_meshio")?.call1((m, weight))
    }

    /// The mesh as a `meshio.Mesh` (see `hotmesh.to_meshio`), with the weights as point data.
    #[pyo3(signature = (weight="weight", point_data=None, cell_data=None))]
    fn to_meshio<'py>(slf: &Bound<'py, Self>, weight: &str, point_data: Option<&Bound<'py, PyAny>>, cell_data: Option<&Bound<'py, PyAny>>) -> PyResult<Bound<'py, PyAny>> {
        let py = slf.py();
        py.import("hotmesh")?.getattr("to_meshio")?.call1((slf, weight, point_data, cell_data))
    }

    /// The vertex positions, (n, 2) float64 (a copy).
    #[getter]
    fn points<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let p = &self.inner.labels.points;
        Array2::from_shape_fn((p.len(), 2), |(i, j)| p[i][j]).into_pyarray(py)
    }

    /// The weights, (n,) float64 (a copy).
    #[getter]
    fn weights<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        Array1::from_vec(self.inner.labels.weights.clone()).into_pyarray(py)
    }

    /// The triangles, (m, 3) int64, counter-clockwise.
    #[getter]
    fn triangles<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<i64>> {
        let t = self.inner.topology.triangles();
        Array2::from_shape_fn((t.len(), 3), |(i, j)| t[i][j].index() as i64).into_pyarray(py)
    }

    /// The number of vertices (unused ones included).
    #[getter]
    fn n_vertices(&self) -> usize {
        self.inner.n_vertices()
    }

    /// The number of triangles.
    #[getter]
    fn n_triangles(&self) -> usize {
        self.inner.n_triangles()
    }

    fn __repr__(&self) -> String {
        format!("hotmesh.Mesh({} vertices, {} triangles)", self.inner.n_vertices(), self.inner.n_triangles())
    }

    /// One energy with a rigorous bound on its error (see `Energy`). `precision` is "f64",
    /// "mpfr:BITS" (64..4096), "exact" or "auto" (f64, escalating to MPFR-256 and exact until the
    /// relative bound is within 1e-12). At f64 or MPFR a value whose bound exceeds 1e-6 of it
    /// raises ValueError rather than being returned.
    #[pyo3(signature = (star=1, family="formula", boundary=None, normalize=None, precision="f64", per_triangle=false))]
    #[allow(clippy::too_many_arguments)]
    fn energy(&self, py: Python<'_>, star: u8, family: &str, boundary: Option<&str>, normalize: Option<&str>, precision: &str, per_triangle: bool) -> PyResult<Energy> {
        let spec = spec_of(star, family, boundary, normalize)?;
        let precision: Precision = precision.parse().map_err(|e: hotmesh::Failure| PyValueError::new_err(e.0))?;
        let parts = if per_triangle { Parts::PerTriangle } else { Parts::Total };
        let mesh = &self.inner;
        let e = guarded(py, || -> Result<Evaluated, String> {
            let e = evaluate_with(mesh, &spec, precision, parts).map_err(|e| e.to_string())?;
            e.vouch(mesh, &spec).map_err(|u| u.to_string())?;
            Ok(e)
        })?;
        Ok(Energy { spec: spec.to_string(), e, per_triangle })
    }

    /// The energy and its gradient, f64: `(value, d_points (n, 2), d_weights (n,))`, with the
    /// gradient method of `method` ("analytic", "fwd", "reverse", "complex", "fd", "dual",
    /// "exact"). `wrt`: "positions", "weights" or "all" (the other array is then empty).
    #[pyo3(signature = (star=1, family="formula", boundary=None, normalize=None, method="analytic", wrt="all"))]
    #[allow(clippy::too_many_arguments, clippy::type_complexity)]
    fn gradient<'py>(
        &self,
        py: Python<'py>,
        star: u8,
        family: &str,
        boundary: Option<&str>,
        normalize: Option<&str>,
        method: &str,
        wrt: &str,
    ) -> PyResult<(f64, Bound<'py, PyArray2<f64>>, Bound<'py, PyArray1<f64>>)> {
        let spec = spec_of(star, family, boundary, normalize)?;
        let method: hotmesh::grad::GradientMethod = parse("gradient method", method)?;
        let wrt: hotmesh::grad::Wrt = parse("wrt", wrt)?;
        let mesh = &self.inner;
        let g = guarded(py, || hotmesh::grad::gradient(mesh, &spec, method, wrt, None))?;
        let dx = Array2::from_shape_fn((g.grad_x.len(), 2), |(i, j)| g.grad_x[i][j]).into_pyarray(py);
        Ok((g.value, dx, Array1::from_vec(g.grad_w).into_pyarray(py)))
    }

    /// The energy's Hessian-vector product `H v` (forward duals over the analytic adjoint, no
    /// Hessian stored), for `v` laid out as the gradient is flattened: `[x0, y0, x1, y1, ...,
    /// w0, w1, ...]` for wrt="all" (3n), positions only (2n) or weights only (n).
    #[pyo3(signature = (v, star=1, family="formula", boundary=None, normalize=None, wrt="all"))]
    #[allow(clippy::too_many_arguments)]
    fn hvp<'py>(&self, py: Python<'py>, v: PyReadonlyArray1<'_, f64>, star: u8, family: &str, boundary: Option<&str>, normalize: Option<&str>, wrt: &str) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let spec = spec_of(star, family, boundary, normalize)?;
        let wrt: hotmesh::grad::Wrt = parse("wrt", wrt)?;
        let n = self.inner.n_vertices();
        let expected = if wrt.positions() { 2 * n } else { 0 } + if wrt.weights() { n } else { 0 };
        let v = v.as_array().to_vec();
        if v.len() != expected {
            return Err(PyValueError::new_err(format!("v has {} entries; wrt={wrt:?} on {n} vertices needs {expected}", v.len())));
        }
        let mesh = &self.inner;
        let r = guarded(py, || hotmesh::grad::hvp(mesh, &spec, &v, wrt, None))?;
        Ok(Array1::from_vec(r.hv).into_pyarray(py))
    }

    /// The energy's Hessian over all inputs `[x0, y0, ..., w0, ...]` (3n × 3n) as a
    /// `scipy.sparse.csr_matrix` (scipy must be installed).
    #[pyo3(signature = (star=1, family="formula", boundary=None, normalize=None))]
    fn hessian<'py>(&self, py: Python<'py>, star: u8, family: &str, boundary: Option<&str>, normalize: Option<&str>) -> PyResult<Bound<'py, PyAny>> {
        let spec = spec_of(star, family, boundary, normalize)?;
        let mesh = &self.inner;
        let (_, h) = guarded(py, || hotmesh::grad::hessian(mesh, &spec))?;
        let n = h.n;
        let indices: Vec<i64> = h.cols.iter().map(|&c| c as i64).collect();
        let indptr: Vec<i64> = h.row_start.iter().map(|&r| r as i64).collect();
        let parts = (Array1::from_vec(h.values).into_pyarray(py), Array1::from_vec(indices).into_pyarray(py), Array1::from_vec(indptr).into_pyarray(py));
        py.import("scipy.sparse")?.getattr("csr_matrix")?.call1((parts, (n, n)))
    }

    /// DEC's Laplacian `L = d0ᵀ ⋆1 d0` (n × n, with the mesh's weighted ⋆1) as a
    /// `scipy.sparse.csc_matrix` (scipy must be installed).
    fn laplacian<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let mesh = &self.inner;
        let l = guarded(py, || hotmesh::dec::finite_hodge_stars(mesh).map(|s| hotmesh::dec::laplacian(&mesh.topology, &s.star1)))?;
        let n = l.nrows();
        let (offsets, rows, values) = l.disassemble();
        let parts = (
            Array1::from_vec(values).into_pyarray(py),
            Array1::from_vec(rows.into_iter().map(|r| r as i64).collect()).into_pyarray(py),
            Array1::from_vec(offsets.into_iter().map(|o| o as i64).collect()).into_pyarray(py),
        );
        py.import("scipy.sparse")?.getattr("csc_matrix")?.call1((parts, (n, n)))
    }

    /// Solves DEC's Poisson problem `-Δu = f` (L = d0ᵀ⋆1d0 with the mesh's weighted stars) with
    /// `u = g` on the boundary vertices; `f` and `g` one value per vertex. Returns `(u, info)`,
    /// `u` (n,) and `info` a dict with the solver `method`, the relative `residual` (recomputed
    /// after the solve), `factor_nnz` and `nonpositive_star1` (edges where ⋆1 ≤ 0: CG is used
    /// when the matrix is not positive definite), and `bound`: a rigorous bound on
    /// `max_v |u_v − u*_v|`, `u*` the exact DEC solution of the same f64 mesh and data (an
    /// H-matrix certificate, `hotmesh::dec::certify`), or `None` with the reason in `unvouched`
    /// where the certificate fails.
    fn poisson<'py>(&self, py: Python<'py>, f: PyReadonlyArray1<'_, f64>, g: PyReadonlyArray1<'_, f64>) -> PyResult<(Bound<'py, PyArray1<f64>>, Bound<'py, PyAny>)> {
        let n = self.inner.n_vertices();
        let (f, g) = (f.as_array().to_vec(), g.as_array().to_vec());
        if f.len() != n || g.len() != n {
            return Err(PyValueError::new_err(format!("f and g need one value per vertex ({n}), got {} and {}", f.len(), g.len())));
        }
        let mesh = &self.inner;
        let (s, bound) = guarded(py, || {
            use hotmesh::dec::certify;
            let stars = hotmesh::dec::finite_hodge_stars(mesh)?;
            let sys = hotmesh::dec::dirichlet_system(mesh, &stars, &f, &g)?;
            let (solution, factor) = hotmesh::dec::solve_system_keeping_factor(&sys, hotmesh::dec::Backend::FaerLlt)?;
            let bound = certify::bounded_stars(mesh).and_then(|b| certify::bound_solution(mesh, &b, &sys, &certify::BoundedData::exact(&f, &g), &solution.u, factor.as_ref()));
            Ok::<_, hotmesh::dec::DecError>((solution, bound))
        })?;
        let info = serde_json::json!({
            "bound": bound.as_ref().ok().map(|b| b.max),
            "unvouched": bound.as_ref().err().map(|e| e.to_string()),
            "method": s.method,
            "residual": s.residual,
            "factor_nnz": s.factor_nnz,
            "cg_iterations": s.cg_iterations,
            "nonpositive_star1": s.nonpositive_star1,
            "interior_vertices": s.n_interior,
        });
        Ok((Array1::from_vec(s.u).into_pyarray(py), json_to_python(py, &info)?))
    }

    /// Whether the mesh is regular, checked with exact predicates: a dict with `regular`,
    /// `interior_regular`, `hull_ok`, `constrained_regular`, `non_regular_edges`, ...
    fn check<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let mesh = &self.inner;
        let report = guarded(py, || Ok::<_, String>(hotmesh::regular::check(mesh)))?;
        json_to_python(py, &serde_json::to_value(report).map_err(|e| PyValueError::new_err(e.to_string()))?)
    }

    /// The weighted Hodge stars `(star0 (n,), star1 (edges,), star2 (m,))`, float64, and the
    /// edges `(edges, 2)` that `star1` is indexed by.
    #[allow(clippy::type_complexity)]
    fn stars<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>, Bound<'py, PyArray2<i64>>)> {
        let mesh = &self.inner;
        let s = guarded(py, || hotmesh::dec::finite_hodge_stars(mesh))?;
        let edges = mesh.topology.edges();
        let e = Array2::from_shape_fn((edges.len(), 2), |(i, j)| edges[i][j].index() as i64).into_pyarray(py);
        Ok((Array1::from_vec(s.star0).into_pyarray(py), Array1::from_vec(s.star1).into_pyarray(py), Array1::from_vec(s.star2).into_pyarray(py), e))
    }

    /// Optimizes the mesh with `method` ("nsh", the default, [N]'s method; "hot", [H]'s loop;
    /// "lloyd", "odt", "laplacian"), boundary vertices and weights fixed, for the energy named
    /// as in `energy` (the objective of hot and nsh, the measure of the others). `iters` is the
    /// method's iteration count (a smoother's own); `smooth_iters` the length of nsh's warm start. `callback`, if
    /// given, is called with each iteration's log row (a dict). Ctrl-C stops the run between
    /// iterations and raises KeyboardInterrupt. `sizing` is the spacing the methods keep:
    /// "input" (the default: the input mesh's own, smoothed), "uniform" (the classical,
    /// unweighted methods, as optimesh runs them), or one positive spacing per vertex (float64
    /// array). `log_every` (the smoothers and nsh's warm starts): the callback sees every
    /// `log_every`-th iteration's row and the last one (default 1; without a callback no row
    /// is kept, so only the last is measured). The mesh does not depend on it. `step_limit`:
    /// "none" (each step the whole way to the target) or "half-inradius" (at most half the
    /// smallest inradius of the vertex's triangles, optimesh's safeguard). `min_angle` (nsh):
    /// a quality floor in degrees: the result's smallest angle is at least the smaller of
    /// `min_angle` and the input's. Returns
    /// `(mesh, summary)`, the summary a dict with `initial_energy`, `final_energy`, `reason`,
    /// `iterations`, `start`, `wall_s`.
    #[pyo3(signature = (method="nsh", iters=200, star=1, family="formula", boundary=None, normalize=None, weights=None, callback=None, smooth_iters=None, sizing=None, log_every=None, step_limit="none", min_angle=None))]
    #[allow(clippy::too_many_arguments)]
    fn optimize<'py>(
        &self,
        py: Python<'py>,
        method: &str,
        iters: usize,
        star: u8,
        family: &str,
        boundary: Option<&str>,
        normalize: Option<&str>,
        weights: Option<bool>,
        callback: Option<Bound<'py, PyAny>>,
        smooth_iters: Option<usize>,
        sizing: Option<Bound<'py, PyAny>>,
        log_every: Option<usize>,
        step_limit: &str,
        min_angle: Option<f64>,
    ) -> PyResult<(Mesh, Bound<'py, PyAny>)> {
        let spec = spec_of(star, family, boundary, normalize)?;
        let sizing = match sizing {
            None => hotmesh::optimize::sizing::Sizing::Input,
            Some(s) => match s.extract::<String>() {
                Ok(name) => parse("sizing", &name)?,
                Err(_) => hotmesh::optimize::sizing::Sizing::Values(float_vector(py, "sizing", &s, self.inner.n_vertices())?),
            },
        };
        let method: hotmesh::optimize::Method = parse("optimization method", method)?;
        let mut o = hotmesh::optimize::MethodOptions::new(method, spec);
        o.iters = iters;
        // For a smoother `iters` is its own iteration count; for nsh `smooth_iters` sets the
        // warm start's (the library's default otherwise).
        if method.smoother().is_some() {
            o.smooth.iters = iters;
        }
        if let Some(k) = smooth_iters {
            o.smooth.iters = k;
        }
        o.smooth.sizing = sizing;
        o.smooth.step_limit = parse("step limit", step_limit)?;
        o.angle_floor_deg = min_angle;
        if let Some(w) = weights {
            o.optimize_weights = w;
        }
        // No row reaches Python without a callback, so then only the last iteration is
        // measured (the summary's stop reason reads it); the mesh is the same bits either way.
        o.smooth.log_every = match (log_every, &callback) {
            (Some(0), _) => return Err(PyValueError::new_err("log_every must be at least 1")),
            (Some(k), _) => k,
            (None, Some(_)) => 1,
            (None, None) => usize::MAX,
        };
        // The first Python error the observer met (a callback's exception, or Ctrl-C): raised
        // after the run, which stops at the iteration where it happened.
        let mut observer = PythonObserver { callback: callback.map(|c| c.unbind()), raised: None };
        let mesh = &self.inner;
        let result = {
            let observer = &mut observer;
            guarded(py, move || hotmesh::optimize::optimize_until(mesh, &o, observer))
        };
        let raised = observer.raised;
        if let Some(e) = raised {
            return Err(e);
        }
        let r = result?;
        let summary = serde_json::json!({
            "method": r.method,
            "initial_energy": r.initial_energy,
            "final_energy": r.final_energy,
            "reason": r.reason,
            "iterations": hotmesh::optimize::log::iterations_run(&r.rows),
            "start": r.start,
            "failed_starts": r.failed_starts,
            "hidden": r.hidden,
            "wall_s": r.wall_s,
        });
        Ok((Mesh { inner: r.mesh }, json_to_python(py, &summary)?))
    }

    /// Writes the mesh to `path`, in the format its extension names (.json, .msh, .vtu, .off,
    /// .obj, .node/.ele).
    fn save(&self, py: Python<'_>, path: std::path::PathBuf) -> PyResult<()> {
        let mesh = &self.inner;
        guarded(py, || hotmesh::io::save(&path, mesh, &[]))
    }
}

/// `Mesh.optimize`'s observer: Ctrl-C is checked at every iteration, the callback (if any)
/// called with every row; the first Python error it meets stops the run and is kept to be
/// raised after it.
struct PythonObserver {
    callback: Option<Py<PyAny>>,
    raised: Option<PyErr>,
}

impl PythonObserver {
    fn outcome(&mut self, outcome: PyResult<()>) -> std::ops::ControlFlow<()> {
        match outcome {
            Ok(()) => std::ops::ControlFlow::Continue(()),
            Err(e) => {
                self.raised.get_or_insert(e);
                std::ops::ControlFlow::Break(())
            }
        }
    }
}

impl hotmesh::optimize::Observe for PythonObserver {
    fn row(&mut self, row: &hotmesh::optimize::IterRow) -> std::ops::ControlFlow<()> {
        let outcome = Python::with_gil(|py| {
            py.check_signals()?;
            match &self.callback {
                Some(c) => {
                    let row = serde_json::to_value(row).map_err(|e| PyValueError::new_err(e.to_string()))?;
                    c.call1(py, (json_to_python(py, &row)?,)).map(|_| ())
                }
                None => Ok(()),
            }
        });
        self.outcome(outcome)
    }
    fn unlogged(&mut self) -> std::ops::ControlFlow<()> {
        let outcome = Python::with_gil(|py| py.check_signals());
        self.outcome(outcome)
    }
}

/// An energy with a rigorous bound: `value` (float), `error_bound` (absolute, the rounding to
/// float included), `relative_error_bound`, `precision` (the one used; for "auto", the rung it
/// stopped at), `exact` (a `fractions.Fraction` when evaluated exactly, else None),
/// `per_triangle` and `per_triangle_bound` (numpy arrays, when asked for).
#[pyclass(module = "hotmesh", frozen)]
struct Energy {
    spec: String,
    e: Evaluated,
    per_triangle: bool,
}

#[pymethods]
impl Energy {
    /// The value, rounded to float (correctly rounded from the exact rational when exact).
    #[getter]
    fn value(&self) -> f64 {
        self.e.value
    }
    /// A rigorous bound on |value − exact energy|, the final rounding included.
    #[getter]
    fn error_bound(&self) -> f64 {
        self.e.error_bound
    }
    /// error_bound / |value| (0 when the bound is 0).
    #[getter]
    fn relative_error_bound(&self) -> f64 {
        self.e.relative_error_bound
    }
    /// The precision used ("f64", "mpfr:BITS", "exact"; for "auto", the rung it stopped at).
    #[getter]
    fn precision(&self) -> String {
        self.e.precision.clone()
    }
    /// The energy evaluated, as the library names it.
    #[getter]
    fn spec(&self) -> String {
        self.spec.clone()
    }
    /// The exact value as a `fractions.Fraction` (numerator and denominator handed over as
    /// bytes: Python's decimal string conversion refuses integers past 4300 digits, which
    /// exact energies reach).
    #[getter]
    fn exact<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        let Some(q) = &self.e.exact else { return Ok(None) };
        let q = rug::Rational::from_str_radix(q, 10).map_err(|e| PyRuntimeError::new_err(format!("hotmesh internal error: {e}")))?;
        let int = |z: &rug::Integer| -> PyResult<Bound<'py, PyAny>> {
            let magnitude = py.get_type::<pyo3::types::PyInt>().call_method1("from_bytes", (z.to_digits::<u8>(rug::integer::Order::Msf), "big"))?;
            if z.cmp0() == std::cmp::Ordering::Less { magnitude.neg() } else { Ok(magnitude) }
        };
        let (n, d) = (int(q.numer())?, int(q.denom())?);
        Ok(Some(py.import("fractions")?.getattr("Fraction")?.call1((n, d))?))
    }
    #[getter]
    fn per_triangle<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.per_triangle.then(|| Array1::from_vec(self.e.per_triangle.clone()).into_pyarray(py))
    }
    #[getter]
    fn per_triangle_bound<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.per_triangle.then(|| Array1::from_vec(self.e.per_triangle_bound.clone()).into_pyarray(py))
    }
    fn __float__(&self) -> f64 {
        self.e.value
    }
    fn __repr__(&self) -> String {
        format!("hotmesh.Energy({} = {:e} ± {:e}, {})", self.spec, self.e.value, self.e.error_bound, self.e.precision)
    }
}

/// A JSON value as the Python object `json.loads` would give.
fn json_to_python<'py>(py: Python<'py>, v: &serde_json::Value) -> PyResult<Bound<'py, PyAny>> {
    py.import("json")?.getattr("loads")?.call1((v.to_string(),))
}

/// Reads a mesh file (every format the library reads: .json, .msh 2.2/4.1, .vtu, .off, .obj,
/// Triangle .node/.ele, the reference format). Bad input raises ValueError naming file and line.
#[pyfunction]
fn load(py: Python<'_>, path: std::path::PathBuf) -> PyResult<Mesh> {
    let loaded = guarded(py, || hotmesh::io::load(&path, &Default::default()))?;
    Ok(Mesh { inner: loaded.mesh })
}

/// The regular (weighted Delaunay) triangulation of `points` (n, 2) with `weights` (n,), exact
/// predicates: `(mesh, hidden)`, `hidden` the indices of the points the weights hide (unused
/// vertices of the mesh).
#[pyfunction]
fn regular(py: Python<'_>, points: PyReadonlyArray2<'_, f64>, weights: PyReadonlyArray1<'_, f64>) -> PyResult<(Mesh, Vec<usize>)> {
    let p = points.as_array();
    if p.ncols() != 2 {
        return Err(PyValueError::new_err(format!("points must have shape (n, 2), not {:?}", p.shape())));
    }
    let pts: Vec<[f64; 2]> = p.rows().into_iter().map(|r| [r[0], r[1]]).collect();
    let w = weights.as_array().to_vec();
    let r = guarded(py, || hotmesh::regular::build(&pts, &w))?;
    Ok((Mesh { inner: r.mesh }, r.hidden))
}

/// An initial mesh of `domain` ("square", "disk", "lshape", "holed") with about `n` vertices (spade's
/// constrained Delaunay refinement), interior points jittered by `jitter` of the spacing with
/// the seeded generator `seed`.
#[pyfunction]
#[pyo3(signature = (domain, n, seed=1, jitter=0.0))]
fn generate(py: Python<'_>, domain: &str, n: usize, seed: u64, jitter: f64) -> PyResult<Mesh> {
    use hotmesh::generate::{Domain, DomainSpec};
    let named = Domain::ALL.into_iter().find(|d| d.name() == domain || (domain == "l-shape" && *d == Domain::LShape));
    let Some(named) = named else {
        let known: Vec<&str> = Domain::ALL.iter().map(|d| d.name()).collect();
        return Err(PyValueError::new_err(format!("unknown domain {domain:?}: expected {}", known.join(", "))));
    };
    let spec = DomainSpec::Named(named);
    let mesh = guarded(py, || hotmesh::generate::generate(&spec, n, jitter, seed))?;
    Ok(Mesh { inner: mesh })
}

/// The best of `reps` timings (seconds) of one library call made inside Rust, with no Python in
/// the loop, for ★1-HOT (formula family, signed boundary): `what` is "energy" (f64, vouched, as
/// `Mesh.energy()` does), "energy-bare" (the f64 pass alone, as the gradient bench's
/// energy-only), "gradient" (analytic, as `Mesh.gradient()`), "gradient:METHOD" (any method's
/// name) or "hvp" (positions and weights, along a fixed direction). For the call-overhead
/// benchmark (`bench/peers.py`) and the side-by-side with JAX (`scripts/jax_compare.py`).
#[pyfunction]
fn _rust_seconds(py: Python<'_>, mesh: &Mesh, what: &str, reps: usize) -> PyResult<f64> {
    let spec = EnergySpec::formula(hotmesh::energy::Star::Star1);
    let m = &mesh.inner;
    // "gradient:METHOD" is "gradient" by that method.
    let (what, method) = match what.strip_prefix("gradient:") {
        Some(name) => ("gradient".to_string(), parse::<hotmesh::grad::GradientMethod>("gradient method", name)?),
        None => (what.to_string(), hotmesh::grad::GradientMethod::Analytic),
    };
    guarded(py, move || -> Result<f64, String> {
        let direction: Vec<f64> = (0..3 * m.n_vertices()).map(|i| ((i % 7) as f64 - 3.0) / 3.0).collect();
        let mut best = f64::INFINITY;
        for _ in 0..reps.max(1) {
            let t = std::time::Instant::now();
            match what.as_str() {
                "energy" => {
                    let e = evaluate_with(m, &spec, Precision::F64, Parts::Total).map_err(|e| e.to_string())?;
                    e.vouch(m, &spec).map_err(|u| u.to_string())?;
                }
                "energy-bare" => {
                    hotmesh::energy::energy_par::<f64>(m, &spec).map_err(|e| e.to_string())?;
                }
                "hvp" => {
                    hotmesh::grad::hvp(m, &spec, &direction, hotmesh::grad::Wrt::All, None).map_err(|e| e.to_string())?;
                }
                "gradient" => {
                    hotmesh::grad::gradient(m, &spec, method, hotmesh::grad::Wrt::All, None).map_err(|e| e.to_string())?;
                }
                other => return Err(format!("unknown call {other:?}")),
            }
            best = best.min(t.elapsed().as_secs_f64());
        }
        Ok(best)
    })
}

#[pymodule]
fn _hotmesh(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(_rust_seconds, m)?)?;
    m.add_class::<Mesh>()?;
    m.add_class::<Energy>()?;
    m.add_function(wrap_pyfunction!(load, m)?)?;
    m.add_function(wrap_pyfunction!(regular, m)?)?;
    m.add_function(wrap_pyfunction!(generate, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}

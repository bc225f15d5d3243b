//! What a picture shows, apart from how it is drawn: plain data, built with or without the
//! `plot` feature, so studies and the command line can describe their figures either way.
//!
//! ```
//! use hotmesh::plot::{plot_mesh_svg, MeshPlotOptions};
//! // A small picture without the power dual.
//! let options = MeshPlotOptions { width: 200, height: 200, dual: false, ..MeshPlotOptions::default() };
//! let svg = plot_mesh_svg(&hotmesh::testmeshes::fig51(), &options)?;
//! assert!(svg.contains("width=\"200\""));
//! # Ok::<(), hotmesh::plot::PlotError>(())
//! ```

use crate::landscape::Provenance;
use crate::mesh::{LabeledMesh, VertexId};

/// What to draw over a contour map.
#[derive(Clone, Debug, Default)]
pub struct Overlay {
    /// Mesh edges to draw, as segments.
    pub edges: Vec<([f64; 2], [f64; 2])>,
    /// A closed polygon (the kernel), drawn as a dashed-looking thick outline.
    pub kernel: Vec<[f64; 2]>,
    /// The moving vertex's original position.
    pub vertex: Option<[f64; 2]>,
    /// Further labeled points (e.g. a witness, barrier roots).
    pub marks: Vec<([f64; 2], String)>,
}

impl Overlay {
    /// The mesh edges, the kernel of `v` (if it has one) and `v` itself.
    pub fn of_mesh(mesh: &LabeledMesh, v: VertexId, with_kernel: bool) -> Self {
        let topo = &mesh.topology;
        let edges = (0..topo.n_edges())
            .map(|e| {
                let [a, b] = topo.edge(crate::mesh::EdgeId::new(e));
                (mesh.point(a), mesh.point(b))
            })
            .collect();
        let kernel = if with_kernel {
            crate::landscape::kernel::<f64>(mesh, v).map(|k| k.vertices).unwrap_or_default()
        } else {
            vec![]
        };
        Overlay { edges, kernel, vertex: Some(mesh.point(v)), marks: vec![] }
    }
}

/// Options of [`contour_map`](super::contour_map).
#[derive(Clone, Debug)]
pub struct ContourOptions {
    /// The title above the map.
    pub title: String,
    /// Number of isolines.
    pub levels: usize,
    /// Picture size in pixels.
    pub size: (u32, u32),
    /// Values above this quantile share the top color (so a blow-up does not flatten the rest).
    pub clip_quantile: f64,
}

impl Default for ContourOptions {
    fn default() -> Self {
        ContourOptions { title: String::new(), levels: 14, size: (900, 760), clip_quantile: 1.0 }
    }
}

/// One curve of a [`curve_plot`](super::curve_plot).
#[derive(Clone, Debug)]
pub struct Series {
    /// The legend entry.
    pub label: String,
    /// The abscissae.
    pub x: Vec<f64>,
    /// The ordinates (None: no value there, a gap in the curve).
    pub y: Vec<Option<f64>>,
}

/// Options of [`curve_plot`](super::curve_plot).
#[derive(Clone, Debug)]
pub struct CurveOptions {
    /// The title above the plot.
    pub title: String,
    /// The x axis label.
    pub x_label: String,
    /// The y axis label.
    pub y_label: String,
    /// A logarithmic x axis.
    pub log_x: bool,
    /// Plot `log10 |y|` (for blow-up curves).
    pub log_abs_y: bool,
    /// Picture size in pixels.
    pub size: (u32, u32),
    /// Points to mark (a witness), with labels.
    pub marks: Vec<([f64; 2], String)>,
    /// A line of provenance under the plot.
    pub caption: String,
}

impl Default for CurveOptions {
    fn default() -> Self {
        CurveOptions {
            title: String::new(),
            x_label: "x".into(),
            y_label: "energy".into(),
            log_x: false,
            log_abs_y: false,
            size: (900, 600),
            marks: vec![],
            caption: String::new(),
        }
    }
}

/// What to draw.
#[derive(Clone, Debug, PartialEq)]
pub struct MeshPlotOptions {
    /// Picture width in pixels.
    pub width: u32,
    /// Picture height in pixels.
    pub height: u32,
    /// The margin around the fitted bounds, as a fraction of their larger side.
    pub margin: f64,
    /// Draw the power dual.
    pub dual: bool,
    /// Mark the vertices with dots.
    pub vertices: bool,
}

impl Default for MeshPlotOptions {
    fn default() -> Self {
        MeshPlotOptions {
            width: 800,
            height: 800,
            margin: 0.05,
            dual: true,
            vertices: true,
        }
    }
}


/// One labelled point of a [`scatter_plot`](super::scatter_plot).
#[derive(Clone, Debug)]
pub struct LabeledPoint {
    /// The label drawn beside the dot.
    pub label: String,
    /// Its x.
    pub x: f64,
    /// Its y.
    pub y: f64,
}

/// Options of [`scatter_plot`](super::scatter_plot): log-log axes, one labelled dot per point.
#[derive(Clone, Debug)]
pub struct ScatterOptions {
    /// The title above the plot.
    pub title: String,
    /// The x axis label.
    pub x_label: String,
    /// The y axis label.
    pub y_label: String,
    /// Picture size in pixels.
    pub size: (u32, u32),
}

impl Default for ScatterOptions {
    fn default() -> Self {
        ScatterOptions { title: String::new(), x_label: "x".into(), y_label: "y".into(), size: (900, 640) }
    }
}

/// The caption of a provenance, for curve plots.
pub fn caption(p: &Provenance) -> String {
    p.caption()
}

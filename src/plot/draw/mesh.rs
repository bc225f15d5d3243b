//! A mesh and its power dual, as SVG or PNG.
//!
//! The dual drawn is the one of \[G\]: segments joining the weighted circumcenters of the two
//! triangles on each interior edge, and on a boundary edge the segment from its triangle's
//! weighted circumcenter to the edge's weighted projection point `w(σ) = x_i + d_ij ê`. Inverted
//! (clockwise) triangles are filled in red, zero-area ones outlined in orange. The view fits
//! the points (and the dual, where it stays near them) with a margin, at equal scales in x and y
//! (y up).

use crate::plot::{MeshPlotOptions, PlotError};
use crate::mesh::{LabeledMesh, TriangleId};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

const FILL: RGBColor = RGBColor(222, 232, 245);
const INVERTED: RGBColor = RGBColor(240, 110, 100);
const DEGENERATE: RGBColor = RGBColor(255, 140, 0);
const EDGE: RGBColor = RGBColor(40, 40, 40);
const DUAL: RGBColor = RGBColor(20, 110, 200);

/// Writes the picture; the extension picks SVG (`.svg`) or PNG (`.png`).
pub fn plot_mesh(
    path: impl AsRef<Path>,
    mesh: &LabeledMesh,
    options: &MeshPlotOptions,
) -> Result<(), PlotError> {
    let path = path.as_ref();
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let size = (options.width.max(16), options.height.max(16));
    match ext.as_deref() {
        Some("svg") => {
            let s = plot_mesh_svg(mesh, options)?;
            std::fs::write(path, s).map_err(|source| PlotError::Io {
                path: path.to_path_buf(),
                source,
            })
        }
        Some("png") => {
            // Check writability first: plotters reports a failed PNG write only as a string.
            std::fs::write(path, b"").map_err(|source| PlotError::Io {
                path: path.to_path_buf(),
                source,
            })?;
            let root = BitMapBackend::new(path, size).into_drawing_area();
            draw(&root, mesh, options).map_err(|message| PlotError::Draw {
                path: path.to_path_buf(),
                message,
            })?;
            root.present().map_err(|e| PlotError::Draw {
                path: path.to_path_buf(),
                message: e.to_string(),
            })
        }
        _ => Err(PlotError::UnknownFormat {
            path: path.to_path_buf(),
        }),
    }
}

/// The picture as an SVG document.
pub fn plot_mesh_svg(mesh: &LabeledMesh, options: &MeshPlotOptions) -> Result<String, PlotError> {
    let mut s = String::new();
    {
        let size = (options.width.max(16), options.height.max(16));
        let root = SVGBackend::with_string(&mut s, size).into_drawing_area();
        draw(&root, mesh, options).map_err(|message| PlotError::Draw {
            path: "<svg>".into(),
            message,
        })?;
        root.present().map_err(|e| PlotError::Draw {
            path: "<svg>".into(),
            message: e.to_string(),
        })?;
    }
    Ok(s)
}

/// The weighted circumcenter from the geometry kernel; `None` for a zero-area triangle or one
/// whose circumcenter overflows.
fn weighted_circumcenter(p: [[f64; 2]; 3], w: [f64; 3]) -> Option<[f64; 2]> {
    let c = crate::geometry::triangle_geometry(&p, &w)
        .ok()?
        .circumcenter;
    (c[0].is_finite() && c[1].is_finite()).then_some(c)
}

/// The dual segments: circumcenter to circumcenter across interior edges, circumcenter to the
/// weighted projection point on boundary edges.
fn dual_segments(mesh: &LabeledMesh) -> Vec<[[f64; 2]; 2]> {
    let centers: Vec<Option<[f64; 2]>> = mesh
        .topology
        .triangle_ids()
        .map(|t| {
            let v = mesh.topology.triangle(t);
            weighted_circumcenter(v.map(|v| mesh.point(v)), v.map(|v| mesh.weight(v)))
        })
        .collect();
    let mut out = Vec::new();
    for e in mesh.topology.edge_ids() {
        match mesh.topology.edge_sides(e) {
            [Some(a), Some(b)] => {
                if let (Some(p), Some(q)) =
                    (centers[a.triangle.index()], centers[b.triangle.index()])
                {
                    out.push([p, q]);
                }
            }
            [Some(a), None] => {
                let Some(c) = centers[a.triangle.index()] else {
                    continue;
                };
                let [i, j] = mesh.topology.edge(e);
                let (xi, xj) = (mesh.point(i), mesh.point(j));
                let d = [xj[0] - xi[0], xj[1] - xi[1]];
                let l2 = d[0] * d[0] + d[1] * d[1];
                if l2 == 0.0 {
                    continue;
                }
                // d_ij / L = (L² + w_i - w_j) / (2 L²).
                let s = (l2 + mesh.weight(i) - mesh.weight(j)) / (2.0 * l2);
                out.push([c, [xi[0] + s * d[0], xi[1] + s * d[1]]]);
            }
            _ => {}
        }
    }
    out
}

/// Bounds `[x0, x1, y0, y1]` fitted to the points and to the dual points that stay within the
/// points' extent, widened by the margin and to the picture's aspect ratio.
fn fit_bounds(mesh: &LabeledMesh, dual: &[[[f64; 2]; 2]], options: &MeshPlotOptions) -> [f64; 4] {
    let mut b = [
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    ];
    let add = |b: &mut [f64; 4], p: [f64; 2]| {
        b[0] = b[0].min(p[0]);
        b[1] = b[1].max(p[0]);
        b[2] = b[2].min(p[1]);
        b[3] = b[3].max(p[1]);
    };
    for &p in &mesh.labels.points {
        add(&mut b, p);
    }
    let size = (b[1] - b[0]).max(b[3] - b[2]);
    let near = [b[0] - size, b[1] + size, b[2] - size, b[3] + size];
    for s in dual {
        for &p in s {
            if p[0] >= near[0] && p[0] <= near[1] && p[1] >= near[2] && p[1] <= near[3] {
                add(&mut b, p);
            }
        }
    }
    let mut dx = b[1] - b[0];
    let mut dy = b[3] - b[2];
    let side = dx.max(dy);
    let side = if side > 0.0 { side } else { 1.0 };
    let m = options.margin.max(0.0) * side;
    let (cx, cy) = ((b[0] + b[1]) / 2.0, (b[2] + b[3]) / 2.0);
    dx = dx.max(side * 1e-9) + 2.0 * m;
    dy = dy.max(side * 1e-9) + 2.0 * m;
    // Equal scales: widen whichever range is short for the picture's aspect ratio.
    let aspect = options.width.max(16) as f64 / options.height.max(16) as f64;
    if dx / dy < aspect {
        dx = dy * aspect;
    } else {
        dy = dx / aspect;
    }
    [cx - dx / 2.0, cx + dx / 2.0, cy - dy / 2.0, cy + dy / 2.0]
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    mesh: &LabeledMesh,
    options: &MeshPlotOptions,
) -> Result<(), String> {
    if mesh.n_vertices() == 0 {
        return Err(PlotError::Empty.to_string());
    }
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(e)?;
    let dual = if options.dual {
        dual_segments(mesh)
    } else {
        Vec::new()
    };
    let [x0, x1, y0, y1] = fit_bounds(mesh, &dual, options);
    if ![x0, x1, y0, y1].iter().all(|b| b.is_finite())
        || !(x1 - x0).is_finite()
        || !(y1 - y0).is_finite()
    {
        return Err(
            "the coordinates are too large to fit a view (their extent overflows f64)".into(),
        );
    }
    let mut chart = ChartBuilder::on(root)
        .margin(0)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(e)?;
    let pt = |p: [f64; 2]| (p[0], p[1]);
    let corners = |t: TriangleId| mesh.topology.triangle(t).map(|v| pt(mesh.point(v)));
    let degenerate: std::collections::HashSet<TriangleId> =
        mesh.zero_area_triangles().into_iter().collect();
    // Inverted triangles last, so that they show on top of any triangle they overlap.
    for inverted in [false, true] {
        chart
            .draw_series(
                mesh.topology
                    .triangle_ids()
                    .filter(|t| {
                        !degenerate.contains(t) && (mesh.doubled_signed_area(*t) < 0.0) == inverted
                    })
                    .map(|t| {
                        let color = if inverted {
                            INVERTED.mix(0.8)
                        } else {
                            FILL.mix(1.0)
                        };
                        Polygon::new(corners(t).to_vec(), color.filled())
                    }),
            )
            .map_err(e)?;
    }
    chart
        .draw_series(mesh.topology.edges().iter().map(|&[a, b]| {
            PathElement::new(
                vec![pt(mesh.point(a)), pt(mesh.point(b))],
                EDGE.stroke_width(1),
            )
        }))
        .map_err(e)?;
    chart
        .draw_series(degenerate.iter().map(|&t| {
            let mut c = corners(t).to_vec();
            c.push(c[0]);
            PathElement::new(c, DEGENERATE.stroke_width(3))
        }))
        .map_err(e)?;
    chart
        .draw_series(
            dual.iter()
                .map(|s| PathElement::new(vec![pt(s[0]), pt(s[1])], DUAL.stroke_width(1))),
        )
        .map_err(e)?;
    if options.vertices {
        chart
            .draw_series(
                mesh.labels
                    .points
                    .iter()
                    .map(|&p| Circle::new(pt(p), 3, EDGE.filled())),
            )
            .map_err(e)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weighted_circumcenter_equalizes_power() {
        let p = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]];
        assert_eq!(weighted_circumcenter(p, [0.0; 3]), Some([0.5, 0.5]));
        let w = [0.1, -0.3, 0.7];
        let c = weighted_circumcenter(p, w).unwrap();
        let pow = |k: usize| (c[0] - p[k][0]).powi(2) + (c[1] - p[k][1]).powi(2) - w[k];
        assert!((pow(0) - pow(1)).abs() < 1e-12 && (pow(0) - pow(2)).abs() < 1e-12);
        assert_eq!(
            weighted_circumcenter([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]], [0.0; 3]),
            None
        );
    }

    #[test]
    fn dual_of_a_square_has_one_interior_and_four_boundary_segments() {
        let p = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        let m = LabeledMesh::from_arrays(&p, None, &[[0, 1, 2], [0, 2, 3]]).unwrap();
        let d = dual_segments(&m);
        assert_eq!(d.len(), 5);
        // Both circumcenters are the square's centre; boundary segments end at edge midpoints.
        assert!(d.iter().any(|s| s[1] == [0.5, 0.0]) && d.iter().any(|s| s[1] == [1.0, 0.5]));
        assert!(d.iter().all(|s| s[0] == [0.5, 0.5]));
    }
}

//! Mesh pictures: SVG and PNG of the bundled fixture, inverted triangles in their own colour.

use hotmesh::io::{load, LoadOptions};
use hotmesh::mesh::{LabeledMesh, VertexId};
use hotmesh::plot::{plot_mesh, plot_mesh_svg, MeshPlotOptions};
use std::path::Path;

fn fixture() -> LabeledMesh {
    let p = Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/examples/hot_fig1/HOT_fig1"
    ));
    load(p, &LoadOptions::default()).unwrap().mesh
}

#[test]
fn svg_and_png_of_the_fixture() {
    let m = fixture();
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("m.svg");
    let png = dir.path().join("m.png");
    let opts = MeshPlotOptions {
        width: 300,
        height: 200,
        ..Default::default()
    };
    plot_mesh(&svg, &m, &opts).unwrap();
    plot_mesh(&png, &m, &opts).unwrap();
    let s = std::fs::read_to_string(&svg).unwrap();
    assert!(
        s.starts_with("<svg") && s.contains("polygon"),
        "{}",
        &s[..s.len().min(200)]
    );
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[1..4], b"PNG");
    // Not inverted: the inverted colour does not appear.
    assert!(!s.to_uppercase().contains("#F06E64"));
    assert!(plot_mesh(dir.path().join("m.gif"), &m, &opts).is_err());
}

#[test]
fn an_inverted_triangle_gets_its_colour() {
    let p = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
    let m = LabeledMesh::from_arrays(&p, Some(&[0.0, 0.1, 0.0, -0.2]), &[[0, 1, 2], [0, 2, 3]])
        .unwrap();
    let folded = m.with_vertex_moved(VertexId(3), [1.0, 0.2]);
    let s = plot_mesh_svg(&folded, &MeshPlotOptions::default()).unwrap();
    assert!(
        s.to_uppercase().contains("#F06E64"),
        "inverted fill missing"
    );
    // A degenerate triangle does not break drawing.
    let flat = m.with_vertex_moved(VertexId(3), [0.5, 0.5]);
    plot_mesh_svg(&flat, &MeshPlotOptions::default()).unwrap();
}

/// Writes pictures for a look: `HOTMESH_PICS=/some/dir cargo test --test suite plot_mesh::`.
#[test]
fn write_pictures_for_inspection() {
    let Some(dir) = std::env::var_os("HOTMESH_PICS") else {
        return;
    };
    let dir = Path::new(&dir);
    let m = fixture();
    plot_mesh(
        dir.join("hot_fig1.png"),
        &m,
        &MeshPlotOptions {
            width: 500,
            height: 500,
            ..Default::default()
        },
    )
    .unwrap();
    let folded = m.with_vertex_moved(VertexId(9), [420.0, 420.0]);
    plot_mesh(
        dir.join("hot_fig1_folded.png"),
        &folded,
        &MeshPlotOptions {
            width: 500,
            height: 400,
            ..Default::default()
        },
    )
    .unwrap();
}

#[test]
fn extreme_coordinates_give_an_error_not_a_panic() {
    let p = [[-1e308, 0.0], [1e308, 0.0], [0.0, 1e308]];
    let m = LabeledMesh::from_arrays(&p, None, &[[0, 1, 2]]).unwrap();
    assert!(plot_mesh_svg(&m, &MeshPlotOptions::default()).is_err());
    let p = [[0.0, 0.0], [1e-300, 0.0], [0.0, 1e-300]];
    let m = LabeledMesh::from_arrays(&p, None, &[[0, 1, 2]]).unwrap();
    let _ = plot_mesh_svg(&m, &MeshPlotOptions::default());
}

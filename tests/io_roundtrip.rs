//! Every writer that has a reader reads back what it wrote; the bundled reference fixture loads.

use hotmesh::io::{load, save, Field, Format, LoadOptions};
use hotmesh::mesh::LabeledMesh;
use std::path::Path;

fn fixture() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/examples/hot_fig1/HOT_fig1"))
}

/// A small mesh with awkward numbers and non-zero weights, counter-clockwise.
fn sample() -> LabeledMesh {
    let p = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.1 + 0.2, 1.0 / 3.0], [-2.5e-7, 1e10]];
    let w = [0.0, 0.25, -1.5, 1.0 / 7.0, 3e-300, 2.0];
    let t = [[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4], [3, 2, 5]];
    LabeledMesh::from_arrays(&p, Some(&w), &t).unwrap()
}

fn same(a: &LabeledMesh, b: &LabeledMesh) {
    assert_eq!(a.labels.points.len(), b.labels.points.len());
    for (p, q) in a.labels.points.iter().zip(&b.labels.points) {
        assert_eq!(p.map(f64::to_bits), q.map(f64::to_bits));
    }
    for (p, q) in a.labels.weights.iter().zip(&b.labels.weights) {
        assert_eq!(p.to_bits(), q.to_bits());
    }
    assert_eq!(a.topology.triangles(), b.topology.triangles());
}

#[test]
fn hot_fig1_fixture_loads_and_is_flipped() {
    let l = load(fixture(), &LoadOptions::default()).unwrap();
    assert_eq!(l.format, Format::Reference);
    assert_eq!(l.mesh.n_vertices(), 10);
    assert_eq!(l.mesh.n_triangles(), 11);
    assert_eq!(l.orientation.flipped.len(), 11, "the fixture is clockwise in y-up coordinates");
    assert!(l.orientation.inverted.is_empty());
    assert!(l.warnings.iter().any(|w| w.contains("orientation normalized")), "{:?}", l.warnings);
    assert_eq!(l.mesh.labels.points[0], [344.0, 170.0]);
    // Naming one of the three files works too.
    let p = fixture().with_file_name("HOT_fig1_triangles.txt");
    assert_eq!(load(p, &LoadOptions::default()).unwrap().mesh, l.mesh);
}

fn round_trip(name: &str, options: &LoadOptions) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join(name);
    let m = sample();
    let energy: Vec<f64> = (0..m.n_triangles()).map(|t| t as f64 * 0.5 + 0.1).collect();
    let extra: Vec<f64> = (0..m.n_vertices()).map(|v| v as f64).collect();
    save(&path, &m, &[Field::cell("energy", &energy), Field::point("index", &extra)]).unwrap();
    let l = load(&path, options).unwrap();
    same(&m, &l.mesh);
    assert!(l.orientation.flipped.is_empty());
    assert!(l.warnings.iter().all(|w| !w.contains("orientation")), "{:?}", l.warnings);
}

#[test]
fn json_round_trip() {
    round_trip("m.json", &LoadOptions::default());
}

#[test]
fn node_ele_round_trip() {
    round_trip("m.node", &LoadOptions::default());
    round_trip("m.ele", &LoadOptions { node_weight_attribute: Some(0), ..Default::default() });
}

#[test]
fn msh41_round_trip() {
    round_trip("m.msh", &LoadOptions::default());
}

#[test]
fn reference_fixture_round_trips_through_every_writer() {
    let l = load(fixture(), &LoadOptions::default()).unwrap();
    let dir = tempfile::tempdir().unwrap();
    for name in ["f.json", "f.node", "f.msh"] {
        let path = dir.path().join(name);
        save(&path, &l.mesh, &[]).unwrap();
        same(&l.mesh, &load(&path, &LoadOptions::default()).unwrap().mesh);
    }
}

#[test]
fn vtu_is_written_with_fields() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("m.vtu");
    let m = sample();
    let energy = vec![1.0, f64::INFINITY, 3.0, 4.0, 5.0];
    save(&path, &m, &[Field::cell("energy <star1>", &energy)]).unwrap();
    let s = std::fs::read_to_string(&path).unwrap();
    assert!(s.contains("NumberOfPoints=\"6\" NumberOfCells=\"5\""));
    assert!(s.contains("Name=\"weight\""));
    assert!(s.contains("Name=\"energy &lt;star1&gt;\""));
    assert!(s.contains(" inf "));
    // A field of the wrong length is refused.
    let err = save(&path, &m, &[Field::cell("e", &[1.0])]).unwrap_err();
    assert!(err.to_string().contains("expected 5"), "{err}");
}

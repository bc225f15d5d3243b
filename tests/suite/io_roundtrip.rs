//! Every writer that has a reader reads back what it wrote; the bundled reference fixture loads.

use hotmesh::io::{load, save, Field, Format, LoadOptions};
use hotmesh::mesh::LabeledMesh;
use std::path::Path;

fn fixture() -> &'static Path {
    Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/examples/hot_fig1/HOT_fig1"
    ))
}

/// A small mesh with awkward numbers and non-zero weights, counter-clockwise.
fn sample() -> LabeledMesh {
    let p = [
        [0.0, 0.0],
        [1.0, 0.0],
        [1.0, 1.0],
        [0.0, 1.0],
        [0.1 + 0.2, 1.0 / 3.0],
        [-2.5e-7, 1e10],
    ];
    let w = [0.0, 0.25, -1.5, 1.0 / 7.0, 3e-300, 2.0];
    let t = [[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4], [3, 2, 5]];
    LabeledMesh::from_arrays(&p, Some(&w), &t).unwrap()
}

/// Fails with every warning listed unless one of them contains `needle`.
fn assert_warned(loaded: &hotmesh::io::Loaded, needle: &str) {
    assert!(
        loaded.warnings.iter().any(|w| w.contains(needle)),
        "no warning contains {needle:?}: {:?}",
        loaded.warnings
    );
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
    assert_eq!(
        l.orientation.flipped.len(),
        11,
        "the fixture is clockwise in y-up coordinates"
    );
    assert!(l.orientation.inverted.is_empty());
    assert_warned(&l, "orientation normalized");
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
    save(
        &path,
        &m,
        &[
            Field::cell("energy", &energy),
            Field::point("index", &extra),
        ],
    )
    .unwrap();
    let l = load(&path, options).unwrap();
    same(&m, &l.mesh);
    assert!(l.orientation.flipped.is_empty());
    assert!(
        l.warnings.iter().all(|w| !w.contains("orientation")),
        "{:?}",
        l.warnings
    );
}

#[test]
fn json_round_trip() {
    round_trip("m.json", &LoadOptions::default());
}

#[test]
fn node_ele_round_trip() {
    round_trip("m.node", &LoadOptions::default());
    round_trip(
        "m.ele",
        &LoadOptions {
            node_weight_attribute: Some(0),
            ..Default::default()
        },
    );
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

// ---- Readers of formats without a writer, and the notices they collect. ----

fn load_text(name: &str, text: &str) -> hotmesh::io::Loaded {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join(name);
    std::fs::write(&path, text).unwrap();
    load(&path, &LoadOptions::default()).unwrap_or_else(|e| panic!("{e}"))
}

const SQUARE: [[f64; 2]; 4] = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];

#[test]
fn msh22_with_other_elements_and_arbitrary_tags() {
    let text = "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$PhysicalNames\n1\n2 1 \"domain\"\n$EndPhysicalNames\n\
$Nodes\n4\n10 0 0 0\n20 1 0 0\n30 1 1 0\n40 0 1 0\n$EndNodes\n$Elements\n5\n\
1 15 2 0 1 10\n2 1 2 0 1 10 20\n3 1 2 0 1 20 30\n4 2 2 1 1 10 20 30\n5 2 2 1 1 10 30 40\n$EndElements\n";
    let l = load_text("m.msh", text);
    assert_eq!(l.mesh.labels.points, SQUARE.to_vec());
    assert_eq!(l.mesh.n_triangles(), 2);
    assert_warned(&l, "m.msh:18: ignored 2 element(s) of type 1 (line)");
    assert_warned(&l, "m.msh:17: ignored 1 element(s) of type 15");
}

#[test]
fn msh41_with_entities_and_parametric_nodes() {
    let text = "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Entities\n0 0 1 0\n1 0 0 0 1 1 0 0 0\n$EndEntities\n\
$Nodes\n2 4 1 4\n2 1 1 3\n1\n2\n3\n0 0 0 0.1 0.2\n1 0 0 0.3 0.4\n1 1 0 0.5 0.6\n2 1 0 1\n4\n0 1 0\n$EndNodes\n\
$Elements\n2 3 1 3\n1 1 1 1\n9 1 2\n2 1 2 2\n1 1 2 3\n2 1 3 4\n$EndElements\n";
    let l = load_text("m.msh", text);
    assert_eq!(l.mesh.labels.points, SQUARE.to_vec());
    assert_eq!(l.mesh.n_triangles(), 2);
    assert_eq!(l.warnings.len(), 1, "{:?}", l.warnings);
}

#[test]
fn obj_fans_polygons_and_resolves_negative_indices() {
    let text = "# a square as one quad, then a triangle by negative indices\nmtllib x.mtl\no sq\n\
v 0 0 5\nv 1 0 5\nv 1 1 5\nv 0 1 5\nvn 0 0 1\nf 1//1 2//1 3//1 4//1\nv 2 0.5 0\nf -4/1/1 -1 -3\n";
    let l = load_text("m.obj", text);
    assert_eq!(l.mesh.n_vertices(), 5);
    assert_eq!(l.mesh.n_triangles(), 3);
    assert_warned(&l, "m.obj:9: 1 polygon(s)");
    assert_warned(&l, "\"vn\"");
    assert!(l.orientation.inverted.is_empty(), "{:?}", l.warnings);
}

#[test]
fn off_fans_polygons_and_ignores_colours() {
    let l = load_text(
        "m.off",
        "OFF\n# comment\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3 255 0 0\n",
    );
    assert_eq!(l.mesh.labels.points, SQUARE.to_vec());
    assert_eq!(l.mesh.n_triangles(), 2);
    assert_eq!(l.warnings.len(), 1, "{:?}", l.warnings);
    let l = load_text("n.off", "OFF 3 1 0\n0 0 0\n0 1 0\n1 0 0\n3 0 1 2");
    assert_eq!(l.orientation.flipped.len(), 1);
}

#[test]
fn zero_area_and_unreferenced_vertices_are_warnings() {
    let text = "{\"points\": [[0,0],[1,0],[2,0],[0,1],[5,5]],\n \"triangles\": [\n [0,1,3],\n [1,2,3],\n [0,2,1]]}";
    let l = load_text("m.json", text);
    assert_warned(&l, "m.json:5: 1 triangle(s) of zero area: [0, 2, 1] (as written)");
    assert_warned(&l, "m.json:1: 1 vertex/vertices not used by any triangle (0-based: 4)");
    assert_eq!(l.orientation.degenerate.len(), 1);
}

#[test]
fn triangle_node_attributes_one_based_and_quadratic() {
    let dir = tempfile::tempdir().unwrap();
    let node = dir.path().join("q.node");
    std::fs::write(
        &node,
        "4 2 2 1\n1 0 0 7 0.5 1\n2 1 0 7 0.25 1\n3 1 1 7 0 1\n4 0 1 7 -1 1\n",
    )
    .unwrap();
    std::fs::write(
        dir.path().join("q.ele"),
        "2 6 1\n1 1 2 3 1 2 3 9\n2 1 3 4 1 3 4 9\n",
    )
    .unwrap();
    let l = load(&node, &LoadOptions::default()).unwrap();
    assert_eq!(l.mesh.labels.weights, vec![0.0; 4]);
    assert_warned(&l, "2 node attributes ignored");
    assert_warned(&l, "mid-edge nodes");
    let l = load(
        &node,
        &LoadOptions {
            node_weight_attribute: Some(1),
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(l.mesh.labels.weights, vec![0.5, 0.25, 0.0, -1.0]);
    assert_eq!(l.mesh.topology.triangles()[1].map(|v| v.index()), [0, 2, 3]);
    let e = load(
        &node,
        &LoadOptions {
            node_weight_attribute: Some(2),
            ..Default::default()
        },
    )
    .unwrap_err();
    assert!(e.to_string().contains("q.node:1: "), "{e}");
}

#[test]
fn forced_format_and_no_normalization() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("mesh.data");
    std::fs::write(
        &path,
        "{\"points\": [[0,0],[0,1],[1,0]], \"triangles\": [[0,1,2]]}",
    )
    .unwrap();
    let opts = LoadOptions {
        format: Some(Format::Json),
        normalize_orientation: false,
        ..Default::default()
    };
    let l = load(&path, &opts).unwrap();
    assert!(l.orientation.flipped.is_empty());
    assert!(l.mesh.doubled_signed_area(hotmesh::mesh::TriangleId(0)) < 0.0);
    assert!(load(&path, &LoadOptions::default()).is_err());
}

#[test]
fn off_writer_round_trips_an_unweighted_mesh_and_refuses_weights() {
    let dir = tempfile::tempdir().unwrap();
    let weighted = sample();
    let path = dir.path().join("m.off");
    let err = save(&path, &weighted, &[]).unwrap_err().to_string();
    assert!(err.contains("OFF cannot hold weights"), "{err}");
    assert!(!path.exists(), "nothing written when refused");
    let plain = LabeledMesh::from_arrays(&weighted.labels.points, None, &weighted.topology.triangles().iter().map(|t| t.map(|v| v.index())).collect::<Vec<_>>()).unwrap();
    save(&path, &plain, &[]).unwrap();
    let back = load(&path, &LoadOptions::default()).unwrap();
    assert_eq!(back.format, Format::Off);
    same(&plain, &back.mesh);
    let field = [0.0; 5];
    assert!(save(&path, &plain, &[Field::cell("e", &field)]).is_err(), "fields have no place in OFF");
}

#[test]
fn load_from_a_string_names_it_in_messages_and_matches_the_file_reader() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("m.json");
    save(&path, &sample(), &[]).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    let from_str = hotmesh::io::load_str(&text, Format::Json, "inline.json", &LoadOptions::default()).unwrap();
    same(&load(&path, &LoadOptions::default()).unwrap().mesh, &from_str.mesh);
    let bad = hotmesh::io::load_str("{\"points\": [[0, 0]], \"triangles\": [[0, 1, 2]]}", Format::Json, "inline.json", &LoadOptions::default());
    let msg = bad.unwrap_err().to_string();
    assert!(msg.starts_with("inline.json:"), "{msg}");
    let multi = hotmesh::io::load_str("1 0 0\n", Format::Triangle, "x.node", &LoadOptions::default());
    assert!(multi.unwrap_err().to_string().contains("not from a stream"));
}

//! `hotmesh generate` on a polygon file: the mesh written, and a bad file refused with its line.

#[test]
fn cli_generates_a_polygon_with_a_hole_and_rejects_bad_files() {
    let dir = tempfile::tempdir().unwrap();
    let poly = dir.path().join("ring.poly");
    std::fs::write(&poly, "# a square with a hole\n0 0\n4 0\n4 4\n0 4\nhole\n1 1\n1 3\n3 3\n3 1\n").unwrap();
    let out = dir.path().join("m.json");
    let o = assert_cmd::Command::cargo_bin("hotmesh")
        .unwrap()
        .args(["generate", "polygon"])
        .arg(&poly)
        .args(["--vertices", "400", "--jitter", "0.2", "--seed", "3", "--json", "-o"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let got = v["vertices"].as_u64().unwrap() as usize;
    assert!(got.abs_diff(400) * 20 <= 400);
    let m = hotmesh::io::load(&out, &Default::default()).unwrap().mesh;
    assert_eq!(m.n_vertices(), got);
    assert_eq!(m.topology.euler_characteristic(), 0);
    let bad = dir.path().join("bad.poly");
    std::fs::write(&bad, "0 0\n1 0\n1 1 1\n").unwrap();
    let o = assert_cmd::Command::cargo_bin("hotmesh")
        .unwrap()
        .args(["generate", "polygon"])
        .arg(&bad)
        .args(["--vertices", "100", "-o"])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains(&format!("{}:3:", bad.display())), "{err}");
}

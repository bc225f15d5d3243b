//! The DEC commands as a user meets them: `dec --stars` in every format, `convergence`, bad
//! input.

use crate::hotmesh;
use serde_json::Value;


fn run(args: &[&str]) -> std::process::Output {
    hotmesh().args(args).output().unwrap()
}

fn ok(args: &[&str]) -> String {
    let out = run(args);
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).unwrap()
}

/// Runs `args`, which must fail on the user's input: exit 2 and a message containing `says`.
fn fails_with(args: &[&str], says: &str) {
    let out = run(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    assert!(err.contains(says), "{args:?}: expected {says:?} in: {err}");
}

const MESH: &str = "examples/hot_fig1/HOT_fig1";

#[test]
fn dec_writes_the_stars_as_csv_json_and_vtu() {
    let dir = tempfile::tempdir().unwrap();
    let summary: Value = serde_json::from_str(&ok(&["dec", MESH, "--json"])).unwrap();
    let s = &summary["summary"];
    let (nv, ne, nt) = (s["n_vertices"].as_u64().unwrap(), s["n_edges"].as_u64().unwrap(), s["n_triangles"].as_u64().unwrap());
    let area = s["mesh_area"].as_f64().unwrap();
    assert!((s["star0_sum"].as_f64().unwrap() - area).abs() < 1e-12 * area);

    let csv = dir.path().join("stars.csv");
    ok(&["dec", MESH, "--stars", "-o", csv.to_str().unwrap()]);
    let text = std::fs::read_to_string(&csv).unwrap();
    let count = |k: &str| text.lines().filter(|l| l.starts_with(&format!("{k},"))).count() as u64;
    assert_eq!((count("0"), count("1"), count("2")), (nv, ne, nt));

    let js = dir.path().join("stars.json");
    ok(&["dec", MESH, "--stars", "-o", js.to_str().unwrap()]);
    let v: Value = serde_json::from_str(&std::fs::read_to_string(&js).unwrap()).unwrap();
    let star0: Vec<f64> = v["star0"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    assert_eq!(star0.len() as u64, nv);
    assert!((star0.iter().sum::<f64>() - area).abs() < 1e-12 * area);
    assert_eq!(v["star1"].as_array().unwrap().len() as u64, ne);

    let vtu = dir.path().join("stars.vtu");
    ok(&["dec", MESH, "--stars", "-o", vtu.to_str().unwrap()]);
    let x = std::fs::read_to_string(&vtu).unwrap();
    assert!(x.contains(&format!("NumberOfCells=\"{}\"", nt + ne)));
    for name in ["star0", "star1", "star2", "cell_kind"] {
        assert!(x.contains(&format!("Name=\"{name}\"")), "{name}");
    }
}

#[test]
fn dec_refuses_bad_output_and_input_with_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("stars.txt");
    let out = run(&["dec", MESH, "--stars", "-o", bad.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("stars.txt"));
    let out = run(&["dec", "no/such/mesh.json"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no/such/mesh.json"));
}

#[test]
fn convergence_writes_csv_report_and_picture() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("conv");
    let v: Value = serde_json::from_str(&ok(&[
        "convergence", "--domain", "square", "--levels", "3", "--base", "200", "--out", out.to_str().unwrap(), "--json",
    ]))
    .unwrap();
    let r = &v["reports"][0];
    assert!(r["order_l2"].as_f64().unwrap() > 1.7, "{r}");
    // Issue 27: every level's norms and both orders carry rigorous bounds.
    for b in r["order_bounds"].as_array().unwrap() {
        assert!(b.as_f64().unwrap() > 0.0 && b.as_f64().unwrap() < 1e-6, "{r}");
    }
    for row in r["rows"].as_array().unwrap() {
        let bound = row["bounds"]["max"].as_f64().unwrap();
        assert!(bound > 0.0 && bound < 1e-9 * row["norms"]["max"].as_f64().unwrap().max(1e-3), "{row}");
    }
    let csv = std::fs::read_to_string(out.join("convergence.csv")).unwrap();
    assert_eq!(csv.lines().count(), 4);
    assert!(std::fs::read_to_string(out.join("report.md")).unwrap().contains("order l2"));
    assert!(std::fs::metadata(out.join("convergence.png")).unwrap().len() > 1000);
}

/// A generated 300-vertex L-shape (seed 2) in a fresh directory, and an output path beside it:
/// the input of the dec-error tests. The directory lives as long as its handle.
fn small_lshape() -> (tempfile::TempDir, String, String) {
    let dir = tempfile::tempdir().unwrap();
    let path = |n: &str| dir.path().join(n).to_str().unwrap().to_string();
    let (mesh, out) = (path("l.json"), path("out.json"));
    ok(&["generate", "lshape", "--vertices", "300", "--seed", "2", "-o", &mesh]);
    (dir, mesh, out)
}

/// `optimize --method dec-error` lowers the DEC error it minimizes and reports it before and
/// after; without `--problem` it refuses with exit 2 and says what is missing.
#[test]
fn dec_error_method_lowers_the_error_it_minimizes() {
    let (_dir, mesh, out) = small_lshape();
    let (m, o) = (mesh.as_str(), out.as_str());
    let v: Value = serde_json::from_str(&ok(&[
        "optimize", m, "-o", o, "--method", "dec-error", "--problem", "lshape-corner", "--iters", "15", "--smooth-iters", "20", "--json",
    ]))
    .unwrap();
    let e = &v["dec_error"];
    // The default norm is the field L2 (interpolant over the domain).
    let (before, after) = (e["initial"]["l2_field"].as_f64().unwrap(), e["final"]["l2_field"].as_f64().unwrap());
    assert!(after < 0.8 * before, "L2 {before} -> {after}");
    // Issue 27: both errors carry rigorous bounds.
    for (which, value) in [("initial_bounds", before), ("final_bounds", after)] {
        let bound = e[which]["l2_field"].as_f64().unwrap();
        assert!(bound > 0.0 && bound < 1e-9 * value, "{which}: {bound:e} for {value:e}");
    }
    assert_eq!(v["inverted"], 0);
    // The descent starts from the candidate with the lowest error and only goes down.
    let starts: Vec<f64> = v["start_energies"].as_array().unwrap().iter().map(|p| p[1].as_f64().unwrap()).collect();
    assert!(after * after <= starts.iter().cloned().fold(f64::INFINITY, f64::min) * (1.0 + 1e-12));
    // It descends from every candidate (the Hessian-graded Lloyd starts among them) and keeps
    // the lowest end: the last row of each descent, the kept one the smallest.
    let names: Vec<&str> = v["start_energies"].as_array().unwrap().iter().map(|p| p[0].as_str().unwrap()).collect();
    assert!(names.iter().any(|n| n.starts_with("lloyd graded |u''|")), "{names:?}");
    let mut ends: std::collections::BTreeMap<String, f64> = Default::default();
    for row in v["rows"].as_array().unwrap() {
        let stage = row["stage"].as_str().unwrap();
        if stage.starts_with("dec-error from ") {
            ends.insert(stage.to_string(), row["after"].as_f64().unwrap());
        }
    }
    assert!(ends.len() >= 2, "{ends:?}");
    let lowest = ends.values().cloned().fold(f64::INFINITY, f64::min);
    assert_eq!(v["final_objective"].as_f64().unwrap(), lowest, "{ends:?}");
    assert_eq!(ends[&format!("dec-error from {}", v["start"].as_str().unwrap())], lowest);
    fails_with(&["optimize", m, "-o", o, "--method", "dec-error"], "needs --problem or --exact");
}

/// `optimize --method dec-error --exact EXPR`: the user's own solution is minimized like a
/// built-in one. The error it starts from is `poisson --exact`'s on the same mesh; the run
/// lowers it, and the JSON names the expression. An expression whose −Δu is not finite at a
/// vertex (the corner function at the L's corner) is refused with the vertex.
#[test]
fn dec_error_method_minimizes_a_users_exact_solution() {
    let (_dir, mesh, out) = small_lshape();
    let (m, o) = (mesh.as_str(), out.as_str());
    let expr = "exp(x) * cos(3*y) + x*y^2";
    let v: Value = serde_json::from_str(&ok(&[
        "optimize", m, "-o", o, "--method", "dec-error", "--exact", expr, "--iters", "10", "--smooth-iters", "10", "--json",
    ]))
    .unwrap();
    let e = &v["dec_error"];
    assert_eq!(e["problem"], format!("u = {expr}"));
    let (before, after) = (e["initial"]["l2_field"].as_f64().unwrap(), e["final"]["l2_field"].as_f64().unwrap());
    let poisson: Value = serde_json::from_str(&ok(&["poisson", m, "--exact", expr, "--json"])).unwrap();
    assert_eq!(before, poisson["l2_field"].as_f64().unwrap());
    assert!(after < 0.9 * before, "L2 {before} -> {after}");
    assert_eq!(v["inverted"], 0);
    fails_with(&["optimize", m, "-o", o, "--method", "dec-error", "--exact", "sin(x"], "column 6");
    let corner = ["optimize", m, "-o", o, "--method", "dec-error", "--exact", "r^(2/3) * sin(2*theta/3)"];
    fails_with(&corner, "is not finite at its vertex (0, 0)");
}

/// `poisson` refuses, with exit 2 and the reason, a problem whose solution is not smooth on the
/// mesh: the L-shape corner problem on the unit square (its branch cut crosses it) and ln r on
/// a mesh through the origin. On the domains they are meant for they run.
#[test]
fn poisson_refuses_a_problem_that_does_not_fit_the_mesh() {
    let dir = tempfile::tempdir().unwrap();
    let path = |n: &str| dir.path().join(n).to_str().unwrap().to_string();
    ok(&["generate", "disk", "--vertices", "200", "-o", &path("disk.json")]);
    ok(&["generate", "lshape", "--vertices", "200", "-o", &path("l.json")]);
    for (mesh, problem, says) in [("disk.json", "lshape-corner", "positive x-axis"), ("disk.json", "log-radius", "origin"), ("l.json", "log-radius", "origin")] {
        fails_with(&["poisson", &path(mesh), "--problem", problem], "does not fit");
        fails_with(&["poisson", &path(mesh), "--problem", problem], says);
    }
    ok(&["poisson", &path("l.json"), "--problem", "lshape-corner"]);
    ok(&["poisson", &path("disk.json"), "--problem", "sin-sin"]);
}

/// `poisson --exact EXPR`: f = −Δu from the expression (dual numbers); DEC reproduces the
/// quadratic exactly on a Delaunay mesh, a smooth u converges; a bad expression exits 2 naming
/// the column.
#[test]
fn poisson_solves_a_users_exact_solution() {
    let dir = tempfile::tempdir().unwrap();
    let mesh = dir.path().join("sq.json");
    let m = mesh.to_str().unwrap();
    ok(&["generate", "square", "--vertices", "400", "-o", m]);
    let quad: Value = serde_json::from_str(&ok(&["poisson", m, "--exact", "x^2 + y^2", "--json"])).unwrap();
    assert!(quad["max"].as_f64().unwrap() < 1e-12, "{}", quad["max"]);
    assert_eq!(quad["problem"], "u = x^2 + y^2");
    let smooth: Value = serde_json::from_str(&ok(&["poisson", m, "--exact", "exp(x) * cos(2*y)", "--json"])).unwrap();
    let err = smooth["max"].as_f64().unwrap();
    assert!(err > 0.0 && err < 1e-2, "{err}");
    fails_with(&["poisson", m, "--exact", "sin(x"], "column 6: expected ')'");
}

/// `optimize --sizing EXPR|FILE`: a spacing that grows from the corner makes Lloyd gather
/// vertices there (the uniform sizing does not); a file of spacings is read one per vertex; a
/// wrong count or a non-positive spacing exits 2 naming the file line or the vertex.
#[test]
fn optimize_takes_a_sizing_expression_or_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = |n: &str| dir.path().join(n).to_str().unwrap().to_string();
    ok(&["generate", "lshape", "--vertices", "800", "--seed", "1", "-o", &path("l.json")]);
    let near = |file: &str| -> usize {
        let v: Value = serde_json::from_str(&std::fs::read_to_string(file).unwrap()).unwrap();
        v["points"].as_array().unwrap().iter().filter(|p| p[0].as_f64().unwrap().hypot(p[1].as_f64().unwrap()) < 0.3).count()
    };
    let lloyd = |sizing: &str, out: &str| ok(&["optimize", &path("l.json"), "-o", &path(out), "--method", "lloyd", "--smooth-iters", "60", "--sizing", sizing]);
    lloyd("uniform", "u.json");
    lloyd("0.02 + 0.08*r", "g.json");
    let (uniform, graded) = (near(&path("u.json")), near(&path("g.json")));
    assert!(graded as f64 > 1.3 * uniform as f64, "within 0.3 of the corner: uniform {uniform}, graded {graded}");
    // The same spacing from a file gives the same mesh.
    let mesh: Value = serde_json::from_str(&std::fs::read_to_string(path("l.json")).unwrap()).unwrap();
    let h: String = mesh["points"].as_array().unwrap().iter().map(|p| format!("{:e}\n", 0.02 + 0.08 * p[0].as_f64().unwrap().hypot(p[1].as_f64().unwrap()))).collect();
    std::fs::write(path("h.txt"), &h).unwrap();
    lloyd(&path("h.txt"), "f.json");
    assert_eq!(near(&path("f.json")), graded);
    std::fs::write(path("short.txt"), "0.1\n0.1\n").unwrap();
    for (sizing, says) in [(path("short.txt"), "2 spacings for a mesh of"), ("x".to_string(), "must be positive")] {
        fails_with(&["optimize", &path("l.json"), "-o", &path("bad.json"), "--method", "lloyd", "--sizing", &sizing], says);
    }
}

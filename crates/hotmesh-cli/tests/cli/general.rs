//! The command line as a user meets it: exit codes, stable JSON keys, files written.

use crate::hotmesh;
use serde_json::Value;
use std::path::{Path, PathBuf};


fn json_of(args: &[&str]) -> Value {
    let out = hotmesh().args(args).output().unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn energy_json_has_the_stable_keys() {
    let v = json_of(&[
        "energy",
        "examples/fig51.json",
        "--precision",
        "exact",
        "--json",
    ]);
    for key in [
        "value",
        "exact",
        "spec",
        "precision",
        "triangles",
        "condition",
    ] {
        assert!(v.get(key).is_some(), "missing key {key}");
    }
    assert_eq!(v["exact"], "8187/8");
    assert_eq!(v["value"], 1023.375);
    assert_eq!(v["triangles"], 5);
    assert_eq!(v["spec"]["star"], "1");
    assert_eq!(v["spec"]["family"], "formula");
    assert_eq!(v["spec"]["boundary"], "signed");
    assert_eq!(v["spec"]["normalization"], "none");
    let t = json_of(&[
        "energy",
        "examples/fig51.json",
        "--family",
        "theory",
        "--precision",
        "exact",
        "--json",
    ]);
    assert_eq!(t["exact"], "1258787/8");
    assert_eq!(t["spec"]["boundary"], "theory");
    let bar = json_of(&[
        "energy",
        "examples/fig51.json",
        "--normalize",
        "area2",
        "--json",
    ]);
    assert_eq!(bar["value"], 1012.0859375);
    assert_eq!(bar["precision"], "f64");
}

#[test]
fn reference_fixture_loads_and_reports_the_flip() {
    let out = hotmesh()
        .args(["info", "examples/hot_fig1/HOT_fig1", "--json"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["vertices"], 10);
    assert_eq!(v["triangles"], 11);
    assert_eq!(v["flipped_on_load"], 11);
    assert!(String::from_utf8_lossy(&out.stderr).contains("orientation normalized"));
}

#[test]
fn grad_json_keys_and_methods_agree() {
    let a = json_of(&[
        "grad",
        "examples/fig51.json",
        "--json",
        "--method",
        "analytic",
    ]);
    let d = json_of(&["grad", "examples/fig51.json", "--json", "--method", "dual"]);
    assert_eq!(a["grad_x"].as_array().unwrap().len(), 5);
    assert_eq!(a["grad_w"].as_array().unwrap().len(), 5);
    let flat = |v: &Value| -> Vec<f64> {
        v["grad_x"]
            .as_array()
            .unwrap()
            .iter()
            .flat_map(|p| p.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()))
            .collect()
    };
    for (x, y) in flat(&a).iter().zip(flat(&d)) {
        assert!((x - y).abs() <= 1e-9 * (1.0 + y.abs()));
    }
    let p = json_of(&[
        "grad",
        "examples/fig51.json",
        "--json",
        "--wrt",
        "positions",
    ]);
    assert!(p.get("grad_w").is_none());
}

#[test]
fn convert_round_trips_and_plot_writes_pictures() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("m.msh");
    hotmesh()
        .args(["convert", "examples/hot_fig1/HOT_fig1"])
        .arg(&out)
        .assert()
        .success();
    let a = json_of(&["energy", "examples/hot_fig1/HOT_fig1", "--json"]);
    let b = json_of(&["energy", out.to_str().unwrap(), "--json"]);
    assert_eq!(a["value"], b["value"]);
    for ext in ["svg", "png"] {
        let pic = dir.path().join(format!("m.{ext}"));
        hotmesh()
            .args(["plot", "examples/fig51.json", "-o"])
            .arg(&pic)
            .assert()
            .success();
        assert!(std::fs::metadata(&pic).unwrap().len() > 100);
    }
    let vtu = dir.path().join("m.vtu");
    hotmesh()
        .args(["convert", "examples/fig51.json", "--energies"])
        .arg(&vtu)
        .assert()
        .success();
    let text = std::fs::read_to_string(&vtu).unwrap();
    assert!(text.contains("energy_star1") && text.contains("weight"));
    // Without --energies nothing is computed or written but the mesh (OFF holds no fields).
    let plain = dir.path().join("plain.vtu");
    hotmesh().args(["convert", "examples/fig51.json"]).arg(&plain).assert().success();
    let text = std::fs::read_to_string(&plain).unwrap();
    assert!(!text.contains("energy_star1") && text.contains("weight"));
    hotmesh().args(["convert", "examples/fig51.json"]).arg(dir.path().join("m.off")).assert().success();
}

#[test]
fn per_triangle_csv_sums_to_the_total() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("t.csv");
    let v = json_of(&[
        "energy",
        "examples/fig51.json",
        "--json",
        "--per-triangle",
        csv.to_str().unwrap(),
    ]);
    let text = std::fs::read_to_string(&csv).unwrap();
    let sum: f64 = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(1).unwrap().parse::<f64>().unwrap())
        .sum();
    assert!((sum - v["value"].as_f64().unwrap()).abs() < 1e-9);
}

fn bad_dir() -> PathBuf {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../..")).join("tests/data/bad")
}

/// Every file of the bad corpus: exit code 2, a message naming file and line, no panic.
#[test]
fn bad_corpus_exits_2_naming_file_and_line() {
    let manifest = std::fs::read_to_string(bad_dir().join("MANIFEST.txt")).unwrap();
    let mut n = 0;
    for line in manifest
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
    {
        let mut parts = line.split_whitespace();
        let (target, file, lineno) = (
            parts.next().unwrap(),
            parts.next().unwrap(),
            parts.next().unwrap(),
        );
        let out = hotmesh()
            .arg("info")
            .arg(bad_dir().join(target))
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{target}: {stderr}");
        assert!(
            stderr.contains(&format!("{file}:{lineno}:")),
            "{target}: {stderr}"
        );
        assert!(!stderr.contains("panicked"), "{target}: {stderr}");
        n += 1;
    }
    assert!(n >= 25, "only {n} bad files");
}

#[test]
fn usage_errors_exit_2_and_help_explains() {
    hotmesh()
        .args(["energy", "examples/fig51.json", "--precision", "double"])
        .assert()
        .code(2);
    // A missing file and an unreadable one (a directory: root can read any file, so a
    // permission test would not fail here) name the path.
    for path in ["no/such/file.json", "tests/data"] {
        let out = hotmesh().args(["energy", path]).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{path}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(path) && !err.contains("panicked"), "{path}: {err}");
    }
    let help = hotmesh().args(["energy", "--help"]).output().unwrap();
    let text = String::from_utf8_lossy(&help.stdout);
    assert!(text.contains("--precision") && text.contains("mpfr:BITS"));
}

#[test]
fn regular_and_check_report_hidden_points_and_regularity() {
    let dir = tempfile::tempdir().unwrap();
    let pts = dir.path().join("p.json");
    // A heavy centre point hides its lighter duplicate.
    std::fs::write(&pts, r#"{"points": [[0,0],[1,0],[0,1],[1,1],[0.5,0.5],[0.5,0.5]], "weights": [0,0,0,0,0.3,0.1]}"#).unwrap();
    let mesh = dir.path().join("m.json");
    let v = json_of(&["regular", pts.to_str().unwrap(), "-o", mesh.to_str().unwrap(), "--json"]);
    assert_eq!(v["hidden"], serde_json::json!([5]));
    let c = json_of(&["check", mesh.to_str().unwrap(), "--json"]);
    for key in ["regular", "non_regular_edges", "inverted_triangles", "hull_ok"] {
        assert!(c.get(key).is_some(), "missing {key}");
    }
    assert_eq!(c["regular"], true);
    // The flipped diagonal of a square with a heavy corner is not regular.
    let bad = dir.path().join("bad.json");
    std::fs::write(&bad, r#"{"points": [[0,0],[1,0],[1,1],[0,1]], "weights": [0.5,0,0,0], "triangles": [[1,2,3],[1,3,0]]}"#).unwrap();
    let c = json_of(&["check", bad.to_str().unwrap(), "--json"]);
    assert_eq!(c["regular"], false);
    assert_eq!(c["non_regular_edges"], serde_json::json!([[1, 3]]));
}

#[test]
fn optimize_lowers_the_energy_and_poisson_reports_errors() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("opt.json");
    let v = json_of(&["optimize", "examples/hot_fig1/HOT_fig1", "-o", out.to_str().unwrap(), "--iters", "10", "--json"]);
    assert!(v["final_energy"].as_f64().unwrap() < v["initial_energy"].as_f64().unwrap());
    let after = json_of(&["energy", out.to_str().unwrap(), "--json"]);
    assert!((after["value"].as_f64().unwrap() - v["final_hot"].as_f64().unwrap()).abs() <= 1e-9 * after["value"].as_f64().unwrap().abs());
    let p = json_of(&["poisson", "examples/hot_fig1/HOT_fig1", "--problem", "quadratic", "--json"]);
    for key in ["l2", "l2_abs", "max", "solver", "residual"] {
        assert!(p.get(key).is_some(), "missing {key}");
    }
    assert!(p["residual"].as_f64().unwrap() < 1e-10);
    // The order, the exact fill, and every stage's time, from loading to the error norms.
    assert_eq!(p["ordering"], "nested-dissection");
    let interior = p["interior_vertices"].as_u64().unwrap();
    let nnz = p["factor_nnz"].as_u64().unwrap();
    assert!(nnz >= interior && nnz <= interior * (interior + 1) / 2, "nnz(L) {nnz} for {interior} unknowns");
    let stages: Vec<&str> = p["stage_seconds"].as_array().unwrap().iter().map(|s| s["name"].as_str().unwrap()).collect();
    for stage in ["load", "Hodge stars", "assembly", "nested dissection", "numeric factorization", "residual check", "error norms"] {
        assert!(stages.contains(&stage), "no {stage} in {stages:?}");
    }
    assert!(p["stage_seconds"].as_array().unwrap().iter().all(|s| s["seconds"].as_f64().unwrap() >= 0.0));
}

/// `--log-every`: a smoother's log keeps every N-th iteration and the last, the JSON still
/// counts every iteration, the mesh is the same file, and 0 is refused by the parser.
#[test]
fn optimize_log_every_keeps_every_nth_row_and_the_same_mesh() {
    let dir = tempfile::tempdir().unwrap();
    let run = |every: &str| {
        let (out, log) = (dir.path().join(format!("o{every}.json")), dir.path().join(format!("l{every}.csv")));
        let args = ["optimize", "examples/hot_fig1/HOT_fig1", "--method", "lloyd", "--smooth-iters", "9", "--log-every", every];
        let v = json_of(&[&args[..], &["-o", out.to_str().unwrap(), "--log", log.to_str().unwrap(), "--json"]].concat());
        let iters: Vec<String> = std::fs::read_to_string(&log).unwrap().lines().skip(1).map(|l| l.split(',').nth(1).unwrap().to_string()).collect();
        (v, iters, std::fs::read(&out).unwrap())
    };
    let (every, all_rows, mesh) = run("1");
    let (sparse, rows, same_mesh) = run("4");
    assert_eq!(every["reason"], "max-iterations");
    assert_eq!(rows, ["3", "7", "8"]);
    assert_eq!(all_rows.len(), 9);
    assert_eq!(sparse["iterations"], every["iterations"]);
    assert_eq!(sparse["iterations"].as_u64().unwrap() as usize, all_rows.len());
    assert_eq!(same_mesh, mesh);
    let zero = hotmesh().args(["optimize", "examples/hot_fig1/HOT_fig1", "--method", "lloyd", "--log-every", "0", "-o", "/dev/null"]).output().unwrap();
    assert_eq!(zero.status.code(), Some(2), "{}", String::from_utf8_lossy(&zero.stderr));
}

/// The README's main job, in its quick form: every claim of SPEC §4 is recomputed and passes,
/// and report.md / report.json say so.
#[test]
fn paper_quick_reproduces_every_claim() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("paper");
    let run = hotmesh()
        .args(["paper", "--quick", "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let report: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    let claims = report["claims"].as_array().unwrap();
    let ids: Vec<&str> = claims.iter().map(|c| c["id"].as_str().unwrap()).collect();
    for id in ["C4", "C5", "C6", "C7", "C8", "C9", "C10", "C11", "C12", "C13", "C14", "Fig 3.1", "Fig 5.2"] {
        assert!(ids.contains(&id), "{id} missing from {ids:?}");
    }
    for c in claims {
        assert_eq!(c["pass"], true, "{} failed: {}", c["id"], c["computed"]);
        for f in c["files"].as_array().unwrap() {
            let f = Path::new(f.as_str().unwrap());
            let f = if f.is_absolute() { f.to_path_buf() } else { out.join(f) };
            assert!(f.exists(), "{} lists {} but it is not there", c["id"], f.display());
        }
    }
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(!md.contains("FAIL") && md.matches("PASS").count() >= claims.len());
}

/// `--weight-attribute N` reads a Triangle .node attribute as the weight: the energy then equals
/// that of the same mesh given as JSON with those weights, and differs from the zero-weight one.
#[test]
fn node_attribute_as_weight() {
    let dir = tempfile::tempdir().unwrap();
    let node = dir.path().join("q.node");
    std::fs::write(&node, "4 2 2 0\n1 0 0 9 0.1\n2 1 0 9 0.0\n3 1 1 9 0.2\n4 0 1 9 0.05\n").unwrap();
    std::fs::write(dir.path().join("q.ele"), "2 3 0\n1 1 2 3\n2 1 3 4\n").unwrap();
    let json = dir.path().join("q.json");
    std::fs::write(&json, r#"{"points": [[0,0],[1,0],[1,1],[0,1]], "weights": [0.1,0,0.2,0.05], "triangles": [[0,1,2],[0,2,3]]}"#).unwrap();
    let value = |args: &[&str]| json_of(args)["exact"].as_str().unwrap().to_string();
    let node = node.to_str().unwrap();
    let weighted = value(&["energy", node, "--weight-attribute", "1", "--precision", "exact", "--json"]);
    assert_eq!(weighted, value(&["energy", json.to_str().unwrap(), "--precision", "exact", "--json"]));
    assert_ne!(weighted, value(&["energy", node, "--precision", "exact", "--json"]));
}

/// `sweep` over a grid, along a line and along an approach, in the precision asked for: the
/// approach to (4,0) on the Figure 5.1 mesh finds C9's finite limit.
#[test]
fn sweep_grid_line_and_approach() {
    let dir = tempfile::tempdir().unwrap();
    let csv = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
    let rows = |path: &str| std::fs::read_to_string(path).unwrap().lines().filter(|l| !l.starts_with('#')).count();
    let run = |args: &[&str]| {
        let out = hotmesh().args(args).output().unwrap();
        assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
        String::from_utf8_lossy(&out.stdout).to_string()
    };
    let grid = csv("grid.csv");
    run(&["sweep", "examples/fig51.json", "--vertex", "4", "--bounds", "4.5,7.5,-0.2,0.2", "--n", "6", "-o", &grid]);
    assert_eq!(rows(&grid), 1 + 36, "header plus 6×6 points");
    let line = csv("line.csv");
    run(&["sweep", "examples/fig51.json", "--vertex", "4", "--line", "4.5,0,7.5,0", "--n", "7", "--precision", "exact", "-o", &line]);
    assert_eq!(rows(&line), 1 + 7);
    let ap = csv("approach.csv");
    let said = run(&["sweep", "examples/fig51.json", "--vertex", "4", "--approach", "4,0,1,0", "--n", "30", "--precision", "mpfr:256", "-o", &ap]);
    assert!(said.contains("finite → 7.48708333"), "{said}");
    hotmesh().args(["sweep", "examples/fig51.json", "--vertex", "4", "--line", "1,2,3"]).assert().code(2);
}

/// Weights are data: every method that does not optimize the weights keeps each of them, bit
/// for bit (boundary weights included), and its summary compares energies of that one
/// weighting (issue 27: the smoothers, hence nsh's default warm start, wrote zeros).
#[test]
fn optimize_keeps_the_weights_it_does_not_optimize() {
    let dir = tempfile::tempdir().unwrap();
    let base = dir.path().join("square.json");
    json_of(&["generate", "square", "--vertices", "150", "--jitter", "0.2", "--seed", "3", "-o", base.to_str().unwrap(), "--json"]);
    let mut mesh: Value = serde_json::from_str(&std::fs::read_to_string(&base).unwrap()).unwrap();
    let n = mesh["points"].as_array().unwrap().len();
    // Small weights, none zero (a tenth of the squared spacing at most), a few irrational.
    let weights: Vec<f64> = (0..n).map(|i| 1e-4 * (1.0 + ((i * 37) % 11) as f64 / 11.0) * std::f64::consts::SQRT_2).collect();
    mesh["weights"] = serde_json::json!(weights);
    let input = dir.path().join("weighted.json");
    std::fs::write(&input, serde_json::to_string(&mesh).unwrap()).unwrap();
    for method in ["nsh", "lloyd", "odt", "laplacian"] {
        let out = dir.path().join(format!("{method}.json"));
        let v = json_of(&["optimize", input.to_str().unwrap(), "--method", method, "--iters", "3", "--smooth-iters", "5", "-o", out.to_str().unwrap(), "--json"]);
        let written: Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
        let kept: Vec<f64> = written["weights"].as_array().unwrap().iter().map(|w| w.as_f64().unwrap()).collect();
        assert_eq!(kept.len(), n, "{method}");
        for (i, (a, b)) in weights.iter().zip(&kept).enumerate() {
            assert_eq!(a.to_bits(), b.to_bits(), "{method}: weight {i} was {a:e}, written {b:e}");
        }
        // The initial energy is the input's with its weights: re-evaluated, it agrees.
        let initial = json_of(&["energy", input.to_str().unwrap(), "--json"])["value"].as_f64().unwrap();
        let reported = v["initial_hot"].as_f64().unwrap();
        assert!((initial - reported).abs() <= 1e-9 * initial.abs(), "{method}: {initial:e} vs {reported:e}");
        let fin = json_of(&["energy", out.to_str().unwrap(), "--json"])["value"].as_f64().unwrap();
        assert!((fin - v["final_hot"].as_f64().unwrap()).abs() <= 1e-9 * fin.abs(), "{method}");
    }
}

/// `grad` renumbers a scrambled vertex numbering internally (as `energy` does) and reports the
/// gradient in the file's numbering, bit for bit what it gives on the same mesh numbered locally.
#[test]
fn grad_on_a_scrambled_numbering_is_the_same_gradient_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    let base = dir.path().join("m.json");
    json_of(&["generate", "square", "--vertices", "3000", "--jitter", "0.3", "--seed", "4", "-o", base.to_str().unwrap(), "--json"]);
    let mesh: Value = serde_json::from_str(&std::fs::read_to_string(&base).unwrap()).unwrap();
    let n = mesh["points"].as_array().unwrap().len();
    // A fixed scramble: v -> (v * 7919) mod n (7919 is prime and does not divide n here).
    let to = |v: usize| (v * 7919) % n;
    assert_ne!(n % 7919, 0);
    let mut points = vec![Value::Null; n];
    for (v, p) in mesh["points"].as_array().unwrap().iter().enumerate() {
        points[to(v)] = p.clone();
    }
    let tris: Vec<Value> = mesh["triangles"].as_array().unwrap().iter().map(|t| serde_json::json!(t.as_array().unwrap().iter().map(|v| to(v.as_u64().unwrap() as usize)).collect::<Vec<_>>())).collect();
    let scrambled = dir.path().join("s.json");
    std::fs::write(&scrambled, serde_json::to_string(&serde_json::json!({"points": points, "triangles": tris})).unwrap()).unwrap();
    let a = json_of(&["grad", base.to_str().unwrap(), "--json"]);
    let b = json_of(&["grad", scrambled.to_str().unwrap(), "--json"]);
    assert_eq!(a["value"].as_f64().unwrap().to_bits(), b["value"].as_f64().unwrap().to_bits());
    for v in 0..n {
        for k in 0..2 {
            let (x, y) = (a["grad_x"][v][k].as_f64().unwrap(), b["grad_x"][to(v)][k].as_f64().unwrap());
            assert_eq!(x.to_bits(), y.to_bits(), "vertex {v}");
        }
    }
}

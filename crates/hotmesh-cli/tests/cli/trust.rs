//! Issue 12 as a user meets it: each case a named test with the asked behaviour. Exit codes:
//! 0 success (or a closed pipe), 2 bad input or a failed write, 3 a number refused.

use crate::hotmesh;
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Stdio;


fn bin() -> std::process::Command {
    std::process::Command::new(assert_cmd::cargo::cargo_bin("hotmesh"))
}

struct Run {
    code: Option<i32>,
    stdout: String,
    stderr: String,
}

fn run(args: &[&str]) -> Run {
    let out = hotmesh().args(args).output().unwrap();
    Run {
        code: out.status.code(),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

fn no_panic(r: &Run) {
    assert!(!r.stderr.contains("panicked"), "panic: {}", r.stderr);
    assert_ne!(r.code, Some(101), "{}", r.stderr);
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// The unit square (times `scale`) fanned from `apex`, as JSON.
fn fan_json(apex: [f64; 2], scale: f64) -> String {
    let s = |x: f64| format!("{:?}", x * scale);
    format!(
        r#"{{"points": [[0, 0], [{}, 0], [{}, {}], [0, {}], [{}, {}]], "triangles": [[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4]]}}"#,
        s(1.0), s(1.0), s(1.0), s(1.0), s(apex[0]), s(apex[1])
    )
}

fn p(path: &Path) -> &str {
    path.to_str().unwrap()
}

fn json(r: &Run) -> Value {
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    serde_json::from_str(&r.stdout).unwrap()
}

// ---- wrong numbers with exit 0 ----

#[test]
fn cap_in_f64_exits_3_naming_the_worst_triangle_and_auto_is_right() {
    let d = tempfile::tempdir().unwrap();
    let m = write(d.path(), "cap.json", &fan_json([0.5, 1e-12], 1.0));
    let r = run(&["energy", p(&m), "--json"]);
    no_panic(&r);
    assert_eq!(r.code, Some(3), "{}", r.stderr);
    assert!(r.stderr.contains("worst triangle") && r.stderr.contains("cap.json:1"), "{}", r.stderr);
    assert!(r.stdout.is_empty(), "a refused number was printed: {}", r.stdout);
    let auto = json(&run(&["energy", p(&m), "--precision", "auto", "--json"]));
    let exact = json(&run(&["energy", p(&m), "--precision", "exact", "--json"]));
    let (a, x) = (auto["value"].as_f64().unwrap(), exact["value"].as_f64().unwrap());
    assert!((a - x).abs() <= auto["error_bound"].as_f64().unwrap());
    assert!(x > 1e9, "the exact energy is about 5.2e9, got {x}");
}

#[test]
fn apex_at_1e_300_at_mpfr_256_exits_3() {
    let d = tempfile::tempdir().unwrap();
    let m = write(d.path(), "far.json", &fan_json([1e-300, 0.5], 1.0));
    let r = run(&["energy", p(&m), "--precision", "mpfr:256", "--json"]);
    no_panic(&r);
    assert_eq!(r.code, Some(3), "{}", r.stderr);
}

#[test]
fn mpfr_below_64_bits_is_a_usage_error() {
    let r = run(&["energy", "examples/fig51.json", "--precision", "mpfr:32"]);
    assert_eq!(r.code, Some(2));
    assert!(r.stderr.contains("at least 64"), "{}", r.stderr);
}

#[test]
fn per_triangle_rows_come_from_the_run_reported_with_bounds() {
    let d = tempfile::tempdir().unwrap();
    let m = write(d.path(), "cap.json", &fan_json([0.5, 1e-12], 1.0));
    let csv = d.path().join("parts.csv");
    let e = json(&run(&["energy", p(&m), "--precision", "auto", "--per-triangle", p(&csv), "--json"]));
    let text = std::fs::read_to_string(&csv).unwrap();
    let rows: Vec<Vec<f64>> = text.lines().skip(1).map(|l| l.split(',').skip(1).map(|x| x.parse().unwrap()).collect()).collect();
    assert_eq!(rows.len(), 4);
    let sum: f64 = rows.iter().map(|r| r[0]).sum();
    let bounds: f64 = rows.iter().map(|r| r[1]).sum();
    let total = e["value"].as_f64().unwrap();
    assert!((sum - total).abs() <= bounds + e["error_bound"].as_f64().unwrap() + 4.0 * f64::EPSILON * total.abs(), "rows sum to {sum}, total {total}");
    assert!(rows.iter().all(|r| r[0] != 0.0), "a row printed 0: {text}");
}

#[test]
fn grad_refuses_where_f64_cannot_vouch_and_on_overflow() {
    let d = tempfile::tempdir().unwrap();
    let cap = write(d.path(), "cap.json", &fan_json([0.5, 1e-12], 1.0));
    let r = run(&["grad", p(&cap), "--json"]);
    no_panic(&r);
    assert_eq!(r.code, Some(3), "{}", r.stderr);
    let huge = write(d.path(), "huge.json", &fan_json([0.5, 0.5], 1e150));
    let r = run(&["grad", p(&huge), "--json"]);
    assert_eq!(r.code, Some(3), "{}", r.stderr);
    assert!(!r.stdout.contains("null"));
    let r = run(&["grad", "examples/fig51.json", "--precision", "exact"]);
    assert_eq!(r.code, Some(2), "grad must refuse a precision it does not honour");
    json(&run(&["grad", "examples/fig51.json", "--json"]));
}

// ---- panics, hangs and lost files ----

#[test]
fn endless_input_stops_at_the_size_limit_with_exit_2() {
    if !Path::new("/dev/zero").exists() {
        return;
    }
    let d = tempfile::tempdir().unwrap();
    for ext in ["obj", "json", "msh", "node"] {
        let link = d.path().join(format!("zero.{ext}"));
        std::os::unix::fs::symlink("/dev/zero", &link).unwrap();
        let out = hotmesh().env("HOTMESH_MAX_INPUT_BYTES", "1000000").args(["info", p(&link)]).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{ext}: {err}");
        assert!(err.contains("larger than 1000000 bytes"), "{ext}: {err}");
    }
}

#[test]
fn full_disk_on_stdout_exits_2_without_a_panic() {
    if !Path::new("/dev/full").exists() {
        return;
    }
    let out = bin()
        .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
        .args(["energy", "examples/fig51.json", "--json"])
        .stdout(std::fs::File::create("/dev/full").unwrap())
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn closed_pipe_ends_quietly() {
    let mut child = bin()
        .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
        .args(["grad", "examples/fig51.json", "--json"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take()); // `| head -0`
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{err}");
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn plot_size_is_bounded() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("big.png");
    let r = run(&["plot", "examples/fig51.json", "-o", p(&out), "--size", "70000"]);
    no_panic(&r);
    assert_eq!(r.code, Some(2));
    assert!(!out.exists());
}

#[test]
fn bad_picture_extension_leaves_no_file() {
    let d = tempfile::tempdir().unwrap();
    let gif = d.path().join("x.gif");
    let r = run(&["plot", "examples/fig51.json", "-o", p(&gif)]);
    assert_eq!(r.code, Some(2));
    let csv = d.path().join("s.csv");
    let r2 = run(&["sweep", "examples/fig51.json", "--vertex", "4", "--n", "3", "-o", p(&csv), "--plot", p(&gif)]);
    assert_eq!(r2.code, Some(2), "{}", r2.stderr);
    assert_eq!(std::fs::read_dir(d.path()).unwrap().count(), 0, "{:?} left files", [r.stderr, r2.stderr]);
}

#[test]
fn a_failed_write_keeps_the_existing_file() {
    // A write that fails: the target's directory cannot take the temporary file. The old
    // file must survive whole.
    let d = tempfile::tempdir().unwrap();
    let keep = write(d.path(), "keep.json", "old contents");
    let mut perms = std::fs::metadata(d.path()).unwrap().permissions();
    std::os::unix::fs::PermissionsExt::set_mode(&mut perms, 0o500);
    std::fs::set_permissions(d.path(), perms.clone()).unwrap();
    let r = run(&["regular", "examples/fig51.json", "-o", p(&keep)]);
    std::os::unix::fs::PermissionsExt::set_mode(&mut perms, 0o700);
    std::fs::set_permissions(d.path(), perms).unwrap();
    if r.code == Some(0) {
        return; // running as root: permissions do not stop the write
    }
    assert_eq!(r.code, Some(2), "{}", r.stderr);
    assert_eq!(std::fs::read_to_string(&keep).unwrap(), "old contents");
}

#[test]
fn missing_parent_directories_are_created_by_every_writer() {
    let d = tempfile::tempdir().unwrap();
    let base = d.path().join("a/b");
    let cases: Vec<(Vec<String>, PathBuf)> = vec![
        (vec!["regular".into(), "examples/fig51.json".into(), "-o".into()], base.join("r.json")),
        (vec!["plot".into(), "examples/fig51.json".into(), "-o".into()], base.join("p.svg")),
        (vec!["convert".into(), "examples/fig51.json".into()], base.join("c.vtu")),
        (vec!["optimize".into(), "examples/fig51.json".into(), "--iters".into(), "0".into(), "-o".into()], base.join("o.json")),
    ];
    for (mut args, out) in cases {
        args.push(p(&out).to_string());
        let a: Vec<&str> = args.iter().map(String::as_str).collect();
        let r = run(&a);
        assert_eq!(r.code, Some(0), "{args:?}: {}", r.stderr);
        assert!(out.exists(), "{args:?} did not write {}", out.display());
    }
}

#[test]
fn per_triangle_on_a_full_disk_names_the_path() {
    if !Path::new("/dev/full").exists() {
        return;
    }
    let r = run(&["energy", "examples/fig51.json", "--per-triangle", "/dev/full"]);
    assert_eq!(r.code, Some(2));
    assert!(r.stderr.contains("/dev/full"), "{}", r.stderr);
}

// ---- invalid meshes accepted ----

#[test]
fn duplicate_triangles_are_rejected_with_their_line() {
    let d = tempfile::tempdir().unwrap();
    let m = write(d.path(), "dup.json", "{\"points\": [[0,0],[1,0],[0,1]],\n\"triangles\": [[0,1,2],\n[2,1,0]]}");
    let r = run(&["energy", p(&m)]);
    assert_eq!(r.code, Some(2));
    assert!(r.stderr.contains("dup.json:3:") && r.stderr.contains("repeats"), "{}", r.stderr);
}

#[test]
fn regular_on_collinear_or_coincident_points_exits_2() {
    let d = tempfile::tempdir().unwrap();
    let line = write(d.path(), "line.json", r#"{"points": [[0,0],[1,1],[2,2],[3,3]]}"#);
    let same = write(d.path(), "same.json", &format!(r#"{{"points": [{}]}}"#, vec!["[0.5,0.5]"; 1000].join(",")));
    for input in [line, same] {
        let out = d.path().join("out.json");
        let r = run(&["regular", p(&input), "-o", p(&out)]);
        no_panic(&r);
        assert_eq!(r.code, Some(2), "{}", r.stderr);
        assert!(!out.exists());
    }
}

#[test]
fn regular_accepts_point_only_input() {
    let d = tempfile::tempdir().unwrap();
    let node = write(d.path(), "pts.node", "4 2 0 0\n0 0 0\n1 1 0\n2 1 1\n3 0 1\n");
    let obj = write(d.path(), "pts.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n");
    let js = write(d.path(), "pts.json", r#"{"points": [[0,0],[1,0],[1,1],[0,1]], "triangles": []}"#);
    for input in [node, obj, js] {
        let out = d.path().join("out.json");
        let r = run(&["regular", p(&input), "-o", p(&out), "--json"]);
        let v = json(&r);
        assert_eq!(v["triangles"], 2, "{}", p(&input));
    }
}

#[test]
fn utf8_bom_before_obj_is_stripped() {
    let d = tempfile::tempdir().unwrap();
    let body = "v 0 0\nv 2 0\nv 0 1\nv 3 3\nf 1 2 3\nf 2 4 3\n";
    let plain = write(d.path(), "plain.obj", body);
    let bom = write(d.path(), "bom.obj", &format!("\u{feff}{body}"));
    let a = json(&run(&["energy", p(&plain), "--precision", "exact", "--json"]));
    let b = json(&run(&["energy", p(&bom), "--precision", "exact", "--json"]));
    assert_eq!(a["exact"], b["exact"]);
}

// ---- readers and messages ----

#[test]
fn gmsh_second_order_triangles_are_read_by_their_corners() {
    let d = tempfile::tempdir().unwrap();
    let nodes = "$Nodes\n6\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0.5 0 0\n5 0.5 0.5 0\n6 0 0.5 0\n$EndNodes\n";
    let m9 = write(d.path(), "t9.msh", &format!("$MeshFormat\n2.2 0 8\n$EndMeshFormat\n{nodes}$Elements\n1\n1 9 0 1 2 3 4 5 6\n$EndElements\n"));
    let m2 = write(d.path(), "t2.msh", &format!("$MeshFormat\n2.2 0 8\n$EndMeshFormat\n{nodes}$Elements\n1\n1 2 0 1 2 3\n$EndElements\n"));
    let r9 = run(&["energy", p(&m9), "--precision", "exact", "--json"]);
    assert_eq!(r9.stderr.matches("6-node").count(), 1, "{}", r9.stderr);
    let (a, b) = (json(&r9), json(&run(&["energy", p(&m2), "--precision", "exact", "--json"])));
    assert_eq!(a["exact"], b["exact"]);
}

#[test]
fn nonzero_z_warns_once_with_the_largest() {
    let d = tempfile::tempdir().unwrap();
    let m = write(d.path(), "z.obj", "v 0 0 0.5\nv 1 0 -2.5\nv 0 1 0\nf 1 2 3\n");
    let r = run(&["info", p(&m)]);
    assert_eq!(r.code, Some(0));
    assert_eq!(r.stderr.matches("warning").count(), 1, "{}", r.stderr);
    assert!(r.stderr.contains("2.5e0"), "{}", r.stderr);
}

#[test]
fn unreferenced_vertices_are_summarized() {
    let d = tempfile::tempdir().unwrap();
    let extra: Vec<String> = (0..500).map(|i| format!("[{}, 5]", i + 10)).collect();
    let m = write(d.path(), "u.json", &format!(r#"{{"points": [[0,0],[1,0],[0,1],{}], "triangles": [[0,1,2]]}}"#, extra.join(",")));
    let r = run(&["info", p(&m)]);
    assert_eq!(r.code, Some(0));
    assert_eq!(r.stderr.lines().count(), 1, "{}", r.stderr);
    assert!(r.stderr.contains("500"), "{}", r.stderr);
}

#[test]
fn messages_users_meet() {
    let d = tempfile::tempdir().unwrap();
    // The .node notice names the real flag.
    write(d.path(), "a.node", "3 2 1 0\n0 0 0 7\n1 1 0 7\n2 0 1 7\n");
    write(d.path(), "a.ele", "1 3 0\n0 0 1 2\n");
    let r = run(&["info", p(&d.path().join("a.node"))]);
    assert!(r.stderr.contains("--weight-attribute"), "{}", r.stderr);
    // The unknown-format message does not offer .vtu as an input.
    let r = run(&["info", p(&write(d.path(), "x.xyz", ""))]);
    assert!(r.stderr.contains("written, not read") && !r.stderr.contains(".off, .vtu"), "{}", r.stderr);
    // "No such file or directory" once.
    let r = run(&["info", p(&d.path().join("missing.json"))]);
    assert_eq!(r.stderr.matches("No such file").count(), 1, "{}", r.stderr);
    // A 10,000-digit token is not echoed whole.
    let long = "9".repeat(10_000);
    let r = run(&["info", p(&write(d.path(), "long.obj", &format!("v 0 0\nv 1 {long}x\n")))]);
    assert_eq!(r.code, Some(2));
    assert!(r.stderr.len() < 600, "{} bytes of message", r.stderr.len());
    // A JSON index of 2^64 says what an index must be.
    let r = run(&["info", p(&write(d.path(), "big.json", r#"{"points": [[0,0],[1,0],[0,1]], "triangles": [[0, 1, 18446744073709551616]]}"#))]);
    assert!(r.stderr.contains("vertex index must be an integer"), "{}", r.stderr);
    // A zero-area triangle is named by file and line.
    let r = run(&["energy", p(&write(d.path(), "flat.json", "{\"points\": [[0,0],[1,0],[2,0],[0,1]],\n\"triangles\": [[0,1,3],\n[0,1,2]]}"))]);
    assert_eq!(r.code, Some(2));
    assert!(r.stderr.contains("flat.json:3:"), "{}", r.stderr);
}

#[test]
fn convert_of_a_zero_area_mesh_writes_no_nan() {
    let d = tempfile::tempdir().unwrap();
    let m = write(d.path(), "flat.json", r#"{"points": [[0,0],[1,0],[2,0],[0,1]], "triangles": [[0,1,3],[0,1,2]]}"#);
    let out = d.path().join("flat.vtu");
    let r = run(&["convert", p(&m), p(&out)]);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(!text.to_lowercase().contains("nan"), "NaN in the VTU");
}

#[test]
fn binary_msh_22_reads_like_its_ascii_twin() {
    // The unit square in Gmsh 2.2 binary (little-endian, as meshio writes it) and in ASCII.
    let mut b: Vec<u8> = b"$MeshFormat\n2.2 1 8\n".to_vec();
    b.extend(1i32.to_le_bytes());
    b.extend(b"\n$EndMeshFormat\n$Nodes\n4\n");
    for (tag, p) in [(1i32, [0.0f64, 0.0]), (2, [1.0, 0.0]), (3, [1.0, 1.0]), (4, [0.0, 1.0])] {
        b.extend(tag.to_le_bytes());
        for c in [p[0], p[1], 0.0] {
            b.extend(c.to_le_bytes());
        }
    }
    b.extend(b"\n$EndNodes\n$Elements\n2\n");
    for v in [2i32, 2, 2] {
        b.extend(v.to_le_bytes()); // type 2, two elements, two tags each
    }
    for (n, tri) in [(1i32, [1i32, 2, 3]), (2, [1, 3, 4])] {
        for v in [n, 0, 0] {
            b.extend(v.to_le_bytes());
        }
        for v in tri {
            b.extend(v.to_le_bytes());
        }
    }
    b.extend(b"\n$EndElements\n");
    let d = tempfile::tempdir().unwrap();
    let bin_path = d.path().join("sq_bin.msh");
    std::fs::write(&bin_path, &b).unwrap();
    let ascii = write(d.path(), "sq.msh", "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n4\n1 0 0 0\n2 1 0 0\n3 1 1 0\n4 0 1 0\n$EndNodes\n$Elements\n2\n1 2 2 0 0 1 2 3\n2 2 2 0 0 1 3 4\n$EndElements\n");
    let a = json(&run(&["energy", p(&bin_path), "--precision", "exact", "--json"]));
    let c = json(&run(&["energy", p(&ascii), "--precision", "exact", "--json"]));
    assert_eq!(a["exact"], c["exact"]);
}

/// Issue 27: `dec` and `poisson` on a square scaled towards the ends of f64's range computed NaN
/// stars and reported them with exit 0; now non-finite geometry is an input error (exit 2).
#[test]
fn dec_refuses_stars_that_overflow() {
    let dir = tempfile::tempdir().unwrap();
    for scale in ["1e120", "1e200", "1e-160"] {
        let mesh = dir.path().join(format!("square_{scale}.json"));
        std::fs::write(&mesh, fan_json([0.5, 0.5], scale.parse().unwrap())).unwrap();
        for command in ["dec", "poisson"] {
            let r = run(&[command, mesh.to_str().unwrap()]);
            no_panic(&r);
            assert_eq!(r.code, Some(2), "{command} at scale {scale}: {} {}", r.stdout, r.stderr);
            assert!(r.stdout.is_empty(), "{command} at scale {scale} printed: {}", r.stdout);
            assert!(r.stderr.contains("square_"), "{command}: the message names the file: {}", r.stderr);
        }
    }
}

/// Issue 27: a side output named like the input or like another output destroyed a file. Each
/// such command is now refused with exit 2 before anything is written, and the mesh is intact.
#[test]
fn no_output_overwrites_the_input_or_another_output() {
    let dir = tempfile::tempdir().unwrap();
    let m = dir.path().join("m.json");
    std::fs::copy(concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/fig51.json"), &m).unwrap();
    let original = std::fs::read(&m).unwrap();
    let ms = m.to_str().unwrap();
    let x = dir.path().join("x.json");
    let xs = x.to_str().unwrap();
    // The input named another way: through its directory and "./".
    let other_spelling = format!("{}/./m.json", dir.path().display());
    let cases: Vec<Vec<&str>> = vec![
        vec!["energy", ms, "--per-triangle", ms],
        vec!["energy", ms, "--per-triangle", &other_spelling],
        vec!["sweep", ms, "--vertex", "4", "--line", "0.5,0.5,0.6,0.6", "--n", "4", "-o", ms],
        vec!["dec", ms, "--stars", "-o", ms],
        vec!["optimize", ms, "--iters", "1", "-o", xs, "--log", ms],
        vec!["optimize", ms, "--iters", "1", "-o", xs, "--log", xs],
        vec!["optimize", ms, "--iters", "1", "-o", ms],
    ];
    for args in cases {
        let r = run(&args);
        no_panic(&r);
        assert_eq!(r.code, Some(2), "{args:?}: {}", r.stderr);
        assert!(r.stderr.contains("choose"), "{args:?}: {}", r.stderr);
        assert_eq!(std::fs::read(&m).unwrap(), original, "{args:?} changed the input");
        assert!(!x.exists(), "{args:?} wrote {xs}");
    }
}

/// Issue 27: an experiment spec naming an edge or a vertex its mesh does not have panicked (once
/// per grid point for the vertex), and a name with `../` wrote outside `--out`. Each is now an
/// input error (exit 2) naming the spec, and nothing is written.
#[test]
fn experiment_specs_are_checked_before_they_run() {
    let dir = tempfile::tempdir().unwrap();
    let base: Value = serde_json::from_str(&std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/experiments/appendix-vs-corrected.json")).unwrap()).unwrap();
    let out = dir.path().join("out");
    let variants: Vec<(&str, Box<dyn Fn(&mut Value)>)> = vec![
        ("edge", Box::new(|v: &mut Value| v["setup"]["edge"] = serde_json::json!([2, 3]))),
        ("vertex", Box::new(|v: &mut Value| v["setup"]["vertex"] = serde_json::json!(99))),
        ("name", Box::new(|v: &mut Value| v["name"] = serde_json::json!("../escaped"))),
    ];
    for (what, change) in variants {
        let mut spec = base.clone();
        spec["setup"]["nx"] = serde_json::json!(4);
        spec["setup"]["ny"] = serde_json::json!(3);
        change(&mut spec);
        let path = dir.path().join(format!("bad_{what}.json"));
        std::fs::write(&path, serde_json::to_string(&spec).unwrap()).unwrap();
        let r = run(&["experiment", path.to_str().unwrap(), "--out", out.to_str().unwrap()]);
        no_panic(&r);
        assert_eq!(r.code, Some(2), "{what}: {}", r.stderr);
        assert!(r.stderr.contains(&format!("bad_{what}.json")), "{what}: {}", r.stderr);
        assert!(!dir.path().join("escaped.csv").exists() && !dir.path().join("escaped_keep.csv").exists());
    }
}

/// Issue 27: absurd sizes ran until killed, and `--base`/`--factor` near 2^64 wrapped. Each is
/// now refused up front (exit 2, with the limit), before any work.
#[test]
fn absurd_sizes_are_refused_up_front() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o.json");
    let o = out.to_str().unwrap();
    let huge = "18446744073709551615";
    let cases: Vec<Vec<&str>> = vec![
        vec!["generate", "square", "--vertices", "1000000000", "-o", o],
        vec!["optimize-study", "--vertices", "1000000000", "--out", o],
        vec!["retriangulation-study", "--c14", "--seeds", "1000000000"],
        vec!["convergence", "--levels", "100", "--out", o],
        vec!["convergence", "--base", "1000000000", "--out", o],
        vec!["convergence", "--levels", "2", "--base", huge, "--out", o],
        vec!["convergence", "--factor", huge, "--out", o],
        // Each argument within its range, their product not.
        vec!["convergence", "--levels", "12", "--base", "1000", "--factor", "16", "--out", o],
        vec!["dec-study", "--levels", "100", "--out", o],
        vec!["grad", "examples/fig51.json", "--compare", "--repeats", "1000000000"],
    ];
    for args in cases {
        let start = std::time::Instant::now();
        let r = run(&args);
        no_panic(&r);
        assert_eq!(r.code, Some(2), "{args:?}: {}", r.stderr);
        assert!(r.stderr.contains("is not in") || r.stderr.contains("is more than"), "{args:?}: the limit is named: {}", r.stderr);
        assert!(start.elapsed().as_secs() < 20, "{args:?} ran for {:?} before refusing", start.elapsed());
        assert!(!out.exists(), "{args:?} wrote its output");
    }
}

/// Issue 27: `convergence` whose every level failed (log-radius is singular on the L-shape's
/// re-entrant corner) exited 0 and printed orders of nothing. It now exits 2, saying why, after
/// writing the report that says why for each level.
#[test]
fn convergence_with_no_solved_level_fails() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("conv");
    let r = run(&["convergence", "--domain", "lshape", "--problem", "log-radius", "--levels", "2", "--base", "200", "--out", out.to_str().unwrap()]);
    no_panic(&r);
    assert_eq!(r.code, Some(2), "{}", r.stderr);
    assert!(r.stderr.contains("every level failed") && r.stdout.is_empty(), "{} {}", r.stdout, r.stderr);
    assert!(out.join("report.md").exists());
    // A problem that solves still exits 0.
    let ok = run(&["convergence", "--levels", "2", "--base", "200", "--out", out.to_str().unwrap()]);
    assert_eq!(ok.code, Some(0), "{}", ok.stderr);
}

/// Issue 27: a failed write named the hidden temporary file ("out/.a.hotmesh-13158.xyz:
/// unknown mesh format"); the message names the user's path.
#[test]
fn write_errors_name_the_users_path() {
    let dir = tempfile::tempdir().unwrap();
    for name in ["a.xyz", "a.off"] {
        let target = dir.path().join("out").join(name);
        // OFF holds no cell data: asked for the energies, the write fails.
        let r = run(&["convert", "examples/fig51.json", target.to_str().unwrap(), "--energies"]);
        no_panic(&r);
        assert_eq!(r.code, Some(2), "{name}: {}", r.stderr);
        assert!(r.stderr.contains(&target.display().to_string()), "{name}: {}", r.stderr);
        assert!(!r.stderr.contains(".hotmesh-"), "{name}: the temporary file is named: {}", r.stderr);
        assert!(!target.exists());
    }
}

/// Issue 27: `grad --compare` wrote grad_compare.png into the current directory unasked; it
/// draws a picture only where --plot says.
#[test]
fn grad_compare_writes_no_file_it_was_not_asked_for() {
    let dir = tempfile::tempdir().unwrap();
    let mesh = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/fig51.json"));
    let out = bin().current_dir(dir.path()).args(["grad", mesh.to_str().unwrap(), "--compare", "--repeats", "1"]).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0, "files were written into the current directory");
    let picture = dir.path().join("g.png");
    let out = bin().args(["grad", mesh.to_str().unwrap(), "--compare", "--repeats", "1", "--plot", picture.to_str().unwrap()]).output().unwrap();
    assert!(out.status.success() && picture.exists(), "{}", String::from_utf8_lossy(&out.stderr));
}

/// Issue 27: `hotmesh report` worked only from the repository root ("examples/fig51.json: cannot
/// read"); its meshes are built into the binary, and it reports the same values anywhere.
#[test]
fn report_runs_outside_the_repository() {
    let dir = tempfile::tempdir().unwrap();
    let elsewhere = bin().current_dir(dir.path()).args(["report", "--json"]).output().unwrap();
    assert!(elsewhere.status.success(), "{}", String::from_utf8_lossy(&elsewhere.stderr));
    let here = hotmesh().args(["report", "--json"]).output().unwrap();
    assert!(here.status.success());
    let values = |out: &[u8]| -> Vec<String> {
        let v: Value = serde_json::from_slice(out).unwrap();
        v["energies"].as_array().unwrap().iter().map(|e| format!("{} {}", e["value"], e["exact"])).collect()
    };
    assert_eq!(values(&elsewhere.stdout), values(&here.stdout));
    assert!(!String::from_utf8_lossy(&elsewhere.stderr).contains("hotmesh-report-"), "a notice names the temporary folder");
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

/// Issue 27: a sweep whose grid spans ±1e308 made plotters' tick search spin for ever. The
/// picture's axis range is checked before anything is computed (exit 2, naming the picture),
/// at every precision.
#[test]
fn a_plot_axis_that_overflows_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let (csv, png) = (dir.path().join("s.csv"), dir.path().join("s.png"));
    let start = std::time::Instant::now();
    let sweep = |precision: &str| run(&["sweep", "examples/fig51.json", "--vertex", "2", "--bounds", "-1e308,1e308,0,1", "--n", "3", "--precision", precision, "-o", csv.to_str().unwrap(), "--plot", png.to_str().unwrap()]);
    for precision in ["f64", "exact"] {
        let r = sweep(precision);
        no_panic(&r);
        assert_eq!(r.code, Some(2), "{precision}: {}", r.stderr);
        assert!(r.stderr.contains("axis cannot be drawn") && r.stderr.contains("s.png"), "{}", r.stderr);
    }
    assert!(start.elapsed().as_secs() < 30 && !png.exists() && !csv.exists());
}

/// Issue 27: `--log /dev/full` said "No space left on device" and named no path.
#[test]
fn a_failed_side_write_names_its_path() {
    if !Path::new("/dev/full").exists() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o.json");
    let r = run(&["optimize", "examples/fig51.json", "--iters", "1", "--smooth-iters", "2", "-o", out.to_str().unwrap(), "--log", "/dev/full"]);
    no_panic(&r);
    assert_eq!(r.code, Some(2), "{}", r.stderr);
    assert!(r.stderr.contains("/dev/full: cannot write"), "{}", r.stderr);
}

/// Issue 27: `barrier` on a vertex no triangle uses said it "is on the boundary".
#[test]
fn barrier_on_an_unused_vertex_says_so() {
    let dir = tempfile::tempdir().unwrap();
    let mesh = dir.path().join("unused.json");
    std::fs::write(&mesh, r#"{"points": [[0,0],[1,0],[1,1],[0,1],[0.5,0.5],[5,5]], "triangles": [[0,1,4],[1,2,4],[2,3,4],[3,0,4]]}"#).unwrap();
    let r = run(&["barrier", mesh.to_str().unwrap(), "--vertex", "5"]);
    no_panic(&r);
    assert_eq!(r.code, Some(2), "{}", r.stderr);
    assert!(r.stderr.contains("in no triangle") && !r.stderr.contains("boundary;"), "{}", r.stderr);
    // A boundary vertex is still called one.
    let r = run(&["barrier", mesh.to_str().unwrap(), "--vertex", "0"]);
    assert!(r.code == Some(2) && r.stderr.contains("on the boundary"), "{}", r.stderr);
}

/// Issue 27: the polygon reader rejected a byte-order mark, echoed a 3 MB offending line in
/// full, and read `/dev/zero` without limit (as did `experiment`): it now reads as the mesh
/// readers do.
#[test]
fn polygon_and_experiment_files_are_read_like_meshes() {
    let dir = tempfile::tempdir().unwrap();
    let bom = dir.path().join("bom.poly");
    std::fs::write(&bom, b"\xEF\xBB\xBF0 0\n1 0\n1 1\n0 1\n").unwrap();
    let out = dir.path().join("m.json");
    let r = run(&["generate", "polygon", bom.to_str().unwrap(), "--vertices", "100", "-o", out.to_str().unwrap()]);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let long = dir.path().join("long.poly");
    std::fs::write(&long, format!("0 0\n1 0\n{}\n0 1\n", "x".repeat(3_000_000))).unwrap();
    let r = run(&["generate", "polygon", long.to_str().unwrap(), "--vertices", "100", "-o", out.to_str().unwrap()]);
    no_panic(&r);
    assert_eq!(r.code, Some(2));
    assert!(r.stderr.len() < 1000 && r.stderr.contains("long.poly:3"), "{} bytes: {}", r.stderr.len(), &r.stderr[..r.stderr.len().min(300)]);
    if Path::new("/dev/zero").exists() {
        for args in [vec!["generate", "polygon", "/dev/zero", "--vertices", "100", "-o", out.to_str().unwrap()], vec!["experiment", "/dev/zero", "--out", dir.path().to_str().unwrap()]] {
            let started = std::time::Instant::now();
            let out = hotmesh().args(&args).env("HOTMESH_MAX_INPUT_BYTES", "100000").output().unwrap();
            assert_eq!(out.status.code(), Some(2), "{args:?}");
            assert!(String::from_utf8_lossy(&out.stderr).contains("HOTMESH_MAX_INPUT_BYTES"), "{args:?}");
            assert!(started.elapsed().as_secs() < 10);
        }
    }
}

/// Issue 27: `generate polygon` of a triangle 1e-15 high pushed boundary points until 12 GB;
/// the boundary's share is counted before it is split, and the request refused (exit 2).
#[test]
fn a_sliver_polygon_is_refused_before_its_boundary_is_split() {
    let dir = tempfile::tempdir().unwrap();
    let poly = dir.path().join("sliver.poly");
    std::fs::write(&poly, "0 0\n2 0\n1 1e-15\n").unwrap();
    let started = std::time::Instant::now();
    let r = run(&["generate", "polygon", poly.to_str().unwrap(), "--vertices", "200", "-o", dir.path().join("m.json").to_str().unwrap()]);
    no_panic(&r);
    assert_eq!(r.code, Some(2), "{}", r.stderr);
    assert!(r.stderr.contains("too few"), "{}", r.stderr);
    assert!(started.elapsed().as_secs() < 10);
}

/// Issue 27: `optimize` on a square scaled by 1e200 printed "inf -> inf" and "angles 45.00° to
/// 45.00°" with exit 0; the f64 optimizer now refuses a mesh whose objective is not finite.
#[test]
fn optimize_refuses_a_mesh_beyond_f64() {
    let dir = tempfile::tempdir().unwrap();
    let mesh = dir.path().join("huge.json");
    std::fs::write(&mesh, fan_json([0.5, 0.5], 1e200)).unwrap();
    let out = dir.path().join("o.json");
    let r = run(&["optimize", mesh.to_str().unwrap(), "--iters", "2", "-o", out.to_str().unwrap()]);
    no_panic(&r);
    assert_eq!(r.code, Some(2), "{}", r.stderr);
    assert!(r.stdout.is_empty() && r.stderr.contains("huge.json") && !out.exists(), "{} {}", r.stdout, r.stderr);
}

/// The exact energy of a mesh file, from the library (the CLI's exact mode is checked against it).
fn library_exact(path: &Path) -> ::hotmesh::scalar::Exact {
    let loaded = ::hotmesh::io::load(path, &Default::default()).unwrap();
    ::hotmesh::energy::energy::<::hotmesh::scalar::Exact>(&loaded.mesh, &::hotmesh::energy::EnergySpec::formula(::hotmesh::energy::Star::Star1)).unwrap()
}

/// Issue 30: exact mode always vouches. Below f64's range (coordinates scaled by 2^-266 and by
/// 1e-160) it prints the correctly rounded f64 with the true bound of that rounding (a nonzero
/// bound: the gap underflows, so it is never 0), and the fraction; beyond it (1e300) the
/// fraction and the decimal, with `value` null (JSON has no infinity). Every case exits 0, and
/// the fraction is the library's exact value.
#[test]
fn exact_mode_vouches_below_and_beyond_f64s_range() {
    use ::hotmesh::scalar::{Exact, Scalar};
    let dir = tempfile::tempdir().unwrap();
    for (name, scale) in [("tiny266", 2f64.powi(-266)), ("tiny160", 1e-160), ("big300", 1e300)] {
        let mesh = dir.path().join(format!("{name}.json"));
        std::fs::write(&mesh, fan_json([0.5, 0.5], scale)).unwrap();
        let r = run(&["energy", mesh.to_str().unwrap(), "--precision", "exact", "--json"]);
        no_panic(&r);
        assert_eq!(r.code, Some(0), "{name}: {}", r.stderr);
        let v: Value = serde_json::from_str(&r.stdout).unwrap();
        let exact = library_exact(&mesh);
        assert_eq!(v["exact"].as_str(), Some(exact.to_fraction_string().as_str()), "{name}");
        let decimal: f64 = v["decimal"].as_str().unwrap().parse().unwrap();
        match v["value"].as_f64() {
            Some(value) => {
                let bound = v["error_bound"].as_f64().unwrap();
                let err = (Exact::from_f64(value) - exact.clone()).abs_value();
                assert!(err <= Exact::from_f64(bound) && bound > 0.0, "{name}: value {value:e} ± {bound:e}, exact {}", v["decimal"]);
                assert!(bound <= 2f64.powi(-1073), "{name}: the bound {bound:e} is not that of an underflow");
            }
            None => {
                assert!(v["value"].is_null() && exact.to_f64().is_infinite(), "{name}: {}", r.stdout);
                // The decimal of 1.67e1199 overflows a parse to f64 too: it says so by its exponent.
                assert!(decimal.is_infinite() && v["decimal"].as_str().unwrap().ends_with("e1199"), "{name}: {}", v["decimal"]);
            }
        }
    }
    let unit = run(&["energy", "examples/fig51.json", "--precision", "exact", "--json"]);
    let v: Value = serde_json::from_str(&unit.stdout).unwrap();
    assert_eq!(v["error_bound"].as_f64(), Some(0.0));
}

/// Issue 30: an exactly-zero energy (one right triangle under `--boundary interior`: no term
/// counts) was refused at f64 ("error bound 1.9e-301 is inf of the value 0e0"): a computed 0 has
/// no relative accuracy, so the exact evaluation decides and an exact 0 is printed as such. A
/// computed 0 that is not exactly 0 stays refused (the 1e-160 square at f64).
#[test]
fn an_exact_zero_is_proved_not_refused() {
    let dir = tempfile::tempdir().unwrap();
    let right = dir.path().join("right.json");
    std::fs::write(&right, r#"{"points": [[0, 0], [1, 0], [0, 1]], "triangles": [[0, 1, 2]]}"#).unwrap();
    for precision in ["f64", "mpfr:128"] {
        let r = run(&["energy", right.to_str().unwrap(), "--boundary", "interior", "--precision", precision, "--json"]);
        assert_eq!(r.code, Some(0), "{precision}: {}", r.stderr);
        let v: Value = serde_json::from_str(&r.stdout).unwrap();
        assert_eq!((v["value"].as_f64(), v["error_bound"].as_f64(), v["exact"].as_str(), v["precision"].as_str()), (Some(0.0), Some(0.0), Some("0"), Some("exact")), "{precision}");
    }
    let tiny = dir.path().join("tiny.json");
    std::fs::write(&tiny, fan_json([0.5, 0.5], 1e-160)).unwrap();
    let r = run(&["energy", tiny.to_str().unwrap(), "--precision", "f64"]);
    assert_eq!(r.code, Some(3), "{}", r.stderr);
}

/// Issue 27: `grad --compare --plot noext` printed a Rust debug value (ImageError(Unsupported…));
/// a picture path without .png or .svg is named and refused.
#[test]
fn a_picture_without_a_known_extension_is_refused_plainly() {
    let dir = tempfile::tempdir().unwrap();
    let pic = dir.path().join("noext");
    let r = run(&["grad", "examples/fig51.json", "--compare", "--repeats", "1", "--plot", pic.to_str().unwrap()]);
    no_panic(&r);
    assert_eq!(r.code, Some(2), "{}", r.stderr);
    assert!(r.stderr.contains("expected .svg or .png") && !r.stderr.contains("ImageError"), "{}", r.stderr);
}

/// The unit square with one interior vertex (4) at its centre: the issue's `base.json`.
fn centred_square(dir: &Path) -> PathBuf {
    let mesh = dir.join("base.json");
    std::fs::write(&mesh, fan_json([0.5, 0.5], 1.0)).unwrap();
    mesh
}

/// Issue 27: `sweep` at f64 printed what it could not vouch for, and a confident wrong verdict:
/// toward (0.5, 0) from above it said "finite → 2.34375e-1" where the limit is +∞ at rate 1,
/// and along the segment to (0.5, 1e-13) it printed 0.2343749999999547 where the exact value is
/// 5.21e10. Now f64 refuses (exit 3, naming the point), and `auto` climbs per point to the
/// precision that vouches and gets both right.
#[test]
fn sweep_vouches_for_every_value_or_refuses() {
    use ::hotmesh::scalar::{Exact, Scalar};
    let dir = tempfile::tempdir().unwrap();
    let mesh = centred_square(dir.path());
    let csv = dir.path().join("a.csv");
    let sweep = |shape: &[&str], precision: &str| {
        let mut args = vec!["sweep", mesh.to_str().unwrap(), "--vertex", "4"];
        args.extend_from_slice(shape);
        args.extend_from_slice(&["--precision", precision, "-o", csv.to_str().unwrap()]);
        run(&args)
    };
    let approach = ["--approach", "0.5,0,0,1", "--n", "48"];
    let r = sweep(&approach, "f64");
    no_panic(&r);
    assert_eq!(r.code, Some(3), "{}", r.stderr);
    assert!(r.stdout.is_empty() && r.stderr.contains("step") && r.stderr.contains("auto"), "{} {}", r.stdout, r.stderr);
    for precision in ["auto", "exact"] {
        let r = sweep(&approach, precision);
        assert_eq!(r.code, Some(0), "{precision}: {}", r.stderr);
        let rate: f64 = r.stdout.split("δ^-").nth(1).and_then(|t| t.trim().parse().ok()).unwrap_or_else(|| panic!("{precision}: {}", r.stdout));
        assert!(r.stdout.contains("+∞") && (rate - 1.0).abs() < 0.01, "{precision}: {}", r.stdout);
    }
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(text.contains("delta,energy_0,error_bound_0"), "{text}");
    let line = ["--line", "0.5,0.5,0.5,1e-13", "--n", "60"];
    let r = sweep(&line, "f64");
    assert_eq!(r.code, Some(3), "{}", r.stderr);
    let r = sweep(&line, "auto");
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(text.contains("# precision: auto (f64 at"), "{text}");
    let last: Vec<f64> = text.lines().last().unwrap().split(',').map(|x| x.parse().unwrap()).collect();
    let loaded = ::hotmesh::io::load(&mesh, &Default::default()).unwrap();
    let exact = ::hotmesh::landscape::moved_energies::<Exact>(
        &loaded.mesh,
        ::hotmesh::mesh::VertexId::new(4),
        &[0.5, 1e-13].map(Exact::from_f64),
        &[::hotmesh::energy::EnergySpec::formula(::hotmesh::energy::Star::Star1)],
        ::hotmesh::landscape::Connectivity::Keep,
    )
    .unwrap()
    .remove(0);
    let (value, bound) = (last[3], last[4]);
    assert!((Exact::from_f64(value) - exact.clone()).abs_value() <= Exact::from_f64(bound), "printed {value:e} ± {bound:e}, exact {:e}", exact.to_f64());
    assert!(value > 5e10, "{value}");
}

/// Issue 31: `grad --compare` computed the exact gradient several times (150 s a pass at 100k
/// triangles) with no way to skip it. The reference is computed once: in full (the exact row is
/// that pass, with no error claimed against itself), on an even sample (local errors only, no
/// global error and no exact row), or not at all.
#[test]
fn grad_compare_computes_the_exact_reference_once_in_full_sampled_or_not_at_all() {
    let table = |reference: &str| -> Value {
        let r = run(&["grad", "examples/fig51.json", "--compare", "--repeats", "1", "--reference", reference, "--json"]);
        assert_eq!(r.code, Some(0), "{reference}: {}", r.stderr);
        serde_json::from_str::<Value>(&r.stdout).unwrap()["table"].clone()
    };
    let row = |t: &Value, method: &str| t["rows"].as_array().unwrap().iter().find(|r| r["method"] == method).cloned();
    let full = table("full");
    let n = full["n_triangles"].as_u64().unwrap();
    assert_eq!(full["reference_triangles"].as_u64(), Some(n));
    let exact = row(&full, "exact").expect("an exact row with the full reference");
    assert_eq!(exact["seconds"], full["reference_seconds"]);
    assert!(exact["max_relative_error"].is_null());
    assert!(row(&full, "reverse").unwrap()["max_relative_error"].as_f64().unwrap() <= row(&full, "reverse").unwrap()["error_budget"].as_f64().unwrap());

    let sampled = table("sample:2");
    assert_eq!(sampled["reference_triangles"].as_u64(), Some(2));
    assert!(row(&sampled, "exact").is_none(), "no exact row on a sample");
    let reverse = row(&sampled, "reverse").unwrap();
    assert!(reverse["max_relative_error"].is_null() && reverse["worst_local_error"].as_f64().is_some());

    let none = table("none");
    assert_eq!(none["reference_triangles"].as_u64(), Some(0));
    assert!(row(&none, "reverse").unwrap()["worst_local_error"].is_null());

    for bad in ["sample:0", "sample:x", "half"] {
        let r = run(&["grad", "examples/fig51.json", "--compare", "--reference", bad]);
        assert_eq!(r.code, Some(2), "{bad}: {}", r.stderr);
        assert!(r.stderr.contains("expected auto, full, none or sample:N"), "{bad}: {}", r.stderr);
    }
}

/// The 6×6-cell grid of the unit square (each cell cut along its diagonal) with weights
/// `scale · h² · sin(7 v)` at vertex `v`: ⋆1 turns negative on more interior edges as `scale`
/// grows.
fn weighted_grid_json(scale: f64) -> String {
    let n = 6;
    let h = 1.0 / n as f64;
    let mut points = Vec::new();
    let mut weights = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            let v = points.len();
            points.push(format!("[{:?}, {:?}]", i as f64 * h, j as f64 * h));
            weights.push(format!("{:?}", scale * h * h * (7.0 * v as f64).sin()));
        }
    }
    let id = |i: usize, j: usize| j * (n + 1) + i;
    let mut triangles = Vec::new();
    for j in 0..n {
        for i in 0..n {
            triangles.push(format!("[{}, {}, {}]", id(i, j), id(i + 1, j), id(i + 1, j + 1)));
            triangles.push(format!("[{}, {}, {}]", id(i, j), id(i + 1, j + 1), id(i, j + 1)));
        }
    }
    format!(r#"{{"points": [{}], "weights": [{}], "triangles": [{}]}}"#, points.join(", "), weights.join(", "), triangles.join(", "))
}

/// Issue 27: `poisson` printed its error norms without a bound. Each norm now carries a
/// rigorous bound (an H-matrix certificate of the solve, the norms in bounded arithmetic); where
/// the certificate fails, it refuses with exit 3 naming the vertex.
#[test]
fn poisson_vouches_for_its_norms_or_refuses() {
    let dir = tempfile::tempdir().unwrap();
    let plain = write(dir.path(), "plain.json", &weighted_grid_json(0.0));
    let v = json(&run(&["poisson", p(&plain), "--json"]));
    for key in ["l2", "l2_abs", "max", "l2_field"] {
        let (value, bound) = (v[key].as_f64().unwrap(), v["bounds"][key].as_f64().unwrap());
        assert!(bound > 0.0 && bound < 1e-10 * value, "{key}: {value:e} ± {bound:e}");
    }
    let text = run(&["poisson", p(&plain)]);
    assert!(text.stdout.contains("(±"), "{}", text.stdout);
    // Growing weights: vouched, until the certificate fails and the command refuses.
    let mut refused_at = None;
    for k in 0..24 {
        let scale = 0.25 * 1.5f64.powi(k);
        let mesh = write(dir.path(), &format!("w{k}.json"), &weighted_grid_json(scale));
        let r = run(&["poisson", p(&mesh), "--json"]);
        no_panic(&r);
        match r.code {
            Some(0) => {
                let v: Value = serde_json::from_str(&r.stdout).unwrap();
                assert!(v["bounds"]["max"].as_f64().unwrap().is_finite());
            }
            Some(3) => {
                assert!(r.stderr.contains("cannot vouch for the solution at vertex"), "{}", r.stderr);
                assert!(r.stdout.is_empty(), "a refused run printed: {}", r.stdout);
                refused_at = Some(scale);
                break;
            }
            other => panic!("scale {scale}: exit {other:?}: {}", r.stderr),
        }
    }
    assert!(refused_at.is_some(), "no weight scale made the certificate fail");
}

/// Issue 27: the optimizer's per-iteration log printed energies without bounds. Each row now
/// carries `after_bound`, a rigorous bound on its `after` against the exact energy of that
/// iteration's mesh (the last row's mesh is the output, so its bound must cover the output's
/// exact ★1-HOT), `trial_bound` on its `f(M')`, and bounds on its angles
/// (`optimize::log::tests` checks those against exact rational cotangents).
#[test]
fn optimizer_log_rows_carry_rigorous_bounds() {
    use ::hotmesh::scalar::{Exact, Scalar};
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("in.json");
    let gen = run(&["generate", "square", "--vertices", "120", "--jitter", "0.5", "--seed", "4", "-o", p(&input)]);
    assert_eq!(gen.code, Some(0), "{}", gen.stderr);
    // (method, sizing, whether `after` is the plain ★1-HOT the exact check computes): hot's
    // default objective is sizing-weighted, the smoothers log the plain energy.
    for (method, sizing, plain) in [("lloyd", "input", true), ("hot", "uniform", true), ("hot", "input", false), ("nsh", "input", false)] {
        let (out, log) = (dir.path().join(format!("{method}-{sizing}.json")), dir.path().join(format!("{method}-{sizing}.log.json")));
        let r = run(&["optimize", p(&input), "-o", p(&out), "--method", method, "--sizing", sizing, "--iters", "4", "--smooth-iters", "4", "--log-json", p(&log)]);
        assert_eq!(r.code, Some(0), "{method}: {}", r.stderr);
        let text = std::fs::read_to_string(&log).unwrap();
        let v: Value = serde_json::from_str(&text).unwrap();
        let rows = v.as_array().or_else(|| v["rows"].as_array()).expect("rows");
        assert!(!rows.is_empty());
        for row in rows {
            let b = row["after_bound"].as_f64().unwrap_or_else(|| panic!("{method}: a row without a bound: {row}"));
            assert!(b > 0.0 && b < 1e-9 * row["after"].as_f64().unwrap(), "{method}: {row}");
            // The trial f(M') and the angles are claims about a mesh too: bounded, tightly.
            let t = row["trial_bound"].as_f64().unwrap_or_else(|| panic!("{method}: a row without a trial bound: {row}"));
            assert!(t > 0.0 && t < 1e-9 * row["trial"].as_f64().unwrap().abs(), "{method}: {row}");
            for key in ["min_angle_bound", "max_angle_bound"] {
                let a = row[key].as_f64().unwrap();
                assert!(a > 0.0 && a < 1e-9, "{method}: {key} {row}");
            }
        }
        if !plain {
            continue;
        }
        let last = rows.last().unwrap();
        let (after, bound) = (last["after"].as_f64().unwrap(), last["after_bound"].as_f64().unwrap());
        let exact = library_exact(&out);
        let err = (Exact::from_f64(after) - exact).abs_value().to_f64();
        assert!(err <= bound, "{method}: |after − exact| = {err:e} > {bound:e}");
    }
    // The summary's angles carry the same bounds, and the text prints them as vouched for.
    let out = dir.path().join("summary.json");
    let r = run(&["optimize", p(&input), "-o", p(&out), "--method", "lloyd", "--smooth-iters", "3", "--json"]);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let v: Value = serde_json::from_str(&r.stdout).unwrap();
    for key in ["min", "max"] {
        let b = v["angle_bounds"][key].as_f64().unwrap_or_else(|| panic!("no angle bound {key}: {}", v["angle_bounds"]));
        assert!(b > 0.0 && b < 1e-9, "{key}: {b}");
    }
    let last = v["rows"].as_array().unwrap().last().unwrap().clone();
    assert_eq!(last["min_angle_deg"], v["min_angle_deg"], "the last row's mesh is the output");
}

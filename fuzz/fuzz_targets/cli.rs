//! The command line as a user drives it: a small mesh (scaled by a power of two anywhere in
//! f64's range) written to a file, and one of `energy`, `sweep` (approach or segment), `info`,
//! `check`, `kernel`, `barrier`, `optimize` (lloyd) or `dec` run on it by the real binary with fuzzed arguments.
//!
//! Asserts, for every run: the exit status is 0, 2 or 3 (never a panic, a signal or another
//! code), nothing says "panicked", and the run ends within its time budget. For every exit 0 of
//! `energy` and `sweep`, the numbers printed are checked against the library's exact value:
//! `energy`'s value within its `error_bound` (or `null` only for an exact value beyond f64), a
//! sweep's last point within its `error_bound_0` column; `poisson`'s max error and `optimize`'s
//! angles within their bounds of the exact ones.
//!
//! The binary is `$HOTMESH_BIN`, else `../target/debug/hotmesh` (what `cargo test` builds);
//! `scripts/fuzz.sh` builds it when missing. Input layout: byte 0 the command, bytes 1..=8 its
//! parameters, byte 9 the scale exponent, the rest the mesh ([`common::mesh_from_bytes`]).
#![no_main]
use hotmesh::energy::{energy, EnergySpec, Star};
use hotmesh::landscape::{moved_energies, Connectivity};
use hotmesh::mesh::{LabeledMesh, VertexId};
use hotmesh::scalar::{Exact, Scalar};
use libfuzzer_sys::fuzz_target;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

mod common;

/// The longest a command on a mesh of at most 10 vertices may take (the test build, a loaded
/// 2-core machine): far beyond any honest run, short of a hang.
const BUDGET: Duration = Duration::from_secs(60);

const PRECISIONS: [&str; 5] = ["f64", "mpfr:128", "auto", "exact", "mpfr:64"];

fn binary() -> PathBuf {
    std::env::var_os("HOTMESH_BIN").map(PathBuf::from).unwrap_or_else(|| PathBuf::from("../target/debug/hotmesh"))
}

struct Ran {
    code: i32,
    stdout: String,
    stderr: String,
}

/// Runs the binary, killing it past [`BUDGET`] (which fails the input).
fn run(args: &[String]) -> Ran {
    let mut child = Command::new(binary())
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap_or_else(|e| panic!("cannot start {}: {e} (set HOTMESH_BIN or run scripts/fuzz.sh)", binary().display()));
    let start = Instant::now();
    loop {
        if child.try_wait().unwrap().is_some() {
            break;
        }
        if start.elapsed() > BUDGET {
            let _ = child.kill();
            panic!("{args:?} ran past its time budget of {BUDGET:?}");
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    let out = child.wait_with_output().unwrap();
    let ran = Ran {
        code: out.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    };
    assert!(matches!(ran.code, 0 | 2 | 3), "{args:?} exited {} (a signal is -1):\n{}", ran.code, ran.stderr);
    assert!(!ran.stderr.contains("panicked"), "{args:?} panicked:\n{}", ran.stderr);
    ran
}

/// A lattice number from a byte: quarters in [-32, 32).
fn quarter(b: u8) -> f64 {
    (b as i8) as f64 / 4.0
}

/// `optimize --json`'s angles within their `angle_bounds` of the output mesh's exact extreme
/// angles (exact rational cotangents, 200-bit atan2).
fn check_angles(ran: &Ran, out: &Path) {
    let v: serde_json::Value = serde_json::from_str(&ran.stdout).unwrap_or_else(|e| panic!("optimize --json printed no JSON ({e}):\n{}", ran.stdout));
    let Ok(loaded) = hotmesh::io::load(out, &Default::default()) else { panic!("optimize wrote {} but it does not load", out.display()) };
    let Some(exact) = hotmesh::optimize::log::exact_extreme_angles(&loaded.mesh) else { return };
    for (k, (value, bound)) in [("min_angle_deg", "min"), ("max_angle_deg", "max")].into_iter().enumerate() {
        let (printed, b) = (v[value].as_f64().expect("an angle"), v["angle_bounds"][bound].as_f64().expect("its bound"));
        let gap = hotmesh::rug::Float::with_val(200, &exact[k] - printed).abs();
        assert!(gap <= b, "{value} {printed} ± {b} is {gap} from the exact {}", exact[k]);
    }
}

/// `|printed − exact| ≤ bound`, exactly.
fn within(printed: f64, bound: f64, exact: &Exact) -> bool {
    (Exact::from_f64(printed) - exact.clone()).abs_value() <= Exact::from_f64(bound)
}

fn check_energy(ran: &Ran, mesh: &LabeledMesh, spec: &EnergySpec) {
    let Ok(exact) = energy::<Exact>(mesh, spec) else { return };
    let v: serde_json::Value = serde_json::from_str(&ran.stdout).expect("energy --json prints JSON");
    if let Some(q) = v["exact"].as_str() {
        assert_eq!(q, exact.to_fraction_string(), "the printed fraction is not the exact value");
    }
    match (v["value"].as_f64(), v["error_bound"].as_f64()) {
        (Some(value), Some(bound)) => assert!(within(value, bound, &exact), "printed {value:e} ± {bound:e}, exact {:e}", exact.to_f64()),
        (None, _) => assert!(exact.to_f64().is_infinite() && v["exact"].is_string(), "no value printed: {v}"),
        (Some(value), None) => panic!("{value:e} printed with no bound"),
    }
}

/// The last data row of a sweep's CSV against the exact energy at its point.
/// `poisson --json` at exit 0: the printed max error is within its bound of the exact DEC
/// solution's (exact rational elimination, on meshes small enough for it).
fn check_poisson(ran: &Ran, mesh: &LabeledMesh) {
    use hotmesh::dec::{certify::exact_dec_solution, Manufactured};
    let obj: serde_json::Value = serde_json::from_str(&ran.stdout).expect("poisson --json prints JSON");
    let (printed, bound) = (obj["max"].as_f64().expect("max"), obj["bounds"]["max"].as_f64().expect("a printed max has a finite bound"));
    if mesh.n_vertices() > 40 {
        return;
    }
    let problem = Manufactured::Harmonic;
    let f: Vec<f64> = mesh.labels.points.iter().map(|p| problem.f(*p)).collect();
    let g: Vec<f64> = mesh.labels.points.iter().map(|p| problem.u(*p)).collect();
    let Ok(exact) = exact_dec_solution(mesh, &f, &g) else { panic!("exit 0, yet the exact system is singular: {mesh:?}") };
    let used: Vec<bool> = (0..mesh.n_vertices()).map(|v| mesh.topology.triangles().iter().any(|t| t.iter().any(|x| x.index() == v))).collect();
    let exact_max = (0..mesh.n_vertices())
        .filter(|&v| used[v])
        .map(|v| (exact[v].clone() - Exact::from_f64(g[v])).abs_value())
        .fold(Exact::zero(), |a, b| if b > a { b } else { a });
    assert!(within(printed, bound, &exact_max), "poisson: max {printed:e} ± {bound:e}, exact {:e}: {mesh:?}", exact_max.to_f64());
}

fn check_sweep_row(csv: &Path, mesh: &LabeledMesh, vertex: usize, point_of: impl Fn(&[f64]) -> [Exact; 2]) {
    let text = std::fs::read_to_string(csv).expect("a sweep that exits 0 writes its CSV");
    let Some(row) = text.lines().filter(|l| !l.starts_with('#')).skip(1).last() else { return };
    let cells: Vec<&str> = row.split(',').collect();
    let n = cells.len();
    let (value, bound) = (cells[n - 2], cells[n - 1]);
    if value.is_empty() {
        // Undefined (both empty) or not computed (bound inf): nothing printed to check.
        return;
    }
    let nums: Vec<f64> = cells[..n - 2].iter().map(|c| c.parse().expect("a CSV number")).collect();
    let (value, bound): (f64, f64) = (value.parse().unwrap(), bound.parse().unwrap());
    let p = point_of(&nums);
    let spec = EnergySpec::formula(Star::Star1);
    let Ok(mut e) = moved_energies::<Exact>(mesh, VertexId::new(vertex), &p, &[spec], Connectivity::Keep) else {
        panic!("{row}: a value is printed where the exact energy is undefined");
    };
    let exact = e.remove(0);
    assert!(within(value, bound, &exact), "{row}: printed {value:e} ± {bound:e}, exact {:e}", exact.to_f64());
}

fuzz_target!(|data: &[u8]| {
    if data.len() < 11 {
        return;
    }
    let (params, rest) = data.split_at(10);
    let Some(mesh) = common::mesh_from_bytes(rest) else { return };
    // Scaled by 2^k (exactly: powers of two), weights by 4^k, anywhere in f64's range.
    let k = (params[9] as i8) as i32 * 8;
    let (s, s2) = (2f64.powi(k), 2f64.powi(2 * k));
    let points: Vec<[f64; 2]> = mesh.labels.points.iter().map(|p| [p[0] * s, p[1] * s]).collect();
    let weights: Vec<f64> = mesh.labels.weights.iter().map(|w| w * s2).collect();
    if points.iter().flatten().chain(&weights).any(|x| !x.is_finite() || (*x != 0.0 && x.abs() < f64::MIN_POSITIVE)) {
        return;
    }
    let triangles: Vec<[usize; 3]> = (0..mesh.n_triangles()).map(|t| mesh.topology.triangle(hotmesh::mesh::TriangleId::new(t)).map(|v| v.index())).collect();
    let Ok(mesh) = LabeledMesh::from_arrays(&points, Some(&weights), &triangles) else { return };
    let dir = std::env::temp_dir().join(format!("hotmesh-fuzz-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("m.json");
    hotmesh::io::save(&path, &mesh, &[]).unwrap();
    // The mesh as the binary reads it (orientation normalized, as the checks must see it).
    let Ok(loaded) = hotmesh::io::load(&path, &Default::default()) else { return };
    let m = path.to_str().unwrap().to_string();
    let csv = dir.join("s.csv").to_str().unwrap().to_string();
    let vertex = params[1] as usize % mesh.n_vertices();
    let precision = PRECISIONS[params[2] as usize % PRECISIONS.len()].to_string();
    let a = |s: &str| s.to_string();
    match params[0] % 8 {
        0 | 1 => {
            let ran = run(&[a("energy"), m.clone(), a("--json"), a("--precision"), precision]);
            if ran.code == 0 {
                check_energy(&ran, &loaded.mesh, &EnergySpec::formula(Star::Star1));
            }
        }
        2 => {
            // Toward (tx, ty) from (dx, dy): δ = 0.1 · 2^-i, i < n.
            let (t, d) = ([quarter(params[3]) * s, quarter(params[4]) * s], [quarter(params[5]), quarter(params[6])]);
            let n = 2 + params[7] as usize % 60;
            let spec = format!("{:e},{:e},{:e},{:e}", t[0], t[1], d[0], d[1]);
            let ran = run(&[a("sweep"), m.clone(), a("--vertex"), vertex.to_string(), a("--approach"), spec, a("--n"), n.to_string(), a("--precision"), precision, a("-o"), csv.clone()]);
            if ran.code == 0 {
                let e = |x: f64| Exact::from_f64(x);
                check_sweep_row(Path::new(&csv), &loaded.mesh, vertex, |row| {
                    let delta = e(row[0]);
                    [e(t[0]) + delta.clone() * e(d[0]), e(t[1]) + delta * e(d[1])]
                });
            }
        }
        3 => {
            let seg = [quarter(params[3]) * s, quarter(params[4]) * s, quarter(params[5]) * s, quarter(params[6]) * s];
            let n = 2 + params[7] as usize % 40;
            let spec = format!("{:e},{:e},{:e},{:e}", seg[0], seg[1], seg[2], seg[3]);
            let ran = run(&[a("sweep"), m.clone(), a("--vertex"), vertex.to_string(), a("--line"), spec, a("--n"), n.to_string(), a("--precision"), precision, a("-o"), csv.clone()]);
            if ran.code == 0 {
                // Columns t, x, y: the point is printed in full (17 digits read back exactly).
                check_sweep_row(Path::new(&csv), &loaded.mesh, vertex, |row| [Exact::from_f64(row[1]), Exact::from_f64(row[2])]);
            }
        }
        4 if params[3] & 1 == 1 => {
            let out = dir.join("o.json");
            let ran = run(&[a("optimize"), m.clone(), a("-o"), out.to_str().unwrap().into(), a("--method"), a("lloyd"), a("--smooth-iters"), a("2"), a("--json")]);
            if ran.code == 0 {
                check_angles(&ran, &out);
            }
        }
        4 => drop(run(&[a("info"), m.clone()])),
        5 => drop(run(&[a("check"), m.clone(), a("--json")])),
        6 => drop(run(&[a(if params[3] & 1 == 0 { "kernel" } else { "barrier" }), m.clone(), a("--vertex"), vertex.to_string()])),
        7 if params[3] & 1 == 1 => {
            let ran = run(&[a("poisson"), m.clone(), a("--json"), a("--problem"), a("harmonic")]);
            if ran.code == 0 {
                check_poisson(&ran, &loaded.mesh);
            }
        }
        _ => drop(run(&[a("dec"), m.clone()])),
    }
});

//! After a criterion run: the ratios the issues ask for, computed from the same run's estimates
//! (`target/criterion/**/new/{benchmark,estimates}.json`), so nobody divides by hand.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Mean time in nanoseconds of every benchmark of `group` that this run measured, by full id
/// (`group/function/parameter`).
pub fn mean_times(group: &str) -> BTreeMap<String, f64> {
    // Criterion writes under the workspace's target directory; a bench runs in its package's
    // folder, two levels below the workspace root.
    let workspace_target = || Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target");
    let target = std::env::var_os("CARGO_TARGET_DIR").map_or_else(workspace_target, PathBuf::from);
    let mut out = BTreeMap::new();
    collect(&target.join("criterion").join(group), &mut out);
    out
}

fn collect(dir: &Path, out: &mut BTreeMap<String, f64>) {
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    for entry in entries.flatten() {
        let path = entry.path();
        if path.file_name().is_some_and(|n| n == "new") {
            let read = |f: &str| -> Option<serde_json::Value> {
                serde_json::from_str(&std::fs::read_to_string(path.join(f)).ok()?).ok()
            };
            if let (Some(b), Some(e)) = (read("benchmark.json"), read("estimates.json")) {
                if let (Some(id), Some(mean)) = (b["full_id"].as_str(), e["mean"]["point_estimate"].as_f64()) {
                    out.insert(id.to_string(), mean);
                }
            }
        } else if path.is_dir() {
            collect(&path, out);
        }
    }
}

/// Prints `numerator / denominator` for each pair whose two ids were both measured.
pub fn print_ratios(title: &str, times: &BTreeMap<String, f64>, pairs: &[(String, String)]) {
    println!("\n{title}");
    for (num, den) in pairs {
        if let (Some(a), Some(b)) = (times.get(num), times.get(den)) {
            println!("  {num:<52} / {den:<44} = {:>9.2}", a / b);
        }
    }
}

//! Every bundled experiment parses and runs.

use hotmesh::study::{list_experiments, run_experiment};

#[test]
fn every_bundled_experiment_runs() {
    let list = list_experiments();
    assert_eq!(list.len(), 9);
    let dir = tempfile::tempdir().unwrap();
    for (name, title) in &list {
        assert!(!title.starts_with("(invalid"), "{name}: {title}");
        let t = std::time::Instant::now();
        let out = run_experiment(name, &dir.path().join(name), &Default::default()).unwrap();
        println!("{name}: {} files in {:.2} s\n{}", out.files.len(), t.elapsed().as_secs_f64(), out.summary.lines().filter(|l| l.starts_with("- ")).take(8).collect::<Vec<_>>().join("\n"));
        assert!(out.files.iter().any(|f| f == "summary.md"));
        assert!(out.summary.contains("Differences from the original program"));
    }
    assert!(run_experiment("no-such-experiment", dir.path(), &Default::default()).is_err());
}

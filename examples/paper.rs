//! Regenerates every computational claim of SPEC §4 into a directory:
//! `cargo run --release --example paper -- OUT_DIR` (default `out/paper`).
fn main() -> Result<(), hotmesh::study::StudyError> {
    let out = std::env::args().nth(1).unwrap_or_else(|| "out/paper".into());
    let report = hotmesh::study::run_paper(std::path::Path::new(&out), &hotmesh::study::PaperOptions::default())?;
    for c in &report.claims {
        println!("{:8} {}", c.id, if c.pass { "PASS" } else { "FAIL" });
    }
    println!("{:.1} s, report in {}/report.md", report.seconds, out);
    Ok(())
}

//! [M] §8 Q4: the DEC Poisson error on initial, ★1-HOT- and HOT-bar-★1-optimized meshes.
//!
//! `cargo run --release --example q4_dec [OUT.json]` prints the markdown table (the default,
//! seeded study of `hotmesh::study::Q4Options::default()`) and writes the JSON report if asked.

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let start = std::time::Instant::now();
    let report = hotmesh::study::run_q4_study(&hotmesh::study::Q4Options::default());
    println!("{}", report.to_markdown());
    eprintln!("q4_dec: {:.1} s", start.elapsed().as_secs_f64());
    if let Some(path) = std::env::args().nth(1) {
        std::fs::write(&path, serde_json::to_string_pretty(&report)?)?;
        eprintln!("wrote {path}");
    }
    Ok(())
}

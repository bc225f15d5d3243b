//! `experiment`: one of the reference program's bundled experiments, or a spec file.

use anyhow::Result;
use std::path::Path;

pub(super) fn cmd_experiment(name: &str, out: &Path) -> Result<()> {
    if name == "list" {
        for (n, title) in hotmesh::study::list_experiments() {
            println!("{n:<28} {title}");
        }
        return Ok(());
    }
    let outcome = hotmesh::study::run_experiment(name, out, &crate::progress::terminal())?;
    println!("{}", outcome.summary);
    for f in &outcome.files {
        println!("wrote {f}");
    }
    Ok(())
}

//! `paper`: every computational claim of [M] regenerated into a directory.

use anyhow::Result;
use std::path::Path;

pub(super) fn cmd_paper(out: &Path, quick: bool, svg: bool) -> Result<()> {
    let mut opts = if quick { hotmesh::study::PaperOptions::quick() } else { hotmesh::study::PaperOptions::default() };
    if !quick {
        opts.progress = crate::progress::terminal();
    }
    if svg {
        opts.image_ext = "svg".into();
    }
    let report = hotmesh::study::run_paper(out, &opts)?;
    for c in &report.claims {
        println!("{:<5} {}  {}", c.id, if c.pass { "PASS" } else { "FAIL" }, c.statement);
    }
    println!("wrote {} ({:.1} s)", out.join("report.md").display(), report.seconds);
    if !report.all_pass() {
        anyhow::bail!("some claims FAILED; see {}", out.join("report.md").display());
    }
    Ok(())
}

//! `retriangulation-study`: [M] §8 questions 1-3 and C14 over seeded random meshes.

use anyhow::Result;

pub(super) fn cmd_retriangulation_study(seeds: u64, json: bool) -> Result<()> {
    let opts = hotmesh::optimize::C14StudyOptions { seeds: (1..=seeds).collect(), ..Default::default() };
    let report = hotmesh::optimize::run_c14_study(&opts);
    if json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        println!("{}", report.to_markdown());
    }
    Ok(())
}

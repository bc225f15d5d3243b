//! `barrier`: [M] Thm 6.2's barrier analysis of an interior vertex.

use super::commands::{Session, vertex_at, vertex_of};
use anyhow::{Context, Result};
use hotmesh::energy::{EnergySpec, Star};
use std::path::Path;

pub(super) fn cmd_barrier(session: &Session, path: &Path, v: usize, as_json: bool) -> Result<()> {
    let loaded = session.load_mesh(path)?;
    let vid = vertex_of(&loaded, v)?;
    let mut specs: Vec<EnergySpec> = Star::ALL.into_iter().map(EnergySpec::formula).collect();
    specs.push(EnergySpec::theory(Star::Star1));
    specs.extend(Star::ALL.into_iter().map(|s| EnergySpec::formula(s).normalized(hotmesh::energy::Normalization::Area2)));
    let opts = hotmesh::landscape::BarrierOptions { input: loaded.source.clone(), ..Default::default() };
    let report = hotmesh::landscape::barrier_analysis(&loaded.mesh, vid, &specs, &opts).with_context(|| vertex_at(&loaded, v))?;
    if as_json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        println!("{}", report.to_markdown());
    }
    Ok(())
}

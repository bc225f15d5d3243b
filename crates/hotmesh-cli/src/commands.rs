//! The dispatch from parsed arguments to each command's file, and what the commands share:
//! the [`Session`] (loading a mesh with the global options), and the provenance of every JSON
//! output.

use super::args::{Cli, Command};
use hotmesh::energy::EnergySpec;
use hotmesh::io::{load, LoadOptions, Loaded};
use anyhow::Result;
use serde_json::Value;
use std::path::Path;

/// What every command that reads a mesh shares: how mesh files are loaded, from the global
/// flags. Passed down explicitly rather than kept in a global.
pub(super) struct Session {
    pub load: LoadOptions,
}

impl Session {
    /// Loads a mesh with the session's options, printing the loader's notices to stderr.
    pub(super) fn load_mesh(&self, path: &Path) -> Result<Loaded> {
        let loaded = load(path, &self.load)?;
        for w in &loaded.warnings {
            eprintln!("warning: {w}");
        }
        Ok(loaded)
    }
}

pub fn run(cli: Cli) -> Result<()> {
    let session = Session { load: LoadOptions { node_weight_attribute: cli.weight_attribute, ..LoadOptions::default() } };
    let session = &session;
    match cli.command {
        Command::Energy {
            mesh,
            energy,
            all,
            per_triangle,
            json,
        } => super::energy::cmd_energy(session, &mesh, &energy, all, per_triangle.as_deref(), json),
        Command::Grad { mesh, energy, compare: true, plot, repeats, reference, json, .. } => {
            super::grad_compare::cmd_grad_compare(session, &mesh, &energy.spec(), repeats, reference.0, plot.as_deref(), json)
        }
        Command::Grad {
            mesh,
            energy,
            wrt,
            method,
            json,
            ..
        } => super::grad::cmd_grad(session, &mesh, &energy, wrt, method, json),
        Command::Info { mesh, json } => super::info::cmd_info(session, &mesh, json),
        Command::Convert { input, output, energies, binary } => super::convert::cmd_convert(session, &input, &output, energies, binary),
        Command::Plot {
            mesh,
            output,
            no_dual,
            size,
        } => super::plot::cmd_plot(session, &mesh, &output, !no_dual, size),
        Command::Report { json } => super::energy::cmd_report(session, json),
        Command::Paper { out, quick, svg } => super::paper::cmd_paper(&out, quick, svg),
        Command::Experiment { name, out } => super::experiment::cmd_experiment(&name, &out),
        Command::Kernel { mesh, vertex, json } => super::kernel::cmd_kernel(session, &mesh, vertex, json),
        Command::Barrier { mesh, vertex, json } => super::barrier::cmd_barrier(session, &mesh, vertex, json),
        Command::Sweep { mesh, vertex, bounds, line, approach, n, connectivity, energy, output, plot } => {
            let shape = match (line, approach) {
                (Some(l), _) => super::sweep::SweepShape::Line([l[0], l[1]], [l[2], l[3]]),
                (_, Some(a)) => super::sweep::SweepShape::Approach([a[0], a[1]], [a[2], a[3]]),
                _ => super::sweep::SweepShape::Grid(bounds),
            };
            super::sweep::cmd_sweep(session, &mesh, vertex, shape, n, connectivity, &energy, &output, plot.as_deref())
        }
        Command::Regular { points, output, json } => super::regular::cmd_regular(session, &points, &output, json),
        Command::Check { mesh, json } => super::regular::cmd_check(session, &mesh, json),
        Command::Generate(args) => super::generate::cmd_generate(&args),
        Command::Optimize(args) => super::optimize::cmd_optimize(session, &args),
        Command::OptimizeStudy(args) => super::optimize::cmd_optimize_study(&args),
        Command::Poisson(a) => super::dec::cmd_poisson(session, &a),
        Command::Dec(a) => super::dec::cmd_dec(session, &a),
        Command::Convergence(a) => super::dec::cmd_convergence(&a),
        Command::DecStudy(a) => super::dec::cmd_dec_study(&a),
        Command::RetriangulationStudy(a) => super::retriangulation_study::cmd_retriangulation_study(&a),
    }
}

/// `file:line` of vertex `v`, for messages about it (the boundary, the kernel).
pub(super) fn vertex_at(loaded: &Loaded, v: usize) -> String {
    loaded.locations.vertex(v).unwrap_or_else(|| loaded.source.clone())
}

pub(super) fn vertex_of(loaded: &Loaded, v: usize) -> Result<hotmesh::mesh::VertexId> {
    anyhow::ensure!(v < loaded.mesh.n_vertices(), "--vertex {v}: the mesh has {} vertices", loaded.mesh.n_vertices());
    Ok(hotmesh::mesh::VertexId::new(v))
}

/// What produced an output: recorded in every JSON object.
pub(super) fn provenance(loaded: &Loaded) -> Value {
    serde_json::to_value(loaded.provenance()).unwrap_or(Value::Null)
}

pub(super) fn spec_json(spec: &EnergySpec) -> Value {
    serde_json::to_value(spec).unwrap_or(Value::Null)
}

//! The mesh producers the refinement studies know by name: the generated mesh itself, the
//! classical smoothers and the HOT optimizers of [`crate::optimize::method`]. A producer's
//! output is checked before it is judged: it must cover the same area as its input (a
//! re-triangulation that filled in a re-entrant corner would change the problem), so such a
//! mesh is refused, not judged.
//!
//! ```
//! use hotmesh::study::producers::{producer, METHODS};
//! assert!(METHODS.contains(&"lloyd"));
//! let lloyd = producer("lloyd", 3)?;
//! let mesh = hotmesh::dec::unit_square_mesh(6, 0.3, 1);
//! let produced = (lloyd.run)(&mesh)?;
//! assert_eq!(produced.n_vertices(), mesh.n_vertices());
//! assert!(producer("no-such-method", 3).is_err());
//! # Ok::<(), hotmesh::Error>(())
//! ```

use super::refinement::Producer;
use crate::energy::{EnergySpec, Star};
use crate::mesh::LabeledMesh;
use crate::optimize::{optimize, Method, MethodOptions};

/// The names [`producer`] accepts. `nsh-w` is `nsh` descending in the weights too.
pub const METHODS: &[&str] = &["input", "lloyd", "odt", "laplacian", "hot", "nsh", "nsh-w"];

fn area(m: &LabeledMesh) -> f64 {
    m.topology.triangle_ids().map(|t| m.doubled_signed_area(t).abs() / 2.0).sum()
}

/// Runs `method` on ★1-HOT (boundary fixed, the domain's edges constrained, `iters`
/// iterations at most) and checks that the domain kept its area.
fn method_producer(name: &str, method: Method, weights: bool, iters: usize) -> Producer {
    let label = name.to_string();
    Producer::new(name, move |m| {
        let mut o = MethodOptions::new(method, EnergySpec::formula(Star::Star1));
        o.iters = iters;
        o.optimize_weights = weights;
        let r = optimize(m, &o, &mut |_| {})?;
        let (a0, a1) = (area(m), area(&r.mesh));
        if (a1 - a0).abs() > 1e-9 * a0 {
            return Err(crate::Error::from(crate::Failure(format!("the {label} mesh covers area {a1} instead of {a0}: the domain changed"))));
        }
        Ok(r.mesh)
    })
}

/// The producer called `name` (one of [`METHODS`]); `iters` bounds an optimizer's iterations.
pub fn producer(name: &str, iters: usize) -> Result<Producer, crate::Failure> {
    match name {
        "input" => Ok(Producer::input()),
        "lloyd" => Ok(method_producer(name, Method::Lloyd, false, iters)),
        "odt" => Ok(method_producer(name, Method::Odt, false, iters)),
        "laplacian" => Ok(method_producer(name, Method::Laplacian, false, iters)),
        "hot" => Ok(method_producer(name, Method::Hot, true, iters)),
        "nsh" => Ok(method_producer(name, Method::Nsh, false, iters)),
        "nsh-w" => Ok(method_producer(name, Method::Nsh, true, iters)),
        other => Err(format!("unknown method {other:?}; known: {}", METHODS.join(", ")).into()),
    }
}

//! What an energy is: a star, an extrapolation family, a boundary policy and a normalization.

use serde::{Deserialize, Serialize};
use std::fmt;

/// The Hodge star whose error the energy bounds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "clap", derive(clap::ValueEnum))]
pub enum Star {
    #[serde(rename = "0")]
    #[cfg_attr(feature = "clap", value(name = "0"))]
    /// ★0: the primal 0-forms' star (vertex control volumes).
    Star0,
    #[serde(rename = "1")]
    #[cfg_attr(feature = "clap", value(name = "1"))]
    /// ★1: the edges' star (dual edge over primal edge), the one DEC's Laplacian uses.
    Star1,
    #[serde(rename = "2")]
    #[cfg_attr(feature = "clap", value(name = "2"))]
    /// ★2: the triangles' star.
    Star2,
}

impl Star {
    /// Every star, in order.
    pub const ALL: [Star; 3] = [Star::Star0, Star::Star1, Star::Star2];

    /// The half-edge term is `(c_p d³h + c_q d h³) / 12` ([SPEC §3](crate::docs::spec)):
    /// ★0 = d³h/4 + dh³/12, ★1 = (d³h + dh³)/3, ★2 = d³h/12 + dh³/4.
    /// Kept as integers over 12 so the exact backend stays exact.
    pub const fn twelfths(self) -> (i64, i64) {
        match self {
            Star::Star0 => (3, 1),
            Star::Star1 => (4, 4),
            Star::Star2 => (1, 3),
        }
    }
    /// 0, 1 or 2.
    pub const fn index(self) -> usize {
        match self {
            Star::Star0 => 0,
            Star::Star1 => 1,
            Star::Star2 => 2,
        }
    }
}

/// How HOT is extrapolated from regular meshes to labeled abstract triangulations.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "clap", derive(clap::ValueEnum))]
#[serde(rename_all = "kebab-case")]
pub enum Family {
    /// `f_{p,2}`: the \[H\] appendix formulas summed as they stand.
    Formula,
    /// `t_{p,2}`: each edge's terms times `sgn(Σ_{Δ∋σ} h_Δ(σ))` (\[M\] (3.1)/(3.2)). For stars 0 and
    /// 2 this is an extension by definition ([proofs/theory_family.md](crate::docs::proofs::theory_family)).
    Theory,
}

/// How a boundary edge (one incident triangle) counts.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "clap", derive(clap::ValueEnum))]
#[serde(rename_all = "kebab-case")]
pub enum BoundaryPolicy {
    /// As the formula gives it (\[H\]; the default for `f`).
    Signed,
    /// Times `sgn(h)` (the default for `t`).
    Theory,
    /// Only when `h > 0` (the reference program's per-edge evaluation).
    PositiveOnly,
    /// Not at all: only interior edges count. With the boundary vertices fixed (every optimizer
    /// here fixes them) this is the part of the energy the free vertices shape most directly;
    /// its boundary terms are the difference to `signed`.
    Interior,
}

/// What each triangle's contribution is divided by.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "clap", derive(clap::ValueEnum))]
#[serde(rename_all = "kebab-case")]
pub enum Normalization {
    /// The contribution as it is (\[H\]'s energies).
    None,
    /// `a(Δ)`.
    Area,
    /// `a(Δ)²`: HOT-bar of \[M\] §7, dimensionless and scale invariant.
    Area2,
}

impl Family {
    /// Every family.
    pub const ALL: [Family; 2] = [Family::Formula, Family::Theory];
}

impl BoundaryPolicy {
    /// Every boundary policy.
    pub const ALL: [BoundaryPolicy; 4] = [BoundaryPolicy::Signed, BoundaryPolicy::Theory, BoundaryPolicy::PositiveOnly, BoundaryPolicy::Interior];
}

impl Normalization {
    /// Every normalization.
    pub const ALL: [Normalization; 3] = [Normalization::None, Normalization::Area, Normalization::Area2];

    /// The power of the area a contribution is divided by (0, 1 or 2): the normalizer is
    /// `a^-p`, so its derivative with respect to the area is `-p · normalizer / area`.
    pub const fn area_power(self) -> i32 {
        match self {
            Normalization::None => 0,
            Normalization::Area => 1,
            Normalization::Area2 => 2,
        }
    }

    /// The factor every contribution of a triangle is multiplied by, `1/a(Δ)^p`, from the
    /// triangle's doubled signed area `A = ±2a` (so `1/a = 2/|A|`, `1/a² = 4/A²`); `None` for
    /// no normalization. The one definition every kernel (value, adjoint) uses.
    #[inline(always)]
    pub fn factor<S: crate::scalar::Scalar>(self, doubled_signed_area: &S) -> Option<S> {
        match self {
            Normalization::None => None,
            Normalization::Area => Some(S::from_f64(2.0) / doubled_signed_area.abs_value()),
            Normalization::Area2 => Some(S::from_f64(4.0) / doubled_signed_area.square()),
        }
    }
}

/// One HOT-type energy.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct EnergySpec {
    /// Which Hodge star's error it bounds.
    pub star: Star,
    /// \[H\]'s formula or \[M\]'s theory terms ([SPEC §3](crate::docs::spec)).
    pub family: Family,
    /// What boundary edges contribute.
    pub boundary: BoundaryPolicy,
    /// What each triangle's contribution is divided by.
    pub normalization: Normalization,
}

impl EnergySpec {
    /// `f_{p,2}` with the signed boundary: \[H\]'s HOT_{2,2}.
    pub const fn formula(star: Star) -> Self {
        EnergySpec {
            star,
            family: Family::Formula,
            boundary: BoundaryPolicy::Signed,
            normalization: Normalization::None,
        }
    }
    /// `t_{p,2}` with the theory boundary policy.
    pub const fn theory(star: Star) -> Self {
        EnergySpec {
            star,
            family: Family::Theory,
            boundary: BoundaryPolicy::Theory,
            normalization: Normalization::None,
        }
    }
    /// The same energy with another normalization.
    pub const fn normalized(self, normalization: Normalization) -> Self {
        EnergySpec {
            normalization,
            ..self
        }
    }
    /// The same energy with another boundary policy.
    pub const fn with_boundary(self, boundary: BoundaryPolicy) -> Self {
        EnergySpec { boundary, ..self }
    }
    /// Whether an edge's sign needs the other incident triangle.
    pub const fn needs_neighbors(&self) -> bool {
        matches!(self.family, Family::Theory)
    }
    /// \[H\]'s signed formula: every term counts with +1 as it stands, so no edge needs its
    /// neighbour or its own height's sign (the kernels' fast path).
    pub const fn every_term_counts(&self) -> bool {
        matches!((self.family, self.boundary), (Family::Formula, BoundaryPolicy::Signed))
    }
}

impl fmt::Display for EnergySpec {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let fam = match self.family {
            Family::Formula => "f",
            Family::Theory => "t",
        };
        let norm = match self.normalization {
            Normalization::None => "",
            Normalization::Area => "/a",
            Normalization::Area2 => "/a²",
        };
        let b = match self.boundary {
            BoundaryPolicy::Signed => "signed",
            BoundaryPolicy::Theory => "theory",
            BoundaryPolicy::PositiveOnly => "positive-only",
            BoundaryPolicy::Interior => "interior",
        };
        write!(f, "{fam}_{{{},2}}{norm} [boundary {b}]", self.star.index())
    }
}

/// The "Sb" energy of the reference program: `Σ_Δ a(Δ)^area_power · |c - centroid|^dist_power`.
/// `dist_power` must be even so that the energy stays rational (exact backend).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct SbSpec {
    /// The power of each triangle's area.
    pub area_power: i32,
    /// The (even) power of the circumcenter's distance from the centroid.
    pub dist_power: u32,
}

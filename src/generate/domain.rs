//! The named domains: the one list of shapes that `generate`, DEC's refinement studies and the
//! graded meshes all mesh, so that an L-shape is the same L-shape everywhere.

use super::polygon::PolygonDomain;
use std::f64::consts::TAU;

/// A named domain. The same value means the same shape in [`super::generate`],
/// [`crate::dec::refined_domain`] and [`crate::optimize::graded::graded_domain`].
///
/// ```
/// use hotmesh::generate::Domain;
/// // The L-shape's re-entrant corner sits at the origin; its area is 3.
/// let l = Domain::LShape.polygon(0.1);
/// assert!(l.outer.contains(&[0.0, 0.0]));
/// assert_eq!(Domain::LShape.area(), 3.0);
/// assert_eq!(Domain::Holed.polygon(0.1).holes.len(), 1);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[cfg_attr(feature = "clap", derive(clap::ValueEnum))]
#[serde(rename_all = "kebab-case")]
pub enum Domain {
    /// The unit square `[0, 1]²`.
    Square,
    /// The unit disk around the origin; its boundary is meshed as a regular polygon.
    Disk,
    /// `(-1, 1)² \ [0, 1] × [-1, 0]`: a re-entrant corner of angle 3π/2 at the origin.
    #[serde(rename = "lshape")]
    #[cfg_attr(feature = "clap", value(name = "lshape", alias = "l-shape"))]
    LShape,
    /// `(-1, 1)² \ [-¼, ¼]²`: a square with a square hole (not simply connected).
    Holed,
}

impl Domain {
    /// Every named domain.
    pub const ALL: [Domain; 4] = [Domain::Square, Domain::Disk, Domain::LShape, Domain::Holed];

    /// A short name, for reports (what the command line accepts).
    pub fn name(self) -> &'static str {
        match self {
            Domain::Square => "square",
            Domain::Disk => "disk",
            Domain::LShape => "lshape",
            Domain::Holed => "holed",
        }
    }

    /// The area of the continuous domain (the disk's is π; its polygon's is a little less).
    pub fn area(self) -> f64 {
        match self {
            Domain::Square => 1.0,
            Domain::Disk => std::f64::consts::PI,
            Domain::LShape => 3.0,
            Domain::Holed => 4.0 - 0.25,
        }
    }

    /// The polygon meshed for a boundary spacing of about `h`: the disk is the inscribed
    /// regular polygon with `max(round(2π/h), 8)` sides.
    pub fn polygon(self, h: f64) -> PolygonDomain {
        self.polygon_with_disk_sides(((TAU / h).round() as usize).max(8))
    }

    /// The polygon, with the disk inscribed as a regular `disk_sides`-gon (the other domains
    /// are polygons already). The outer ring is counter-clockwise from its first vertex, the
    /// holes clockwise.
    pub fn polygon_with_disk_sides(self, disk_sides: usize) -> PolygonDomain {
        let square = |a: f64, b: f64| vec![[a, a], [b, a], [b, b], [a, b]];
        let (outer, holes) = match self {
            Domain::Square => (square(0.0, 1.0), vec![]),
            Domain::Disk => {
                let k = disk_sides.max(3);
                let ring = (0..k)
                    .map(|i| {
                        let t = TAU * i as f64 / k as f64;
                        [t.cos(), t.sin()]
                    })
                    .collect();
                (ring, vec![])
            }
            Domain::LShape => (vec![[-1.0, -1.0], [0.0, -1.0], [0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [-1.0, 1.0]], vec![]),
            Domain::Holed => {
                let mut hole = square(-0.25, 0.25);
                hole.reverse();
                (square(-1.0, 1.0), vec![hole])
            }
        };
        PolygonDomain { outer, holes }
    }
}

impl Domain {
    /// The boundary rings (outer first, then the holes) the DEC studies mesh at spacing `h`:
    /// [`Domain::polygon_with_disk_sides`] with the disk at least a 64-gon, however coarse the
    /// mesh, so that the boundary's error stays below the coarsest levels' discretization
    /// error ([`crate::dec::refined_domain`] and the graded meshes use it).
    pub fn study_rings(self, h: f64) -> Vec<Vec<[f64; 2]>> {
        let polygon = self.polygon_with_disk_sides(((TAU / h).ceil() as usize).max(64));
        polygon.rings().cloned().collect()
    }
}

impl std::fmt::Display for Domain {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

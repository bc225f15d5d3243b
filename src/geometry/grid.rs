//! A uniform grid of buckets over axis-aligned boxes: "which items may touch this box" in time
//! proportional to the box's size, not to the number of items. The sizing field looks up the
//! background triangle of a point with it, and the smoothers the boundary edges near a cell.
//!
//! ```
//! use hotmesh::geometry::grid::BoxGrid;
//! // Two unit boxes far apart; a point finds only the box it is in.
//! let boxes = [([0.0, 0.0], [1.0, 1.0]), ([5.0, 5.0], [6.0, 6.0])];
//! let grid = BoxGrid::new(&boxes, 8);
//! assert_eq!(grid.at([0.5, 0.5]), &[0]);
//! assert!(grid.at([5.5, 5.5]).contains(&1));
//! ```

/// Items bucketed by the grid cells their bounding boxes touch.
#[derive(Clone, Debug)]
pub struct BoxGrid {
    lo: [f64; 2],
    cell: f64,
    dims: [usize; 2],
    /// Bucket `c` holds `items[start[c]..start[c + 1]]`.
    start: Vec<u32>,
    items: Vec<u32>,
}

/// An axis-aligned box `(lo, hi)`.
pub type Aabb = ([f64; 2], [f64; 2]);

/// The bounding box of `points`.
pub fn bounding_box(points: &[[f64; 2]]) -> Aabb {
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in points {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    (lo, hi)
}

impl BoxGrid {
    /// A grid of about `per_side` cells along the longer side of the boxes' extent (clamped to
    /// 1..=4096) holding item `i` in every cell its box `boxes[i]` touches.
    pub fn new(boxes: &[Aabb], per_side: usize) -> BoxGrid {
        let corners: Vec<[f64; 2]> = boxes.iter().flat_map(|b| [b.0, b.1]).collect();
        let (lo, hi) = bounding_box(&corners);
        let side = (hi[0] - lo[0]).max(hi[1] - lo[1]).max(f64::MIN_POSITIVE);
        let cell = side / per_side.clamp(1, 4096) as f64;
        let dims = [((hi[0] - lo[0]) / cell) as usize + 1, ((hi[1] - lo[1]) / cell) as usize + 1];
        let mut g = BoxGrid { lo, cell, dims, start: vec![0; dims[0] * dims[1] + 1], items: Vec::new() };
        let spans: Vec<([usize; 2], [usize; 2])> = boxes.iter().map(|b| (g.cell_of(b.0), g.cell_of(b.1))).collect();
        for (a, b) in &spans {
            g.for_cells(*a, *b, |c, g| g.start[c + 1] += 1);
        }
        for c in 0..dims[0] * dims[1] {
            g.start[c + 1] += g.start[c];
        }
        let mut fill = g.start.clone();
        g.items = vec![0; g.start[dims[0] * dims[1]] as usize];
        for (i, (a, b)) in spans.iter().enumerate() {
            g.for_cells(*a, *b, |c, g| {
                g.items[fill[c] as usize] = i as u32;
                fill[c] += 1;
            });
        }
        g
    }

    fn for_cells(&mut self, a: [usize; 2], b: [usize; 2], mut f: impl FnMut(usize, &mut BoxGrid)) {
        for j in a[1]..=b[1] {
            for i in a[0]..=b[0] {
                f(j * self.dims[0] + i, self);
            }
        }
    }

    /// The cell of `p`, clamped to the grid (a point outside it belongs to the nearest cell).
    fn cell_of(&self, p: [f64; 2]) -> [usize; 2] {
        std::array::from_fn(|k| (((p[k] - self.lo[k]) / self.cell).floor().max(0.0) as usize).min(self.dims[k] - 1))
    }

    /// The items in the cell of `p` (empty when none touches it).
    pub fn at(&self, p: [f64; 2]) -> &[u32] {
        let [i, j] = self.cell_of(p);
        let c = j * self.dims[0] + i;
        &self.items[self.start[c] as usize..self.start[c + 1] as usize]
    }

    /// Whether any item whose box touches the cells of `b` satisfies `hit` (an item touching
    /// several cells is asked once per cell).
    pub fn any_near(&self, b: Aabb, mut hit: impl FnMut(usize) -> bool) -> bool {
        let (a, z) = (self.cell_of(b.0), self.cell_of(b.1));
        for j in a[1]..=z[1] {
            for i in a[0]..=z[0] {
                let c = j * self.dims[0] + i;
                if self.items[self.start[c] as usize..self.start[c + 1] as usize].iter().any(|&t| hit(t as usize)) {
                    return true;
                }
            }
        }
        false
    }
}

//! Closed triangle meshes as solid shapes (walls and bodies from CAD files): point
//! containment by the parity of a vertical ray's crossings.
//!
//! Written here, not taken from a crate: parry3d's queries are f32 by default and bring their
//! own vector types, while all this needs is one ray-parity test per lattice point, sped up
//! by binning the triangles on a horizontal grid.

/// A closed, consistently oriented triangle mesh (3D only), in metres.
#[derive(Clone, Debug, PartialEq)]
pub struct TriangleMesh {
    triangles: Vec<[[f64; 3]; 3]>,
    min: [f64; 3],
    max: [f64; 3],
    /// Horizontal grid of `cells[0] × cells[1]` bins of width `cell`, each listing the
    /// triangles whose horizontal bounding box overlaps it.
    cell: f64,
    cells: [usize; 2],
    bins: Vec<Vec<u32>>,
}

impl TriangleMesh {
    /// Bins the triangles; the caller has checked that the mesh is closed.
    pub fn new(triangles: Vec<[[f64; 3]; 3]>) -> Self {
        let mut min = [f64::INFINITY; 3];
        let mut max = [f64::NEG_INFINITY; 3];
        for v in triangles.iter().flatten() {
            for a in 0..3 {
                min[a] = min[a].min(v[a]);
                max[a] = max[a].max(v[a]);
            }
        }
        // About √n bins per side, so that a bin holds a few triangles.
        let side = ((triangles.len() as f64).sqrt().ceil() as usize).clamp(1, 512);
        let extent = (max[0] - min[0]).max(max[1] - min[1]).max(1e-12);
        let cell = extent / side as f64;
        let cells = [
            (((max[0] - min[0]) / cell).ceil() as usize).max(1),
            (((max[1] - min[1]) / cell).ceil() as usize).max(1),
        ];
        let mut bins = vec![Vec::new(); cells[0] * cells[1]];
        let index = |x: f64, a: usize| (((x - min[a]) / cell) as usize).min(cells[a] - 1);
        for (t, tri) in triangles.iter().enumerate() {
            let lo = |a: usize| tri.iter().map(|v| v[a]).fold(f64::INFINITY, f64::min);
            let hi = |a: usize| tri.iter().map(|v| v[a]).fold(f64::NEG_INFINITY, f64::max);
            for i in index(lo(0), 0)..=index(hi(0), 0) {
                for j in index(lo(1), 1)..=index(hi(1), 1) {
                    bins[i * cells[1] + j].push(t as u32);
                }
            }
        }
        Self {
            triangles,
            min,
            max,
            cell,
            cells,
            bins,
        }
    }

    /// Moves the mesh by `d` (the bins move with it).
    pub fn translate(&mut self, d: [f64; 3]) {
        let points = self.triangles.iter_mut().flatten();
        for v in points.chain([&mut self.min, &mut self.max]) {
            for (x, dx) in v.iter_mut().zip(d) {
                *x += dx;
            }
        }
    }

    /// The bounding box.
    pub fn bounds(&self) -> ([f64; 3], [f64; 3]) {
        (self.min, self.max)
    }

    /// The enclosed volume (divergence theorem over the oriented triangles).
    pub fn volume(&self) -> f64 {
        let v: f64 = self
            .triangles
            .iter()
            .map(|[a, b, c]| {
                a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
                    + a[2] * (b[0] * c[1] - b[1] * c[0])
            })
            .sum();
        (v / 6.0).abs()
    }

    /// Whether `p` lies inside: an odd number of triangles above it.
    pub fn contains(&self, p: [f64; 3]) -> bool {
        if (0..3).any(|a| p[a] < self.min[a] || p[a] > self.max[a]) {
            return false;
        }
        // The ray is shifted sideways by an irrational fraction of the mesh size, so that it
        // never runs exactly through an edge or vertex (lattice points often line up with a
        // CAD model's edges), where shared edges would be counted twice.
        let shift = 1e-7 * self.cell * self.cells[0].max(self.cells[1]) as f64;
        let p = [
            p[0] + 0.577_215_664_9 * shift,
            p[1] + 0.618_033_988_7 * shift,
            p[2],
        ];
        let bin = |a: usize| {
            (((p[a] - self.min[a]).max(0.0) / self.cell) as usize).min(self.cells[a] - 1)
        };
        let crossings = self.bins[bin(0) * self.cells[1] + bin(1)]
            .iter()
            .filter(|&&t| {
                let [a, b, c] = self.triangles[t as usize];
                // Barycentric coordinates of (p.x, p.y) in the triangle's projection.
                let det = (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]);
                if det.abs() < 1e-300 {
                    return false;
                }
                let u = ((p[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (p[1] - a[1])) / det;
                let v = ((b[0] - a[0]) * (p[1] - a[1]) - (p[0] - a[0]) * (b[1] - a[1])) / det;
                if u < 0.0 || v < 0.0 || u + v > 1.0 {
                    return false;
                }
                let z = a[2] + u * (b[2] - a[2]) + v * (c[2] - a[2]);
                z > p[2]
            })
            .count();
        crossings % 2 == 1
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The unit cube [0, 1]³ as 12 outward triangles.
    pub fn cube() -> TriangleMesh {
        let v = |i: usize| [(i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64];
        let quads = [
            [0, 2, 3, 1],
            [4, 5, 7, 6],
            [0, 1, 5, 4],
            [2, 6, 7, 3],
            [0, 4, 6, 2],
            [1, 3, 7, 5],
        ];
        let tris = quads
            .iter()
            .flat_map(|q| [[v(q[0]), v(q[1]), v(q[2])], [v(q[0]), v(q[2]), v(q[3])]])
            .collect();
        TriangleMesh::new(tris)
    }

    #[test]
    fn cube_contains_its_inside_only() {
        let c = cube();
        assert!((c.volume() - 1.0).abs() < 1e-12);
        assert!(c.contains([0.5, 0.5, 0.5]));
        assert!(c.contains([0.05, 0.95, 0.05]));
        assert!(!c.contains([1.05, 0.5, 0.5]));
        assert!(!c.contains([0.5, 0.5, -0.01]));
        assert!(!c.contains([0.5, 0.5, 1.01]));
        // Through the diagonal edge shared by two triangles of the top face.
        assert!(c.contains([0.3, 0.3, 0.5]));
        let mut moved = c.clone();
        moved.translate([2.0, 0.0, 0.0]);
        assert!(moved.contains([2.5, 0.5, 0.5]) && !moved.contains([0.5, 0.5, 0.5]));
    }
}

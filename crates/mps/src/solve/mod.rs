//! Sparse symmetric positive-definite solves: matrices assembled block-parallel (scalar CSR,
//! [`Csr`], and D × D block CSR, [`BlockCsr`]) and a preconditioned conjugate gradient
//! (Hestenes & Stiefel 1952; Saad 2003, Alg. 9.1), preconditioned by Jacobi or by one
//! smoothed-aggregation multigrid V-cycle (`amg`).
//!
//! Written by hand because no Rust crate offers a parallel sparse matrix–vector product with
//! CG (see shared/design/dependencies.md). Reductions sum fixed-size chunks in a fixed order,
//! so the result does not depend on the thread count.

mod amg;
mod block_csr;
mod csr;
mod sparse;

pub use block_csr::BlockCsr;
pub use csr::Csr;

use amg::Multigrid;
use sparse::Sparse;

use crate::vector::Vect;
use rayon::prelude::*;

/// A symmetric positive-definite matrix, as the conjugate gradient uses it.
pub trait SpdMatrix: Sync {
    fn rows(&self) -> usize;
    /// y = A x.
    fn mul(&self, x: &[f64], y: &mut [f64]);
    /// The diagonal entries, in row order.
    fn diagonal(&self, out: &mut Vec<f64>);
    /// Pushes the columns and values of scalar row `i`.
    fn entries(&self, i: usize, cols: &mut Vec<u32>, vals: &mut Vec<f64>);
    /// Unknowns per node: the multigrid aggregates nodes, and keeps their components apart.
    fn block(&self) -> usize {
        1
    }
}

/// Rows per partial sum of the reductions ([`dot`]): fixed, so that the sums, and with them
/// every solve, do not depend on the thread count.
const CHUNK: usize = 2048;

/// Vectors shorter than this are swept by the calling thread alone: their few microseconds
/// of work cost less than waking another thread (docs/performance.md). The sweep keeps the
/// same chunks, so the sums do not change.
const SERIAL_BELOW: usize = 32_768;

/// The smallest number of items, of `item` entries each, a parallel sweep of `n` entries
/// hands one thread: all of them below [`SERIAL_BELOW`].
fn min_len(n: usize, item: usize) -> usize {
    if n < SERIAL_BELOW { usize::MAX } else { item }
}

/// The smallest number of chunks a parallel sweep of `n` entries hands one thread.
fn min_chunks(n: usize) -> usize {
    if n < SERIAL_BELOW { usize::MAX } else { 1 }
}

/// Deterministic parallel dot product.
pub fn dot(a: &[f64], b: &[f64]) -> f64 {
    let partial: Vec<f64> = a
        .par_chunks(CHUNK)
        .zip(b.par_chunks(CHUNK))
        .with_min_len(min_chunks(a.len()))
        .map(|(x, y)| x.iter().zip(y).map(|(p, q)| p * q).sum::<f64>())
        .collect();
    partial.iter().sum()
}

/// The rigid motions of `points` as near-nullspace vectors of a D-component field (rows
/// point by point, component by component; `count` values a row): D translations and the
/// rotations (1 in 2D, 3 in 3D) about the points' centroid. Returns `count`, D(D + 1)/2.
pub fn rigid_motions<const D: usize>(points: &[Vect<D>], out: &mut Vec<f64>) -> usize {
    // Each rotation as the pair (u, v) of the axes of its plane: u gets −x_v, v gets x_u.
    let rotations: &[(usize, usize)] = match D {
        2 => &[(0, 1)],
        3 => &[(1, 2), (2, 0), (0, 1)],
        _ => &[],
    };
    let count = D + rotations.len();
    let centre = points.iter().fold(Vect::<D>::zeros(), |s, p| s + p) / points.len().max(1) as f64;
    out.clear();
    for p in points {
        let x = p - centre;
        for a in 0..D {
            out.extend((0..D).map(|c| if a == c { 1.0 } else { 0.0 }));
            out.extend(rotations.iter().map(|&(u, v)| {
                if a == u {
                    -x[v]
                } else if a == v {
                    x[u]
                } else {
                    0.0
                }
            }));
        }
    }
    count
}

/// Settings of an iterative solve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolverSettings {
    /// Stop when ‖r‖ ≤ tolerance · ‖b‖.
    pub relative_tolerance: f64,
    pub max_iterations: usize,
    pub preconditioner: Preconditioner,
}

/// The preconditioner M of the conjugate gradient.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Preconditioner {
    /// M = diag(A): cheapest a solve, but its iterations grow with the unknowns across.
    Jacobi,
    /// One smoothed-aggregation multigrid V-cycle, rebuilt for each matrix: its iterations
    /// hardly grow with resolution, but its set-up costs tens of Jacobi iterations
    /// (docs/performance.md).
    Multigrid,
}

impl Preconditioner {
    /// The multigrid where `multigrid`, else Jacobi: the on/off switches of the case file
    /// and the command line.
    pub fn multigrid_if(multigrid: bool) -> Self {
        if multigrid {
            Self::Multigrid
        } else {
            Self::Jacobi
        }
    }
}

/// What a solve did.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SolveStats {
    pub iterations: usize,
    /// ‖r‖ / ‖b‖ at exit.
    pub relative_residual: f64,
    pub converged: bool,
}

/// Work buffers of the conjugate gradient, kept between solves to avoid reallocation.
#[derive(Clone, Debug, Default)]
pub struct Pcg {
    r: Vec<f64>,
    z: Vec<f64>,
    p: Vec<f64>,
    q: Vec<f64>,
    inv_diag: Vec<f64>,
    multigrid: Multigrid,
    /// The near-nullspace a multigrid keeps, `mode_count` values a row ([`Pcg::set_modes`]).
    modes: Vec<f64>,
    mode_count: usize,
}

impl Pcg {
    /// Gives the multigrid preconditioner near-nullspace vectors of the next solves'
    /// matrices: `fill` writes them, row-major, and returns how many a row there are (0: the
    /// constants of each component), as [`rigid_motions`] does.
    pub fn set_modes(&mut self, fill: impl FnOnce(&mut Vec<f64>) -> usize) {
        self.modes.clear();
        self.mode_count = fill(&mut self.modes);
    }

    /// Solves A x = b for SPD `a`, starting from the given `x` (a warm start).
    pub fn solve(
        &mut self,
        a: &impl SpdMatrix,
        b: &[f64],
        x: &mut [f64],
        s: SolverSettings,
    ) -> SolveStats {
        let n = a.rows();
        let bnorm = dot(b, b).sqrt();
        if n == 0 || bnorm == 0.0 {
            x.iter_mut().for_each(|v| *v = 0.0);
            return SolveStats {
                iterations: 0,
                relative_residual: 0.0,
                converged: true,
            };
        }
        let multigrid = s.preconditioner == Preconditioner::Multigrid;
        if multigrid {
            let matrix = Sparse::build_unique(n, n, |i, c, v| a.entries(i, c, v));
            self.multigrid
                .setup(matrix, a.block(), &self.modes, self.mode_count);
        } else {
            a.diagonal(&mut self.inv_diag);
            self.inv_diag
                .iter_mut()
                .for_each(|d| *d = if *d > 0.0 { 1.0 / *d } else { 1.0 });
        }
        for v in [&mut self.r, &mut self.z, &mut self.p, &mut self.q] {
            v.resize(n, 0.0);
        }
        a.mul(x, &mut self.q);
        let min = min_chunks(n).saturating_mul(CHUNK);
        self.r
            .par_iter_mut()
            .zip(b)
            .zip(&self.q)
            .with_min_len(min)
            .for_each(|((r, b), q)| *r = b - q);
        let precondition = |z: &mut [f64], r: &[f64], d: &[f64]| {
            z.par_iter_mut()
                .zip(r)
                .zip(d)
                .with_min_len(min)
                .for_each(|((z, r), d)| *z = r * d);
        };
        if multigrid {
            self.multigrid.apply(&self.r, &mut self.z);
        } else {
            precondition(&mut self.z, &self.r, &self.inv_diag);
        }
        self.p.copy_from_slice(&self.z);
        let mut rz = dot(&self.r, &self.z);
        let mut rel = dot(&self.r, &self.r).sqrt() / bnorm;
        let mut it = 0;
        while rel > s.relative_tolerance && it < s.max_iterations {
            a.mul(&self.p, &mut self.q);
            let pq = dot(&self.p, &self.q);
            if pq <= 0.0 {
                break;
            }
            let (rz_new, rr) = if multigrid {
                let rr = self.advance(x, rz / pq);
                self.multigrid.apply(&self.r, &mut self.z);
                (dot(&self.r, &self.z), rr)
            } else {
                self.update(x, rz / pq)
            };
            let beta = rz_new / rz;
            rz = rz_new;
            self.p
                .par_iter_mut()
                .zip(&self.z)
                .with_min_len(min)
                .for_each(|(p, z)| *p = z + beta * *p);
            rel = rr.sqrt() / bnorm;
            it += 1;
        }
        SolveStats {
            iterations: it,
            relative_residual: rel,
            converged: rel <= s.relative_tolerance,
        }
    }

    /// x += α p, r −= α q; returns r · r, summed as `dot` sums.
    fn advance(&mut self, x: &mut [f64], alpha: f64) -> f64 {
        let partial: Vec<f64> = x
            .par_chunks_mut(CHUNK)
            .zip(self.r.par_chunks_mut(CHUNK))
            .zip(self.p.par_chunks(CHUNK))
            .zip(self.q.par_chunks(CHUNK))
            .with_min_len(min_chunks(self.q.len()))
            .map(|(((x, r), p), q)| {
                let mut rr = 0.0;
                for k in 0..x.len() {
                    x[k] += alpha * p[k];
                    r[k] -= alpha * q[k];
                    rr += r[k] * r[k];
                }
                rr
            })
            .collect();
        partial.iter().sum()
    }

    /// One pass of the CG update: x += α p, r −= α q, z = M⁻¹ r; returns r · z and r · r,
    /// each summed as `dot` sums (fixed chunks, in order), so the result does not depend on
    /// the thread count.
    fn update(&mut self, x: &mut [f64], alpha: f64) -> (f64, f64) {
        let partial: Vec<(f64, f64)> = x
            .par_chunks_mut(CHUNK)
            .zip(self.r.par_chunks_mut(CHUNK))
            .zip(self.z.par_chunks_mut(CHUNK))
            .zip(self.p.par_chunks(CHUNK))
            .zip(self.q.par_chunks(CHUNK))
            .zip(self.inv_diag.par_chunks(CHUNK))
            .with_min_len(min_chunks(self.q.len()))
            .map(|(((((x, r), z), p), q), d)| {
                let (mut rz, mut rr) = (0.0, 0.0);
                for k in 0..x.len() {
                    x[k] += alpha * p[k];
                    r[k] -= alpha * q[k];
                    z[k] = r[k] * d[k];
                    rz += r[k] * z[k];
                    rr += r[k] * r[k];
                }
                (rz, rr)
            })
            .collect();
        (
            partial.iter().map(|p| p.0).sum(),
            partial.iter().map(|p| p.1).sum(),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dot_is_independent_of_thread_count() {
        let a: Vec<f64> = (0..100_000).map(|i| (i as f64).sin()).collect();
        let one = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap();
        let serial = one.install(|| dot(&a, &a));
        assert_eq!(serial.to_bits(), dot(&a, &a).to_bits());
    }

    /// In 3D the six rigid motions move every pair of points without stretching it:
    /// (u_i − u_j) · (x_i − x_j) = 0, and they are independent.
    #[test]
    fn rigid_motions_in_3d_stretch_no_pair() {
        let points: Vec<Vect<3>> = (0..20)
            .map(|k| {
                let t = k as f64;
                Vect::<3>::new(t.sin(), (1.3 * t).cos(), 0.1 * t)
            })
            .collect();
        let mut modes = Vec::new();
        assert_eq!(rigid_motions(&points, &mut modes), 6);
        let u = |i: usize, c: usize| Vect::<3>::from_fn(|a, _| modes[(3 * i + a) * 6 + c]);
        for c in 0..6 {
            for i in 0..points.len() {
                for j in 0..i {
                    let s = (u(i, c) - u(j, c)).dot(&(points[i] - points[j]));
                    assert!(s.abs() < 1e-12, "motion {c}, pair ({i}, {j}): {s}");
                }
            }
        }
        let b = nalgebra::DMatrix::from_fn(3 * points.len(), 6, |r, c| modes[r * 6 + c]);
        assert_eq!(b.rank(1e-9), 6);
    }
}

//! Sparse symmetric positive-definite solves: a CSR matrix assembled row-parallel and a
//! Jacobi-preconditioned conjugate gradient (Hestenes & Stiefel 1952; Saad 2003, Alg. 9.1).
//!
//! Written by hand because no Rust crate offers a parallel sparse matrix–vector product with
//! CG (see shared/design/dependencies.md). Reductions sum fixed-size chunks in a fixed order,
//! so the result does not depend on the thread count.

use rayon::prelude::*;

/// Rows per parallel work item in the vector kernels.
const CHUNK: usize = 2048;

/// The rows `b · CHUNK ..` of a [`Csr`] matrix, in compressed-sparse-row form.
#[derive(Clone, Debug, Default)]
struct Chunk {
    row_start: Vec<u32>,
    col: Vec<u32>,
    val: Vec<f64>,
}

impl Chunk {
    fn clear(&mut self) {
        self.row_start.clear();
        self.row_start.push(0);
        self.col.clear();
        self.val.clear();
    }

    fn entries(&self, k: usize) -> impl Iterator<Item = (usize, f64)> + '_ {
        let (a, e) = (self.row_start[k] as usize, self.row_start[k + 1] as usize);
        self.col[a..e]
            .iter()
            .zip(&self.val[a..e])
            .map(|(c, v)| (*c as usize, *v))
    }
}

/// A square sparse matrix in compressed-sparse-row form, stored as blocks of `CHUNK` rows:
/// each block is assembled and multiplied by one parallel work item, and its buffers are
/// kept between steps, so assembly neither allocates nor copies once they have grown.
#[derive(Clone, Debug, Default)]
pub struct Csr {
    chunks: Vec<Chunk>,
    rows: usize,
}

impl Csr {
    pub fn rows(&self) -> usize {
        self.rows
    }

    pub fn nnz(&self) -> usize {
        self.chunks.iter().map(|c| c.val.len()).sum()
    }

    /// Assembles the matrix from per-row closures run in parallel: `row(i, cols, vals)` pushes
    /// the entries of row `i`.
    pub fn assemble<F>(&mut self, rows: usize, row: F)
    where
        F: Fn(usize, &mut Vec<u32>, &mut Vec<f64>) + Sync,
    {
        self.prepare(rows);
        self.chunks.par_iter_mut().enumerate().for_each(|(b, c)| {
            for i in b * CHUNK..((b + 1) * CHUNK).min(rows) {
                row(i, &mut c.col, &mut c.val);
                c.row_start.push(c.col.len() as u32);
            }
        });
    }

    /// Assembles a matrix of `items · block` rows from per-item closures run in parallel:
    /// `item(k, cols, vals)` pushes the entries of row `k · block + a` into `cols[a]` and
    /// `vals[a]`. One call per particle fills all its components' rows from one neighbour
    /// loop. An item whose rows straddle two blocks of `CHUNK` rows is computed by both, each
    /// keeping its own rows, so the blocks stay those of [`dot`].
    pub fn assemble_blocks<F>(&mut self, items: usize, block: usize, item: F)
    where
        F: Fn(usize, &mut [Vec<u32>], &mut [Vec<f64>]) + Sync,
    {
        let rows = items * block;
        self.prepare(rows);
        self.chunks.par_iter_mut().enumerate().for_each(|(b, c)| {
            let (lo, hi) = (b * CHUNK, ((b + 1) * CHUNK).min(rows));
            let mut row_cols = vec![Vec::new(); block];
            let mut row_vals = vec![Vec::new(); block];
            for k in lo / block..hi.div_ceil(block) {
                row_cols.iter_mut().for_each(Vec::clear);
                row_vals.iter_mut().for_each(Vec::clear);
                item(k, &mut row_cols, &mut row_vals);
                for (a, (cols, vals)) in row_cols.iter().zip(&row_vals).enumerate() {
                    debug_assert_eq!(cols.len(), vals.len());
                    if (lo..hi).contains(&(k * block + a)) {
                        c.col.extend_from_slice(cols);
                        c.val.extend_from_slice(vals);
                        c.row_start.push(c.col.len() as u32);
                    }
                }
            }
        });
    }

    /// Empties the matrix for `rows` rows, keeping the blocks' buffers.
    fn prepare(&mut self, rows: usize) {
        self.rows = rows;
        self.chunks
            .resize_with(rows.div_ceil(CHUNK), Chunk::default);
        self.chunks.iter_mut().for_each(Chunk::clear);
    }

    /// y = A x, row-parallel.
    pub fn mul(&self, x: &[f64], y: &mut [f64]) {
        self.mul_dot(x, y);
    }

    /// y = A x, and returns x · y summed as `dot` sums (the same chunks in the same order),
    /// in one pass.
    fn mul_dot(&self, x: &[f64], y: &mut [f64]) -> f64 {
        let partial: Vec<f64> = y
            .par_chunks_mut(CHUNK)
            .zip(&self.chunks)
            .enumerate()
            .map(|(b, (ys, c))| {
                let mut xy = 0.0;
                for (k, yi) in ys.iter_mut().enumerate() {
                    let s = c.entries(k).fold(0.0, |s, (j, v)| s + v * x[j]);
                    *yi = s;
                    xy += x[b * CHUNK + k] * s;
                }
                xy
            })
            .collect();
        partial.iter().sum()
    }

    /// The diagonal entries (zero where a row stores none).
    pub fn diagonal(&self, out: &mut Vec<f64>) {
        out.clear();
        for (b, c) in self.chunks.iter().enumerate() {
            out.extend((0..c.row_start.len() - 1).map(|k| {
                c.entries(k)
                    .find(|&(j, _)| j == b * CHUNK + k)
                    .map_or(0.0, |(_, v)| v)
            }));
        }
    }
}

/// Deterministic parallel dot product.
pub fn dot(a: &[f64], b: &[f64]) -> f64 {
    let partial: Vec<f64> = a
        .par_chunks(CHUNK)
        .zip(b.par_chunks(CHUNK))
        .map(|(x, y)| x.iter().zip(y).map(|(p, q)| p * q).sum::<f64>())
        .collect();
    partial.iter().sum()
}

/// Settings of an iterative solve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolverSettings {
    /// Stop when ‖r‖ ≤ tolerance · ‖b‖.
    pub relative_tolerance: f64,
    pub max_iterations: usize,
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
}

impl Pcg {
    /// Solves A x = b for SPD `a`, starting from the given `x` (a warm start).
    pub fn solve(&mut self, a: &Csr, b: &[f64], x: &mut [f64], s: SolverSettings) -> SolveStats {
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
        a.diagonal(&mut self.inv_diag);
        self.inv_diag
            .iter_mut()
            .for_each(|d| *d = if *d > 0.0 { 1.0 / *d } else { 1.0 });
        for v in [&mut self.r, &mut self.z, &mut self.p, &mut self.q] {
            v.resize(n, 0.0);
        }
        a.mul(x, &mut self.q);
        self.r
            .par_iter_mut()
            .zip(b)
            .zip(&self.q)
            .for_each(|((r, b), q)| *r = b - q);
        let precondition = |z: &mut [f64], r: &[f64], d: &[f64]| {
            z.par_iter_mut()
                .zip(r)
                .zip(d)
                .for_each(|((z, r), d)| *z = r * d);
        };
        precondition(&mut self.z, &self.r, &self.inv_diag);
        self.p.copy_from_slice(&self.z);
        let mut rz = dot(&self.r, &self.z);
        let mut rel = dot(&self.r, &self.r).sqrt() / bnorm;
        let mut it = 0;
        while rel > s.relative_tolerance && it < s.max_iterations {
            let pq = a.mul_dot(&self.p, &mut self.q);
            if pq <= 0.0 {
                break;
            }
            let (rz_new, rr) = self.update(x, rz / pq);
            let beta = rz_new / rz;
            rz = rz_new;
            self.p
                .par_iter_mut()
                .zip(&self.z)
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

    /// 1D Dirichlet Laplacian (tridiagonal 2, −1), exact solution known for b = 1.
    #[test]
    fn pcg_solves_1d_poisson() {
        let n = 5000;
        let mut a = Csr::default();
        a.assemble(n, |i, c, v| {
            if i > 0 {
                c.push(i as u32 - 1);
                v.push(-1.0);
            }
            c.push(i as u32);
            v.push(2.0);
            if i + 1 < n {
                c.push(i as u32 + 1);
                v.push(-1.0);
            }
        });
        assert_eq!(a.nnz(), 3 * n - 2);
        let b = vec![1.0; n];
        let mut x = vec![0.0; n];
        let s = SolverSettings {
            relative_tolerance: 1e-10,
            max_iterations: 10 * n,
        };
        let stats = Pcg::default().solve(&a, &b, &mut x, s);
        assert!(stats.converged);
        // x_i = (i+1)(n-i)/2 for the discrete problem.
        for (i, xi) in x.iter().enumerate().step_by(97) {
            let exact = (i as f64 + 1.0) * (n - i) as f64 / 2.0;
            assert!((xi - exact).abs() < 1e-6 * exact, "{i}: {xi} vs {exact}");
        }
    }

    /// Block assembly (three rows an item, items straddling the CHUNK-row blocks) gives the
    /// matrix that row assembly gives.
    #[test]
    fn block_assembly_matches_row_assembly() {
        let (items, block) = (3000, 3);
        let n = items * block;
        let entry = |i: usize, j: usize| 1.0 + ((i * 7 + j * 3) % 11) as f64;
        let neighbours = |i: usize| [i.saturating_sub(4), i, (i + 5).min(n - 1)];
        let mut rows = Csr::default();
        rows.assemble(n, |i, c, v| {
            for j in neighbours(i) {
                c.push(j as u32);
                v.push(entry(i, j));
            }
        });
        let mut blocks = Csr::default();
        blocks.assemble_blocks(items, block, |k, c, v| {
            for a in 0..block {
                let i = k * block + a;
                for j in neighbours(i) {
                    c[a].push(j as u32);
                    v[a].push(entry(i, j));
                }
            }
        });
        assert_eq!(blocks.rows(), n);
        assert_eq!(blocks.nnz(), rows.nnz());
        let x: Vec<f64> = (0..n).map(|i| (i as f64).cos()).collect();
        let (mut y1, mut y2) = (vec![0.0; n], vec![0.0; n]);
        rows.mul(&x, &mut y1);
        blocks.mul(&x, &mut y2);
        assert_eq!(y1, y2);
        let (mut d1, mut d2) = (Vec::new(), Vec::new());
        rows.diagonal(&mut d1);
        blocks.diagonal(&mut d2);
        assert_eq!(d1, d2);
        assert_eq!(d1[7], entry(7, 7));
    }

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
}

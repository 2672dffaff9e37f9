//! Sparse symmetric positive-definite solves: a CSR matrix assembled row-parallel and a
//! Jacobi-preconditioned conjugate gradient (Hestenes & Stiefel 1952; Saad 2003, Alg. 9.1).
//!
//! Written by hand because no Rust crate offers a parallel sparse matrix–vector product with
//! CG (see shared/design/dependencies.md). Reductions sum fixed-size chunks in a fixed order,
//! so the result does not depend on the thread count.

use rayon::prelude::*;

/// Rows per parallel work item in the vector kernels.
const CHUNK: usize = 2048;

/// A square sparse matrix in compressed-sparse-row form. Buffers are kept between steps.
#[derive(Clone, Debug, Default)]
pub struct Csr {
    pub row_start: Vec<u32>,
    pub col: Vec<u32>,
    pub val: Vec<f64>,
}

impl Csr {
    pub fn rows(&self) -> usize {
        self.row_start.len().saturating_sub(1)
    }

    pub fn nnz(&self) -> usize {
        self.val.len()
    }

    /// Assembles the matrix from per-row closures run in parallel: `row(i, cols, vals)` pushes
    /// the entries of row `i`.
    pub fn assemble<F>(&mut self, rows: usize, row: F)
    where
        F: Fn(usize, &mut Vec<u32>, &mut Vec<f64>) + Sync,
    {
        let blocks: Vec<(Vec<u32>, Vec<u32>, Vec<f64>)> = (0..rows.div_ceil(CHUNK))
            .into_par_iter()
            .map(|b| {
                let (lo, hi) = (b * CHUNK, ((b + 1) * CHUNK).min(rows));
                let mut counts = Vec::with_capacity(hi - lo);
                let mut cols = Vec::new();
                let mut vals = Vec::new();
                for i in lo..hi {
                    let before = cols.len();
                    row(i, &mut cols, &mut vals);
                    counts.push((cols.len() - before) as u32);
                }
                (counts, cols, vals)
            })
            .collect();
        self.row_start.clear();
        self.row_start.push(0);
        self.col.clear();
        self.val.clear();
        for (counts, cols, vals) in blocks {
            for c in counts {
                let last = *self.row_start.last().unwrap();
                self.row_start.push(last + c);
            }
            self.col.extend_from_slice(&cols);
            self.val.extend_from_slice(&vals);
        }
    }

    /// y = A x, row-parallel.
    pub fn mul(&self, x: &[f64], y: &mut [f64]) {
        y.par_chunks_mut(CHUNK).enumerate().for_each(|(b, ys)| {
            for (k, yi) in ys.iter_mut().enumerate() {
                let i = b * CHUNK + k;
                let (a, e) = (self.row_start[i] as usize, self.row_start[i + 1] as usize);
                let mut s = 0.0;
                for (c, v) in self.col[a..e].iter().zip(&self.val[a..e]) {
                    s += v * x[*c as usize];
                }
                *yi = s;
            }
        });
    }

    /// The diagonal entries (zero where a row stores none).
    pub fn diagonal(&self, out: &mut Vec<f64>) {
        out.clear();
        out.extend((0..self.rows()).map(|i| {
            let (a, e) = (self.row_start[i] as usize, self.row_start[i + 1] as usize);
            (a..e)
                .find(|&k| self.col[k] as usize == i)
                .map_or(0.0, |k| self.val[k])
        }));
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
            a.mul(&self.p, &mut self.q);
            let pq = dot(&self.p, &self.q);
            if pq <= 0.0 {
                break;
            }
            let alpha = rz / pq;
            x.par_iter_mut()
                .zip(&self.p)
                .for_each(|(x, p)| *x += alpha * p);
            self.r
                .par_iter_mut()
                .zip(&self.q)
                .for_each(|(r, q)| *r -= alpha * q);
            precondition(&mut self.z, &self.r, &self.inv_diag);
            let rz_new = dot(&self.r, &self.z);
            let beta = rz_new / rz;
            rz = rz_new;
            self.p
                .par_iter_mut()
                .zip(&self.z)
                .for_each(|(p, z)| *p = z + beta * *p);
            rel = dot(&self.r, &self.r).sqrt() / bnorm;
            it += 1;
        }
        SolveStats {
            iterations: it,
            relative_residual: rel,
            converged: rel <= s.relative_tolerance,
        }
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

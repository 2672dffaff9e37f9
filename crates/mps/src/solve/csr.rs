//! A sparse matrix in compressed-sparse-row form, assembled and multiplied block-parallel.

use super::SpdMatrix;
use rayon::prelude::*;

/// Rows per storage block of a [`Csr`] matrix, which is the work item of its assembly and
/// its product. Small enough that two threads share a matrix of about a thousand rows evenly
/// (the 10 mm dam break's 1,400 rows make 11 blocks, not 3); the products' sums are row by
/// row, so this size leaves every bit unchanged.
pub(super) const BLOCK: usize = 128;

/// Rows a product sums at once ([`Chunk::rows_times`]).
const ROWS_AT_ONCE: usize = 4;

/// The rows `b · BLOCK ..` of a [`Csr`] matrix in compressed-sparse-row form (of a
/// [`super::BlockCsr`], its block rows, a column and D × D values a block).
#[derive(Clone, Debug, Default)]
pub(super) struct Chunk {
    /// `row_start[k]..row_start[k + 1]` indexes `col` for row `k`.
    pub(super) row_start: Vec<u32>,
    pub(super) col: Vec<u32>,
    pub(super) val: Vec<f64>,
}

impl Chunk {
    pub(super) fn clear(&mut self) {
        self.row_start.clear();
        self.row_start.push(0);
        self.col.clear();
        self.val.clear();
    }

    /// The columns and values of the chunk's row `k`.
    pub(super) fn row(&self, k: usize) -> (&[u32], &[f64]) {
        let (a, e) = (self.row_start[k] as usize, self.row_start[k + 1] as usize);
        (&self.col[a..e], &self.val[a..e])
    }

    /// Rows `k .. k + ROWS_AT_ONCE` times `x`, their sums interleaved so that the CPU
    /// overlaps their dependent additions; each row is still summed in its own entry order,
    /// so every bit is the one row-by-row summation gives.
    fn rows_times(&self, k: usize, x: &[f64]) -> [f64; ROWS_AT_ONCE] {
        let rows: [(&[u32], &[f64]); ROWS_AT_ONCE] = std::array::from_fn(|t| self.row(k + t));
        let common = rows.iter().map(|(c, _)| c.len()).min().unwrap_or(0);
        let head: [(&[u32], &[f64]); ROWS_AT_ONCE] =
            std::array::from_fn(|t| (&rows[t].0[..common], &rows[t].1[..common]));
        let mut s = [0.0; ROWS_AT_ONCE];
        for e in 0..common {
            for (st, (c, v)) in s.iter_mut().zip(&head) {
                *st += v[e] * x[c[e] as usize];
            }
        }
        for (st, (c, v)) in s.iter_mut().zip(&rows) {
            for (j, v) in c[common..].iter().zip(&v[common..]) {
                *st += v * x[*j as usize];
            }
        }
        s
    }

    fn entries(&self, k: usize) -> impl Iterator<Item = (usize, f64)> + '_ {
        let (c, v) = self.row(k);
        c.iter().zip(v).map(|(c, v)| (*c as usize, *v))
    }
}

/// A square sparse matrix in compressed-sparse-row form, stored as blocks of `BLOCK` rows:
/// each block is assembled and multiplied by one parallel work item, and its buffers are
/// kept between steps, so assembly neither allocates nor copies once they have grown.
#[derive(Clone, Debug, Default)]
pub struct Csr {
    chunks: Vec<Chunk>,
    rows: usize,
}

impl Csr {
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
            for i in b * BLOCK..((b + 1) * BLOCK).min(rows) {
                row(i, &mut c.col, &mut c.val);
                c.row_start.push(c.col.len() as u32);
            }
        });
    }

    /// Empties the matrix for `rows` rows, keeping the blocks' buffers.
    fn prepare(&mut self, rows: usize) {
        self.rows = rows;
        self.chunks
            .resize_with(rows.div_ceil(BLOCK), Chunk::default);
        self.chunks.iter_mut().for_each(Chunk::clear);
    }
}

impl SpdMatrix for Csr {
    fn rows(&self) -> usize {
        self.rows
    }

    /// y = A x, row-parallel, one work item a block.
    fn mul(&self, x: &[f64], y: &mut [f64]) {
        y.par_chunks_mut(BLOCK)
            .zip(&self.chunks)
            .for_each(|(ys, c)| {
                let done = ys.len() - ys.len() % ROWS_AT_ONCE;
                for (g, yg) in ys[..done].chunks_exact_mut(ROWS_AT_ONCE).enumerate() {
                    yg.copy_from_slice(&c.rows_times(g * ROWS_AT_ONCE, x));
                }
                for (k, yi) in ys.iter_mut().enumerate().skip(done) {
                    *yi = c.entries(k).fold(0.0, |s, (j, v)| s + v * x[j]);
                }
            });
    }

    fn entries(&self, i: usize, cols: &mut Vec<u32>, vals: &mut Vec<f64>) {
        let (c, v) = self.chunks[i / BLOCK].row(i % BLOCK);
        cols.extend_from_slice(c);
        vals.extend_from_slice(v);
    }

    /// The diagonal entries (zero where a row stores none).
    fn diagonal(&self, out: &mut Vec<f64>) {
        out.clear();
        for (b, c) in self.chunks.iter().enumerate() {
            out.extend((0..c.row_start.len() - 1).map(|k| {
                c.entries(k)
                    .find(|&(j, _)| j == b * BLOCK + k)
                    .map_or(0.0, |(_, v)| v)
            }));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::{Pcg, SolverSettings};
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
            preconditioner: crate::solve::Preconditioner::Jacobi,
        };
        let stats = Pcg::default().solve(&a, &b, &mut x, s);
        assert!(stats.converged);
        // x_i = (i+1)(n-i)/2 for the discrete problem.
        for (i, xi) in x.iter().enumerate().step_by(97) {
            let exact = (i as f64 + 1.0) * (n - i) as f64 / 2.0;
            assert!((xi - exact).abs() < 1e-6 * exact, "{i}: {xi} vs {exact}");
        }
    }

    /// The product sums rows four at a time; every row must keep the bits of its own
    /// entry-order sum, whatever the rows' lengths (empty ones, and a last group of fewer).
    #[test]
    fn product_is_bit_for_bit_the_row_by_row_sum() {
        let n = 2 * BLOCK + 7;
        let value = |i: usize, j: usize| ((i * 31 + j * 17) % 23) as f64 / 7.0 - 1.3;
        let width = |i: usize| (i * 5) % 11;
        let mut a = Csr::default();
        a.assemble(n, |i, c, v| {
            for t in 0..width(i) {
                let j = (i + t * 37) % n;
                c.push(j as u32);
                v.push(value(i, j));
            }
        });
        let x: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
        let mut y = vec![f64::NAN; n];
        a.mul(&x, &mut y);
        for (i, yi) in y.iter().enumerate() {
            let expected = (0..width(i))
                .map(|t| (i + t * 37) % n)
                .fold(0.0, |s, j| s + value(i, j) * x[j]);
            assert_eq!(yi.to_bits(), expected.to_bits(), "row {i}");
        }
    }
}

//! A plain compressed-sparse-row matrix for the multigrid hierarchy ([`super::amg`]): rows
//! built in parallel, its product, its transpose and the sparse product of two of them.
//!
//! Rows are stored in parts of `ROWS_PER_PART`, each a [`Chunk`] of the engine's CSR, built
//! by one work item and kept as it was built (no copy into one array). Every row is computed
//! on its own, its columns in the order they first appear and its sums in a fixed order, so
//! each result is the same on any thread count.

use super::csr::Chunk;
use super::min_len;
use rayon::prelude::*;

/// Rows per part: the work item of the builds and the products.
const ROWS_PER_PART: usize = 256;

/// A sparse matrix of `rows` × `cols` in compressed-sparse-row form.
#[derive(Clone, Debug, Default)]
pub(super) struct Sparse {
    /// Rows `b · ROWS_PER_PART ..` in part `b`.
    parts: Vec<Chunk>,
    /// The number of entries in the parts before each part.
    base: Vec<usize>,
    rows: usize,
    pub(super) cols: usize,
}

/// Gustavson's dense accumulator for one row at a time: sums the entries by column, each
/// column's terms in the order they were added, without sorting them (nothing needs sorted
/// columns).
pub(super) struct RowSum {
    /// The row being summed; the last row that touched each column, and the sum there.
    current: u32,
    row: Vec<u32>,
    sum: Vec<f64>,
    touched: Vec<u32>,
}

impl RowSum {
    fn new(cols: usize) -> Self {
        Self {
            current: 0,
            row: vec![u32::MAX; cols],
            sum: vec![0.0; cols],
            touched: Vec::new(),
        }
    }

    /// Adds `v` to column `c` of the current row.
    #[inline]
    pub(super) fn add(&mut self, c: u32, v: f64) {
        let k = c as usize;
        if self.row[k] == self.current {
            self.sum[k] += v;
        } else {
            self.row[k] = self.current;
            self.sum[k] = v;
            self.touched.push(c);
        }
    }

    /// Appends the row's sums, in the order their columns first appear.
    fn flush(&mut self, col: &mut Vec<u32>, val: &mut Vec<f64>) {
        col.extend_from_slice(&self.touched);
        val.extend(self.touched.iter().map(|&c| self.sum[c as usize]));
        self.touched.clear();
    }
}

impl Sparse {
    pub(super) fn rows(&self) -> usize {
        self.rows
    }

    pub(super) fn nnz(&self) -> usize {
        self.parts
            .last()
            .map_or(0, |p| self.base[self.parts.len() - 1] + p.val.len())
    }

    pub(super) fn row(&self, i: usize) -> (&[u32], &[f64]) {
        let (_, c, v) = self.row_at(i);
        (c, v)
    }

    /// Row `i` with the number of entries stored before it.
    pub(super) fn row_at(&self, i: usize) -> (usize, &[u32], &[f64]) {
        let (b, k) = (i / ROWS_PER_PART, i % ROWS_PER_PART);
        let p = &self.parts[b];
        let (c, v) = p.row(k);
        (self.base[b] + p.row_start[k] as usize, c, v)
    }

    /// Builds `rows` rows in parallel: `row(i, sum)` adds row i's entries to `sum`, in any
    /// order; repeated columns are summed in the order they were added, and kept where they
    /// first appear.
    pub(super) fn build<F>(rows: usize, cols: usize, row: F) -> Self
    where
        F: Fn(usize, &mut RowSum) + Sync,
    {
        Self::assemble(
            rows,
            cols,
            || RowSum::new(cols),
            |sum, i, col, val| {
                sum.current = i as u32;
                row(i, sum);
                sum.flush(col, val);
            },
        )
    }

    /// Builds rows that push each column once, straight into the storage:
    /// `row(i, cols, vals)`.
    pub(super) fn build_unique<F>(rows: usize, cols: usize, row: F) -> Self
    where
        F: Fn(usize, &mut Vec<u32>, &mut Vec<f64>) + Sync,
    {
        Self::assemble(rows, cols, || (), |_, i, col, val| row(i, col, val))
    }

    fn assemble<S, I, F>(rows: usize, cols: usize, init: I, row: F) -> Self
    where
        I: Fn() -> S + Sync + Send,
        F: Fn(&mut S, usize, &mut Vec<u32>, &mut Vec<f64>) + Sync,
    {
        // A row costs a microsecond or more here, so even small builds share out their parts.
        let parts: Vec<Chunk> = (0..rows.div_ceil(ROWS_PER_PART))
            .into_par_iter()
            .map_init(init, |scratch, b| {
                let mut part = Chunk::default();
                part.clear();
                for i in b * ROWS_PER_PART..((b + 1) * ROWS_PER_PART).min(rows) {
                    row(scratch, i, &mut part.col, &mut part.val);
                    part.row_start.push(part.col.len() as u32);
                }
                part
            })
            .collect();
        let base = parts
            .iter()
            .scan(0, |before, p| {
                let at = *before;
                *before += p.val.len();
                Some(at)
            })
            .collect();
        Sparse {
            parts,
            base,
            rows,
            cols,
        }
    }

    /// `out[i] = f(i, (A x)_i)` for each row, row-parallel. The products are parallel once
    /// the matrix holds [`super::SERIAL_BELOW`] entries, which is where they cost more than
    /// waking a thread.
    fn rows_map(&self, x: &[f64], out: &mut [f64], f: impl Fn(usize, f64) -> f64 + Sync) {
        let min = min_len(self.nnz(), 1);
        out.par_chunks_mut(ROWS_PER_PART)
            .zip(&self.parts)
            .enumerate()
            .with_min_len(min)
            .for_each(|(b, (ys, p))| {
                for (k, yi) in ys.iter_mut().enumerate() {
                    let (c, v) = p.row(k);
                    let ax = c
                        .iter()
                        .zip(v)
                        .fold(0.0, |s, (j, w)| s + w * x[*j as usize]);
                    *yi = f(b * ROWS_PER_PART + k, ax);
                }
            });
    }

    /// y = A x.
    pub(super) fn mul(&self, x: &[f64], y: &mut [f64]) {
        self.rows_map(x, y, |_, ax| ax);
    }

    /// y = b − A x.
    pub(super) fn residual(&self, b: &[f64], x: &[f64], y: &mut [f64]) {
        self.rows_map(x, y, |i, ax| b[i] - ax);
    }

    /// One damped Jacobi sweep into `y`: y = x + d ∘ (b − A x).
    pub(super) fn sweep(&self, d: &[f64], b: &[f64], x: &[f64], y: &mut [f64]) {
        self.rows_map(x, y, |i, ax| x[i] + d[i] * (b[i] - ax));
    }

    /// y = z + A x.
    pub(super) fn mul_add(&self, x: &[f64], z: &[f64], y: &mut [f64]) {
        self.rows_map(x, y, |i, ax| z[i] + ax);
    }

    /// The transpose, each of its rows in increasing column order.
    pub(super) fn transpose(&self) -> Sparse {
        let mut count = vec![0usize; self.cols + 1];
        for p in &self.parts {
            p.col.iter().for_each(|&c| count[c as usize + 1] += 1);
        }
        for k in 0..self.cols {
            count[k + 1] += count[k];
        }
        let start = count.clone();
        let (mut col, mut val) = (vec![0u32; self.nnz()], vec![0.0; self.nnz()]);
        for i in 0..self.rows {
            let (c, v) = self.row(i);
            for (&j, &a) in c.iter().zip(v) {
                let at = &mut count[j as usize];
                col[*at] = i as u32;
                val[*at] = a;
                *at += 1;
            }
        }
        Sparse::build_unique(self.cols, self.rows, |i, c, v| {
            c.extend_from_slice(&col[start[i]..start[i + 1]]);
            v.extend_from_slice(&val[start[i]..start[i + 1]]);
        })
    }

    /// The product A B.
    pub(super) fn product(&self, b: &Sparse) -> Sparse {
        Sparse::build(self.rows(), b.cols, |i, sum| {
            let (c, v) = self.row(i);
            for (&k, &a) in c.iter().zip(v) {
                let (bc, bv) = b.row(k as usize);
                bc.iter().zip(bv).for_each(|(&j, &w)| sum.add(j, a * w));
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dense(m: &Sparse) -> Vec<Vec<f64>> {
        let mut d = vec![vec![0.0; m.cols]; m.rows()];
        for (i, row) in d.iter_mut().enumerate() {
            let (c, v) = m.row(i);
            for (&j, &a) in c.iter().zip(v) {
                row[j as usize] += a;
            }
        }
        d
    }

    fn sample(rows: usize, cols: usize, seed: usize) -> Sparse {
        Sparse::build(rows, cols, |i, sum| {
            for k in 0..4 {
                let j = (i * 7 + k * 13 + seed) % cols;
                sum.add(j as u32, 1.0 + ((i + 3 * k + seed) % 5) as f64);
            }
        })
    }

    #[test]
    fn product_and_transpose_match_dense_arithmetic() {
        let (a, b) = (sample(600, 300, 1), sample(300, 50, 2));
        let (da, db) = (dense(&a), dense(&b));
        let ab = dense(&a.product(&b));
        for (i, row) in ab.iter().enumerate() {
            for (j, v) in row.iter().enumerate() {
                let want: f64 = (0..300).map(|k| da[i][k] * db[k][j]).sum();
                assert!((v - want).abs() < 1e-12, "({i},{j}): {v} vs {want}");
            }
        }
        let t = dense(&a.transpose());
        for (i, row) in da.iter().enumerate() {
            for (j, v) in row.iter().enumerate() {
                assert_eq!(t[j][i], *v);
            }
        }
        let x: Vec<f64> = (0..300).map(|k| (k as f64).cos()).collect();
        let mut y = vec![0.0; 600];
        a.mul(&x, &mut y);
        for (i, yi) in y.iter().enumerate() {
            let want: f64 = (0..300).map(|k| da[i][k] * x[k]).sum();
            assert!((yi - want).abs() < 1e-12);
        }
    }

    #[test]
    fn repeated_columns_are_summed_where_they_first_appear() {
        let m = Sparse::build(2, 4, |i, sum| {
            for (c, v) in [(3, 1.0), (1, 2.0), (3, 4.0), (i as u32, 0.5)] {
                sum.add(c, v);
            }
        });
        assert_eq!(m.row(0), (&[3, 1, 0][..], &[5.0, 2.0, 0.5][..]));
        assert_eq!(m.row(1), (&[3, 1][..], &[5.0, 2.5][..]));
    }
}

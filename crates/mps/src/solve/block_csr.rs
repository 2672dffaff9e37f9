//! A sparse matrix of D × D blocks (block compressed sparse rows): one column index per
//! block, as the stress form of the viscous term couples a particle's D velocity components
//! with each neighbour's.
//!
//! Its product keeps D running sums, one a row of the block row, and adds each row's terms
//! in the order a scalar CSR row of the same entries would (block by block, component by
//! component), so it gives the scalar matrix's product bit for bit, with D independent
//! chains of additions in flight and one index read a block.

use super::SpdMatrix;
use super::csr::{BLOCK, Chunk};
use rayon::prelude::*;

/// A square matrix of `items` × `items` blocks of D × D, stored as chunks of `BLOCK` block
/// rows; each chunk is assembled and multiplied by one parallel work item, and its buffers
/// are kept between steps.
#[derive(Clone, Debug, Default)]
pub struct BlockCsr<const D: usize> {
    chunks: Vec<Chunk>,
    items: usize,
}

impl<const D: usize> BlockCsr<D> {
    /// Assembles the matrix from per-block-row closures run in parallel: `item(k, cols, vals)`
    /// pushes, for each block of block row `k`, its block column to `cols` and its D × D
    /// values, row-major, to `vals`.
    pub fn assemble<F>(&mut self, items: usize, item: F)
    where
        F: Fn(usize, &mut Vec<u32>, &mut Vec<f64>) + Sync,
    {
        self.items = items;
        self.chunks
            .resize_with(items.div_ceil(BLOCK), Chunk::default);
        self.chunks.par_iter_mut().enumerate().for_each(|(b, c)| {
            c.clear();
            for k in b * BLOCK..((b + 1) * BLOCK).min(items) {
                item(k, &mut c.col, &mut c.val);
                debug_assert_eq!(c.col.len() * D * D, c.val.len());
                c.row_start.push(c.col.len() as u32);
            }
        });
    }
}

impl<const D: usize> SpdMatrix for BlockCsr<D> {
    fn rows(&self) -> usize {
        self.items * D
    }

    /// y = A x, one work item a chunk.
    fn mul(&self, x: &[f64], y: &mut [f64]) {
        y.par_chunks_mut(BLOCK * D)
            .zip(&self.chunks)
            .for_each(|(ys, c)| {
                for (k, yk) in ys.chunks_exact_mut(D).enumerate() {
                    let (a0, e) = (c.row_start[k] as usize, c.row_start[k + 1] as usize);
                    let mut s = [0.0; D];
                    for (&j, v) in c.col[a0..e]
                        .iter()
                        .zip(c.val[a0 * D * D..e * D * D].chunks_exact(D * D))
                    {
                        let xj = &x[j as usize * D..(j as usize + 1) * D];
                        for (a, sa) in s.iter_mut().enumerate() {
                            for (b, xb) in xj.iter().enumerate() {
                                *sa += v[a * D + b] * xb;
                            }
                        }
                    }
                    yk.copy_from_slice(&s);
                }
            });
    }

    fn entries(&self, i: usize, cols: &mut Vec<u32>, vals: &mut Vec<f64>) {
        let (item, a) = (i / D, i % D);
        let c = &self.chunks[item / BLOCK];
        let k = item % BLOCK;
        let (a0, e) = (c.row_start[k] as usize, c.row_start[k + 1] as usize);
        for t in a0..e {
            let j = c.col[t] as usize;
            let v = &c.val[t * D * D + a * D..t * D * D + (a + 1) * D];
            cols.extend((0..D).map(|b| (j * D + b) as u32));
            vals.extend_from_slice(v);
        }
    }

    fn block(&self) -> usize {
        D
    }

    /// The diagonal entries, from each block row's diagonal block (zero where it stores none).
    fn diagonal(&self, out: &mut Vec<f64>) {
        out.clear();
        for (b, c) in self.chunks.iter().enumerate() {
            for k in 0..c.row_start.len() - 1 {
                let (a0, e) = (c.row_start[k] as usize, c.row_start[k + 1] as usize);
                let own = (a0..e).find(|&t| c.col[t] as usize == b * BLOCK + k);
                out.extend((0..D).map(|a| own.map_or(0.0, |t| c.val[t * D * D + a * D + a])));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::Csr;
    use super::*;

    /// The block matrix gives the scalar CSR matrix of the same entries, pushed row by row in
    /// the same order, bit for bit: its product and its diagonal (3 × 3 blocks, block rows
    /// straddling the storage chunks, a row with no diagonal block).
    #[test]
    fn block_matrix_matches_its_scalar_rows_bit_for_bit() {
        const D: usize = 3;
        let items = 2 * BLOCK + 7;
        let entry = |i: usize, j: usize| 1.0 + ((i * 7 + j * 3) % 11) as f64 / 3.0;
        let partners = |k: usize| -> Vec<usize> {
            if k == 5 {
                vec![k + 1]
            } else {
                vec![k, k.saturating_sub(4), (k + 5).min(items - 1)]
            }
        };
        let mut blocks = BlockCsr::<D>::default();
        blocks.assemble(items, |k, c, v| {
            for j in partners(k) {
                c.push(j as u32);
                for a in 0..D {
                    for b in 0..D {
                        v.push(entry(k * D + a, j * D + b));
                    }
                }
            }
        });
        let mut rows = Csr::default();
        rows.assemble(items * D, |i, c, v| {
            for j in partners(i / D) {
                for b in 0..D {
                    c.push((j * D + b) as u32);
                    v.push(entry(i, j * D + b));
                }
            }
        });
        assert_eq!(blocks.rows(), rows.rows());
        let x: Vec<f64> = (0..items * D).map(|i| (i as f64).cos()).collect();
        let (mut y1, mut y2) = (vec![0.0; items * D], vec![0.0; items * D]);
        rows.mul(&x, &mut y1);
        blocks.mul(&x, &mut y2);
        let bits = |y: &[f64]| y.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&y1), bits(&y2));
        let (mut d1, mut d2) = (Vec::new(), Vec::new());
        rows.diagonal(&mut d1);
        blocks.diagonal(&mut d2);
        assert_eq!(d1, d2);
        assert_eq!(d2[7], entry(7, 7));
        assert_eq!(d2[5 * D..6 * D], [0.0; D]);
    }
}

//! The Jacobi-preconditioned conjugate gradient (Saad 2003, Alg. 9.1) on a [`team`] of
//! threads: each member owns a contiguous run of the matrix's storage blocks, and an
//! iteration is three phases between barriers (the product and p·q; the updates of x, r
//! and z with r·z and r·r; the new direction), with no fork–join in between.
//!
//! Every dot product is the sum, in part order, of partial sums over fixed parts of [`PART`]
//! rows, so neither the team's size nor its shares change a bit of the result.

use super::team::{self, Shared};
use super::{Pcg, SolveStats, SolverSettings, SpdMatrix};
use std::ops::Range;
use std::sync::Mutex;

/// Rows per partial sum; the matrices' storage blocks hold whole multiples of it.
pub(super) const PART: usize = 128;

impl Pcg {
    /// Solves A x = b, Jacobi-preconditioned, from the given `x`.
    pub(super) fn solve_jacobi(
        &mut self,
        a: &impl SpdMatrix,
        b: &[f64],
        x: &mut [f64],
        s: SolverSettings,
    ) -> SolveStats {
        let n = a.rows();
        if n == 0 {
            return SolveStats {
                converged: true,
                ..Default::default()
            };
        }
        let block_rows = a.block_rows();
        assert_eq!(block_rows % PART, 0, "storage blocks of whole parts");
        a.diagonal(&mut self.inv_diag);
        self.inv_diag
            .iter_mut()
            .for_each(|d| *d = if *d > 0.0 { 1.0 / *d } else { 1.0 });
        for v in [&mut self.r, &mut self.z, &mut self.p, &mut self.q] {
            v.resize(n, 0.0);
        }
        let parts = n.div_ceil(PART);
        self.partial.resize(4 * parts, 0.0);
        let blocks = n.div_ceil(block_rows);
        // The work of the first k blocks, for shares of equal work: a product term an entry,
        // and about as much again a row for the vector updates.
        self.work.clear();
        self.work.push(0);
        for k in 0..blocks {
            let rows = block_rows.min(n - k * block_rows);
            let last = self.work[k];
            self.work.push(last + a.block_entries(k) + rows);
        }
        let work = &self.work[..];
        let d = &self.inv_diag[..];
        let [x, r, z, p, q] = [
            x,
            &mut self.r[..],
            &mut self.z[..],
            &mut self.p[..],
            &mut self.q[..],
        ]
        .map(Shared::new);
        // The partial sums of p·q, r·z, r·r and b·b: one array each, so that no phase writes
        // an array that a member may still be summing from the phase before.
        let mut sums = self.partial.chunks_exact_mut(parts).map(Shared::new);
        let [pq_s, rz_s, rr_s, bb_s] = std::array::from_fn(|_| sums.next().unwrap());
        let stats = Mutex::new(SolveStats::default());
        team::run(blocks, |m| {
            let own = m.share_of_work(work);
            let rows = (own.start * block_rows).min(n)..(own.end * block_rows).min(n);
            // SAFETY (every `unsafe` below): between two barriers each member writes only its
            // own rows and parts, and reads whole vectors only where no member writes them.
            let total = |s: &Shared| -> f64 { unsafe { s.all() }.iter().sum() };
            // r = b − A x, z = M⁻¹ r, p = z; r·z and r·r, then b·b.
            unsafe {
                a.mul_blocks(x.all(), q.rows(rows.clone()), own.clone());
                let [ro, zo, po, qo] = [&r, &z, &p, &q].map(|v| v.rows(rows.clone()));
                by_parts(&rows, n, [&rz_s, &rr_s], |i, k| {
                    ro[k] = b[i] - qo[k];
                    zo[k] = ro[k] * d[i];
                    po[k] = zo[k];
                    [ro[k] * zo[k], ro[k] * ro[k]]
                });
            }
            by_parts(&rows, n, [&bb_s], |i, _| [b[i] * b[i]]);
            m.barrier();
            let bnorm = total(&bb_s).sqrt();
            let (mut rz, mut rel) = (total(&rz_s), total(&rr_s).sqrt() / bnorm);
            if bnorm == 0.0 {
                unsafe { x.rows(rows.clone()) }.fill(0.0);
                rel = 0.0;
            }
            let mut it = 0;
            while rel > s.relative_tolerance && it < s.max_iterations {
                // q = A p, and p·q.
                unsafe {
                    a.mul_blocks(p.all(), q.rows(rows.clone()), own.clone());
                    let (po, qo) = (p.all(), q.rows(rows.clone()));
                    by_parts(&rows, n, [&pq_s], |i, k| [po[i] * qo[k]]);
                }
                m.barrier();
                let pq = total(&pq_s);
                if pq <= 0.0 {
                    break;
                }
                // x += α p, r −= α q, z = M⁻¹ r; r·z and r·r.
                let alpha = rz / pq;
                unsafe {
                    let [xo, ro, zo, po, qo] = [&x, &r, &z, &p, &q].map(|v| v.rows(rows.clone()));
                    by_parts(&rows, n, [&rz_s, &rr_s], |i, k| {
                        xo[k] += alpha * po[k];
                        ro[k] -= alpha * qo[k];
                        zo[k] = ro[k] * d[i];
                        [ro[k] * zo[k], ro[k] * ro[k]]
                    });
                }
                m.barrier();
                let rz_new = total(&rz_s);
                rel = total(&rr_s).sqrt() / bnorm;
                let beta = rz_new / rz;
                rz = rz_new;
                // p = z + β p.
                unsafe {
                    let (po, zo) = (p.rows(rows.clone()), z.rows(rows.clone()));
                    po.iter_mut().zip(zo).for_each(|(p, z)| *p = *z + beta * *p);
                }
                m.barrier();
                it += 1;
            }
            if m.index == 0 {
                *stats.lock().unwrap() = SolveStats {
                    iterations: it,
                    relative_residual: rel,
                    converged: rel <= s.relative_tolerance,
                };
            }
        });
        stats.into_inner().unwrap()
    }
}

/// Runs `f(i, k)` on the member's `rows` part by part (`i` the row, `k` its place in the
/// member's own slices), and stores each part's sums of the K terms `f` returns in `out`.
fn by_parts<const K: usize>(
    rows: &Range<usize>,
    n: usize,
    out: [&Shared; K],
    mut f: impl FnMut(usize, usize) -> [f64; K],
) {
    let parts = rows.start / PART..rows.end.div_ceil(PART);
    // SAFETY: a member's parts are its own (its rows start on a part boundary).
    let mut out = out.map(|o| unsafe { o.rows(parts.clone()) });
    for (j, t) in parts.enumerate() {
        let mut acc = [0.0; K];
        for i in t * PART..((t + 1) * PART).min(n) {
            let terms = f(i, i - rows.start);
            for (a, t) in acc.iter_mut().zip(terms) {
                *a += t;
            }
        }
        for (o, a) in out.iter_mut().zip(acc) {
            o[j] = a;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::{BlockCsr, Csr, Preconditioner};
    use super::*;

    fn settings() -> SolverSettings {
        SolverSettings {
            relative_tolerance: 1e-10,
            max_iterations: 10_000,
            preconditioner: Preconditioner::Jacobi,
        }
    }

    /// A 2D five-point Laplacian with a diagonal shift, on a `side` × `side` grid.
    fn lattice(side: usize) -> Csr {
        let mut a = Csr::default();
        a.assemble(side * side, |i, c, v| {
            let (x, y) = (i % side, i / side);
            c.push(i as u32);
            v.push(4.01);
            for (ok, j) in [
                (x > 0, i.wrapping_sub(1)),
                (x + 1 < side, i + 1),
                (y > 0, i.wrapping_sub(side)),
                (y + 1 < side, i + side),
            ] {
                if ok {
                    c.push(j as u32);
                    v.push(-1.0);
                }
            }
        });
        a
    }

    fn solve_on(threads: usize, a: &impl SpdMatrix, b: &[f64]) -> (SolveStats, Vec<u64>) {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let mut x = vec![0.0; b.len()];
        let stats = pool.install(|| Pcg::default().solve(a, b, &mut x, settings()));
        (stats, x.iter().map(|v| v.to_bits()).collect())
    }

    /// On 1, 2 and 3 threads the solve takes the same iterations to the same bits, and its
    /// solution satisfies A x = b; rows that do not fill the last part or block included.
    #[test]
    fn the_solve_is_the_same_on_any_thread_count() {
        let a = lattice(37);
        let b: Vec<f64> = (0..a.rows()).map(|i| (0.37 * i as f64).sin()).collect();
        let (one, bits) = solve_on(1, &a, &b);
        assert!(one.converged && one.iterations > 20, "{one:?}");
        for threads in [2, 3] {
            let (stats, other) = solve_on(threads, &a, &b);
            assert_eq!(stats, one, "{threads} threads");
            assert!(other == bits, "{threads} threads: other bits");
        }
        let x: Vec<f64> = bits.iter().map(|&v| f64::from_bits(v)).collect();
        let mut ax = vec![0.0; x.len()];
        a.mul(&x, &mut ax);
        let residual = ax.iter().zip(&b).map(|(p, q)| (p - q).powi(2)).sum::<f64>();
        let norm = b.iter().map(|q| q * q).sum::<f64>();
        assert!((residual / norm).sqrt() < 1e-10);
    }

    /// A block matrix solves as its scalar rows do, bit for bit (its storage blocks are D
    /// times longer, so the team's shares differ, and the sums must not).
    #[test]
    fn a_block_matrix_solves_as_its_scalar_rows() {
        const D: usize = 2;
        let side = 23;
        let scalar = lattice(side);
        let mut blocks = BlockCsr::<D>::default();
        // Two uncoupled copies of the lattice, interleaved component by component.
        blocks.assemble(side * side, |k, c, v| {
            let (mut cols, mut vals) = (Vec::new(), Vec::new());
            scalar.entries(k, &mut cols, &mut vals);
            for (j, a) in cols.iter().zip(vals) {
                c.push(*j);
                v.extend([a, 0.0, 0.0, a]);
            }
        });
        let mut rows = Csr::default();
        rows.assemble(side * side * D, |i, c, v| {
            let (mut cols, mut vals) = (Vec::new(), Vec::new());
            scalar.entries(i / D, &mut cols, &mut vals);
            for (j, a) in cols.iter().zip(vals) {
                c.push(*j * D as u32 + (i % D) as u32);
                v.push(a);
            }
        });
        let b: Vec<f64> = (0..rows.rows()).map(|i| (0.11 * i as f64).cos()).collect();
        let (s1, x1) = solve_on(2, &rows, &b);
        let (s2, x2) = solve_on(2, &blocks, &b);
        assert!(s1.converged);
        assert_eq!(s1, s2);
        assert!(x1 == x2);
    }
}

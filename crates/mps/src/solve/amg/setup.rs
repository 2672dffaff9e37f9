//! The set-up of one multigrid level (Vaněk, Mandel & Brezina 1996): strength of
//! connection, aggregation, the smoothed prolongator, and the Jacobi smoother.
//!
//! Spectral radii are bounded by Gershgorin's theorem rather than estimated by power
//! iteration: one pass over the rows, no products, and a bound, so the damping is safe.

use super::super::sparse::Sparse;
use nalgebra::DMatrix;
use rayon::prelude::*;

/// Strength of connection: node j is a strong neighbour of i when the size of their coupling
/// is at least this fraction of i's largest coupling.
const STRENGTH: f64 = 0.25;
/// Nodes per parallel work item.
const NODES_PER_ITEM: usize = 256;

/// ω / a_ii of damped Jacobi on `a`, ω = 4 / (3 ρ) with ρ ≥ ρ(D⁻¹A) the largest
/// Σ_j |a_ij| / a_ii (a diagonal that is not positive counts as 1).
pub(super) fn jacobi(a: &Sparse) -> Vec<f64> {
    let rows: Vec<(f64, f64)> = (0..a.rows())
        .into_par_iter()
        .with_min_len(NODES_PER_ITEM)
        .map(|i| {
            let (c, v) = a.row(i);
            let (mut d, mut sum) = (0.0, 0.0);
            for (&j, &w) in c.iter().zip(v) {
                sum += w.abs();
                if j as usize == i {
                    d = w;
                }
            }
            let d = if d > 0.0 { d } else { 1.0 };
            (d, sum / d)
        })
        .collect();
    let omega = damping(&rows);
    rows.iter().map(|r| omega / r.0).collect()
}

/// ω = 4 / (3 ρ) of damped Jacobi, with ρ the largest Gershgorin ratio of `rows`, each
/// (diagonal, Σ_j |a_ij| / a_ii), at least 1.
fn damping(rows: &[(f64, f64)]) -> f64 {
    4.0 / (3.0 * rows.iter().map(|r| r.1).fold(1.0, f64::max))
}

/// The strong couplings of each node, with their sizes: j ≠ i with |A_ij| ≥ STRENGTH ·
/// max_k |A_ik|, |A_ij| the sum of the magnitudes of the block's entries.
pub(super) fn strength(a: &Sparse, block: usize) -> Sparse {
    let nodes = a.rows() / block;
    // The off-diagonal entries of row i of `m` at least STRENGTH of its largest.
    let keep = |m: &Sparse, i: usize, cols: &mut Vec<u32>, vals: &mut Vec<f64>| {
        let (c, v) = m.row(i);
        let off = || c.iter().zip(v).filter(|e| *e.0 as usize != i);
        let largest = off().map(|e| e.1.abs()).fold(0.0, f64::max);
        for (&j, &w) in off() {
            if w.abs() > 0.0 && w.abs() >= STRENGTH * largest {
                cols.push(j);
                vals.push(w.abs());
            }
        }
    };
    if block == 1 {
        return Sparse::build_unique(nodes, nodes, |i, cols, vals| keep(a, i, cols, vals));
    }
    let sizes = Sparse::build(nodes, nodes, |i, sum| {
        for c in 0..block {
            let (col, val) = a.row(i * block + c);
            for (&j, v) in col.iter().zip(val) {
                if j as usize / block != i {
                    sum.add(j / block as u32, v.abs());
                }
            }
        }
    });
    Sparse::build_unique(nodes, nodes, |i, cols, vals| keep(&sizes, i, cols, vals))
}

const UNSET: u32 = u32::MAX;

/// Vaněk's aggregation of the nodes, from their strong couplings: (the aggregate of each
/// node, the number of aggregates). Serial, so it is the same on any thread count.
pub(super) fn aggregate(strength: &Sparse) -> (Vec<u32>, usize) {
    let nodes = strength.rows();
    let mut agg = vec![UNSET; nodes];
    let mut count = 0u32;
    // 1: whole strong neighbourhoods that are still free become aggregates.
    for i in 0..nodes {
        let near = strength.row(i).0;
        if agg[i] == UNSET && near.iter().all(|&j| agg[j as usize] == UNSET) {
            agg[i] = count;
            near.iter().for_each(|&j| agg[j as usize] = count);
            count += 1;
        }
    }
    // 2: a free node joins the aggregate of its strongest neighbour aggregated in pass 1.
    let first = agg.clone();
    for (i, g) in agg.iter_mut().enumerate() {
        if *g != UNSET {
            continue;
        }
        let (c, v) = strength.row(i);
        let best = c
            .iter()
            .zip(v)
            .filter(|e| first[*e.0 as usize] != UNSET)
            .fold(None, |b: Option<(u32, f64)>, (&j, &w)| match b {
                Some((_, bw)) if bw >= w => b,
                _ => Some((j, w)),
            });
        if let Some((j, _)) = best {
            *g = first[j as usize];
        }
    }
    // 3: what is left forms aggregates with its free strong neighbours.
    for i in 0..nodes {
        if agg[i] == UNSET {
            agg[i] = count;
            for &j in strength.row(i).0 {
                if agg[j as usize] == UNSET {
                    agg[j as usize] = count;
                }
            }
            count += 1;
        }
    }
    (agg, count as usize)
}

/// For each stored entry of `a`, in storage order: whether it couples its node to itself or
/// to a strong neighbour (the filtered matrix keeps those).
pub(super) fn strong_entries(a: &Sparse, block: usize, strength: &Sparse) -> Vec<bool> {
    let nodes = a.rows() / block;
    let parts: Vec<Vec<bool>> = (0..nodes.div_ceil(NODES_PER_ITEM))
        .into_par_iter()
        .map_init(
            || vec![UNSET; nodes],
            |mark, b| {
                let mut flags = Vec::new();
                for i in b * NODES_PER_ITEM..((b + 1) * NODES_PER_ITEM).min(nodes) {
                    mark[i] = i as u32;
                    strength
                        .row(i)
                        .0
                        .iter()
                        .for_each(|&j| mark[j as usize] = i as u32);
                    for c in 0..block {
                        let cols = a.row(i * block + c).0;
                        flags.extend(cols.iter().map(|&j| mark[j as usize / block] == i as u32));
                    }
                }
                flags
            },
        )
        .collect();
    parts.concat()
}

/// The tentative prolongator of the constants: on each aggregate the constant, normalised,
/// one column a component.
pub(super) fn tentative(aggregate: &[u32], count: usize, block: usize) -> Sparse {
    let mut size = vec![0usize; count];
    aggregate.iter().for_each(|&g| size[g as usize] += 1);
    Sparse::build_unique(aggregate.len() * block, count * block, |i, cols, vals| {
        let g = aggregate[i / block] as usize;
        cols.push((g * block + i % block) as u32);
        vals.push(1.0 / (size[g] as f64).sqrt());
    })
}

/// The tentative prolongator of `k` modes (`modes`: k values a row, row-major), and the
/// coarse level's modes (Vaněk et al.): on each aggregate, the QR factors of the modes'
/// rows there give the prolongator's block, Q, and the coarse node's modes, R. An aggregate
/// with fewer unknowns than modes leaves the missing columns zero.
pub(super) fn tentative_of_modes(
    aggregate: &[u32],
    count: usize,
    block: usize,
    modes: &[f64],
    k: usize,
) -> (Sparse, Vec<f64>) {
    let mut members = vec![Vec::new(); count];
    let mut place = vec![0usize; aggregate.len()];
    for (node, &g) in aggregate.iter().enumerate() {
        place[node] = members[g as usize].len();
        members[g as usize].push(node);
    }
    let factors: Vec<(DMatrix<f64>, DMatrix<f64>)> = members
        .par_iter()
        .map(|nodes| {
            let rows = nodes.len() * block;
            let m = DMatrix::from_fn(rows, k, |r, c| {
                modes[(nodes[r / block] * block + r % block) * k + c]
            });
            let qr = m.qr();
            let (mut q, mut r) = (DMatrix::zeros(rows, k), DMatrix::zeros(k, k));
            let (qf, rf) = (qr.q(), qr.r());
            q.view_mut((0, 0), (rows, qf.ncols())).copy_from(&qf);
            r.view_mut((0, 0), (rf.nrows(), k)).copy_from(&rf);
            (q, r)
        })
        .collect();
    let p = Sparse::build_unique(aggregate.len() * block, count * k, |i, cols, vals| {
        let (node, c) = (i / block, i % block);
        let g = aggregate[node] as usize;
        let q = &factors[g].0;
        for m in 0..k {
            cols.push((g * k + m) as u32);
            vals.push(q[(place[node] * block + c, m)]);
        }
    });
    let coarse = factors
        .iter()
        .flat_map(|(_, r)| (0..k).flat_map(move |a| (0..k).map(move |m| r[(a, m)])))
        .collect();
    (p, coarse)
}

/// P = (I − ω D_F⁻¹ A_F) P_tent (Vaněk et al.), with:
/// - A_F the filtered matrix: the couplings `strong` marks, the others added to the diagonal
///   of their component, so that each row keeps its sum on the constant of each component;
/// - ω = 4 / (3 ρ), ρ ≥ ρ(D_F⁻¹ A_F) by Gershgorin.
pub(super) fn prolongator(a: &Sparse, strong: &[bool], tentative: &Sparse, block: usize) -> Sparse {
    // Where the filtered matrix puts the entry of row i in column j (`strong`: its flag).
    let target = |i: usize, j: u32, strong: bool| {
        if strong {
            j as usize
        } else {
            i / block * block + j as usize % block
        }
    };
    // The filtered diagonal of each row and its Gershgorin ratio.
    let rows: Vec<(f64, f64)> = (0..a.rows())
        .into_par_iter()
        .with_min_len(NODES_PER_ITEM)
        .map(|i| {
            let (mut d, mut off, mut own) = (0.0, 0.0, 0.0);
            let (at, c, v) = a.row_at(i);
            for ((&j, &w), &s) in c.iter().zip(v).zip(&strong[at..at + c.len()]) {
                match target(i, j, s) {
                    k if k == i => d += w,
                    k if k / block == i / block => own += w.abs(),
                    _ => off += w.abs(),
                }
            }
            let diagonal = if d > 0.0 { d } else { 1.0 };
            (diagonal, (d.abs() + off + own) / diagonal)
        })
        .collect();
    let omega = damping(&rows);
    Sparse::build(a.rows(), tentative.cols, |i, sum| {
        let (c, v) = tentative.row(i);
        c.iter().zip(v).for_each(|(&j, &w)| sum.add(j, w));
        let scale = -omega / rows[i].0;
        let (at, c, v) = a.row_at(i);
        for ((&j, &w), &s) in c.iter().zip(v).zip(&strong[at..at + c.len()]) {
            let (tc, tv) = tentative.row(target(i, j, s));
            tc.iter()
                .zip(tv)
                .for_each(|(&m, &t)| sum.add(m, scale * w * t));
        }
    })
}

/// The dense form of a small matrix, for the coarsest level's direct solve; a row with no
/// diagonal (the missing columns of an aggregate with fewer unknowns than modes, whose
/// right-hand side is zero) gets 1 there.
pub(super) fn dense(a: &Sparse) -> DMatrix<f64> {
    let n = a.rows();
    let mut m = DMatrix::zeros(n, n);
    for i in 0..n {
        let (c, v) = a.row(i);
        for (&j, &w) in c.iter().zip(v) {
            m[(i, j as usize)] += w;
        }
    }
    for i in 0..n {
        if m[(i, i)] == 0.0 {
            m[(i, i)] = 1.0;
        }
    }
    m
}

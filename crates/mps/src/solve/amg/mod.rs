//! Smoothed-aggregation algebraic multigrid (Vaněk, Mandel & Brezina 1996, Computing 56,
//! 179–196), one V-cycle as the preconditioner of the conjugate gradient ([`super::Pcg`]).
//!
//! - Aggregates: the strong neighbourhoods of the matrix graph, in Vaněk's three passes, over
//!   nodes of `block` unknowns (1 for a scalar field, D for the stress form's velocities).
//! - Tentative prolongator: the constant on each aggregate, one column a component; or, given
//!   near-nullspace vectors (the rigid motions of the stress form), their QR factors on each
//!   aggregate, which also give the coarse level's vectors.
//! - Prolongator: the tentative one smoothed by one damped Jacobi step, ω = 4 / (3 ρ(D⁻¹A)).
//! - Coarse operators: Galerkin, Pᵀ A P.
//! - Smoother: damped Jacobi, the same sweeps before and after the coarse correction, so the
//!   cycle is symmetric, as CG needs; the coarsest level by dense Cholesky.
//!
//! Written by hand because no Rust crate offers algebraic multigrid
//! (shared/design/dependencies.md). The aggregation is serial and every product is computed
//! row by row ([`super::sparse`]), so the preconditioner is the same on any thread count.

use super::min_len;
use super::sparse::Sparse;
use nalgebra::{Cholesky, DVector, Dyn};
use rayon::prelude::*;

mod setup;
#[cfg(test)]
mod tests;

/// A level with at most this many unknowns is solved directly.
const COARSEST: usize = 200;
/// The largest coarsest level factored densely, where coarsening stalls above [`COARSEST`];
/// a larger one is smoothed.
const DIRECT_AT_MOST: usize = 2000;
/// Coarsening stops when a level keeps more than this fraction of its unknowns.
const MIN_REDUCTION: f64 = 0.8;
/// Levels at most, counting the finest.
const MAX_LEVELS: usize = 12;
/// Jacobi sweeps before and after each coarse correction.
const SWEEPS: usize = 1;
/// Unknowns per parallel work item of the vector sweeps.
const ROWS_PER_ITEM: usize = 1024;

/// One level of the hierarchy: its operator, and the prolongator from the next level.
#[derive(Clone, Debug, Default)]
struct Level {
    a: Sparse,
    /// ω / a_ii, the damped Jacobi smoother.
    smoother: Vec<f64>,
    /// From the next coarser level to this one (empty on the coarsest).
    p: Sparse,
    /// Pᵀ.
    r: Sparse,
    /// Work vectors: the right-hand side and solution of this level, a residual.
    b: Vec<f64>,
    x: Vec<f64>,
    t: Vec<f64>,
}

/// A multigrid hierarchy built from one matrix ([`Multigrid::setup`]), applied as the
/// preconditioner z = M⁻¹ r by one V-cycle ([`Multigrid::apply`]).
#[derive(Clone, Debug, Default)]
pub(super) struct Multigrid {
    levels: Vec<Level>,
    /// The coarsest operator's factor; `None` where it is too large or not positive definite,
    /// and the coarsest level is smoothed instead.
    direct: Option<Cholesky<f64, Dyn>>,
}

impl Multigrid {
    /// Builds the hierarchy of `a`, whose unknowns come in nodes of `block` (a node's
    /// components are consecutive). `modes`, with `k` values a row, are the near-nullspace
    /// the prolongators keep (the rigid motions of a viscous operator); empty: the constant
    /// of each component.
    pub(super) fn setup(&mut self, mut a: Sparse, mut block: usize, modes: &[f64], k: usize) {
        self.levels.clear();
        let mut modes = (k > 0 && modes.len() == a.rows() * k).then(|| modes.to_vec());
        let mut nodes = a.rows() / block;
        loop {
            let last = a.rows() <= COARSEST || self.levels.len() + 1 == MAX_LEVELS;
            let mut level = Level {
                smoother: setup::jacobi(&a),
                ..Level::default()
            };
            if !last {
                let strength = setup::strength(&a, block);
                let (aggregate, count) = setup::aggregate(&strength);
                if (count as f64) <= MIN_REDUCTION * nodes as f64 {
                    let strong = setup::strong_entries(&a, block, &strength);
                    let (tentative, coarse_block) = match modes.take() {
                        None => (setup::tentative(&aggregate, count, block), block),
                        Some(m) => {
                            let (t, coarse) =
                                setup::tentative_of_modes(&aggregate, count, block, &m, k);
                            modes = Some(coarse);
                            (t, k)
                        }
                    };
                    level.p = setup::prolongator(&a, &strong, &tentative, block);
                    level.r = level.p.transpose();
                    let coarse = level.r.product(&a.product(&level.p));
                    level.a = a;
                    self.levels.push(level);
                    a = coarse;
                    (nodes, block) = (count, coarse_block);
                    continue;
                }
            }
            level.a = a;
            self.direct = (level.a.rows() <= DIRECT_AT_MOST)
                .then(|| setup::dense(&level.a).cholesky())
                .flatten();
            self.levels.push(level);
            break;
        }
        for l in &mut self.levels {
            let n = l.a.rows();
            for v in [&mut l.b, &mut l.x, &mut l.t] {
                v.resize(n, 0.0);
            }
        }
    }

    /// z = M⁻¹ r: one V-cycle from z = 0.
    pub(super) fn apply(&mut self, r: &[f64], z: &mut [f64]) {
        cycle(&mut self.levels, self.direct.as_ref(), r, z);
    }
}

/// One V-cycle on `levels[0]` for right-hand side `b`, from x = 0.
fn cycle(levels: &mut [Level], direct: Option<&Cholesky<f64, Dyn>>, b: &[f64], x: &mut [f64]) {
    let (here, coarser) = levels.split_first_mut().expect("a level");
    if coarser.is_empty() {
        if let Some(f) = direct {
            let s = f.solve(&DVector::from_column_slice(b));
            x.copy_from_slice(s.as_slice());
        } else {
            smooth(here, b, x, 2 * SWEEPS, true);
        }
        return;
    }
    smooth(here, b, x, SWEEPS, true);
    let mut t = std::mem::take(&mut here.t);
    here.a.residual(b, x, &mut t);
    let (mut cb, mut cx) = (
        std::mem::take(&mut coarser[0].b),
        std::mem::take(&mut coarser[0].x),
    );
    here.r.mul(&t, &mut cb);
    cycle(coarser, direct, &cb, &mut cx);
    here.p.mul_add(&cx, x, &mut t);
    x.copy_from_slice(&t);
    (coarser[0].b, coarser[0].x, here.t) = (cb, cx, t);
    smooth(here, b, x, SWEEPS, false);
}

/// `sweeps` damped Jacobi sweeps, x += ω D⁻¹ (b − A x); `from_zero`: x starts at 0, so the
/// first sweep is x = ω D⁻¹ b.
fn smooth(l: &mut Level, b: &[f64], x: &mut [f64], sweeps: usize, from_zero: bool) {
    let mut left = sweeps;
    if from_zero {
        let min = min_len(x.len(), ROWS_PER_ITEM);
        x.par_iter_mut()
            .zip(b)
            .zip(&l.smoother)
            .with_min_len(min)
            .for_each(|((x, b), d)| *x = d * b);
        left -= 1;
    }
    for _ in 0..left {
        l.a.sweep(&l.smoother, b, x, &mut l.t);
        x.copy_from_slice(&l.t);
    }
}

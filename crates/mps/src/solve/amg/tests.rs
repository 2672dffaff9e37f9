//! The multigrid against Jacobi on a lattice PPE.

use super::super::{BlockCsr, Csr, Pcg, Preconditioner, SolverSettings, SpdMatrix, rigid_motions};
use crate::Vect;

/// The PPE of an `m` × `m` square of particles on a lattice, with the MPS weight
/// re/r − 1 (re = 3.1 l0) and p = 0 outside, as at a free surface.
fn lattice_ppe(m: usize) -> Csr {
    let re: f64 = 3.1;
    let reach = re as i64;
    let mut a = Csr::default();
    a.assemble(m * m, |row, cols, vals| {
        let (x, y) = ((row % m) as i64, (row / m) as i64);
        let mut diag = 0.0;
        let at = vals.len();
        cols.push(row as u32);
        vals.push(0.0);
        for dy in -reach..=reach {
            for dx in -reach..=reach {
                let r = ((dx * dx + dy * dy) as f64).sqrt();
                if r == 0.0 || r >= re {
                    continue;
                }
                let w = re / r - 1.0;
                diag += w;
                let (i, j) = (x + dx, y + dy);
                if (0..m as i64).contains(&i) && (0..m as i64).contains(&j) {
                    cols.push((j * m as i64 + i) as u32);
                    vals.push(-w);
                }
            }
        }
        vals[at] = diag;
    });
    a
}

/// Solves A x = b from x = 0 to 1e-8 with `pcg`; (iterations, x).
fn solve_with(
    pcg: &mut Pcg,
    a: &impl SpdMatrix,
    b: &[f64],
    preconditioner: Preconditioner,
) -> (usize, Vec<f64>) {
    let mut x = vec![0.0; b.len()];
    let s = SolverSettings {
        relative_tolerance: 1e-8,
        max_iterations: 10_000,
        preconditioner,
    };
    let stats = pcg.solve(a, b, &mut x, s);
    assert!(stats.converged, "{preconditioner:?}: {stats:?}");
    (stats.iterations, x)
}

/// [`solve_with`] a fresh solver, for the right-hand side 1, 2, 3, 1, 2, 3, …
fn solve(a: &impl SpdMatrix, preconditioner: Preconditioner) -> (usize, Vec<f64>) {
    let b: Vec<f64> = (0..a.rows()).map(|i| 1.0 + (i % 3) as f64).collect();
    solve_with(&mut Pcg::default(), a, &b, preconditioner)
}

/// The largest difference of two vectors, entry by entry.
fn largest_difference(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(p, q)| (p - q).abs())
        .fold(0.0, f64::max)
}

/// The points of an `m` × `m` lattice of unit spacing, row by row.
fn lattice_points(m: usize) -> Vec<Vect<2>> {
    (0..m * m)
        .map(|k| Vect::<2>::new((k % m) as f64, (k / m) as f64))
        .collect()
}

/// On the lattice PPE the multigrid's iterations hardly grow from 32 to 128 particles
/// across, where Jacobi's grow about fourfold, and both give the same pressure.
#[test]
fn multigrid_iterations_do_not_grow_with_resolution() {
    let mut counts = Vec::new();
    for m in [32, 64, 128] {
        let a = lattice_ppe(m);
        let (jacobi, xj) = solve(&a, Preconditioner::Jacobi);
        let (multigrid, xm) = solve(&a, Preconditioner::Multigrid);
        let peak = xj.iter().cloned().fold(0.0, f64::max);
        let worst = largest_difference(&xj, &xm);
        assert!(worst < 1e-6 * peak, "{m}: {worst} of {peak}");
        counts.push((jacobi, multigrid));
    }
    eprintln!("(Jacobi, multigrid) iterations at 32, 64, 128 across: {counts:?}");
    assert!(counts[2].0 > 3 * counts[0].0);
    assert!(counts[2].1 as f64 <= 1.5 * counts[0].1 as f64, "{counts:?}");
    assert!(counts[2].1 * 4 < counts[2].0, "{counts:?}");
}

/// A block system (2 × 2 blocks: the lattice PPE on each component, the components coupled
/// within each node): the multigrid aggregates nodes and still converges in a handful of
/// iterations, to Jacobi's solution.
#[test]
fn multigrid_solves_a_coupled_block_system() {
    let m = 48;
    let scalar = lattice_ppe(m);
    let mut a = BlockCsr::<2>::default();
    a.assemble(m * m, |k, cols, vals| {
        let (mut c, mut v) = (Vec::new(), Vec::new());
        scalar.entries(k, &mut c, &mut v);
        for (&j, &w) in c.iter().zip(&v) {
            cols.push(j);
            // L ⊗ I + (d/2) (1 1; 1 1) on the diagonal blocks: symmetric positive definite.
            let s = if j as usize == k { 0.5 * w } else { 0.0 };
            vals.extend([w + s, s, s, w + s]);
        }
    });
    let n = 2 * m * m;
    let b: Vec<f64> = (0..n).map(|i| 1.0 + (i % 5) as f64).collect();
    let run = |preconditioner| solve_with(&mut Pcg::default(), &a, &b, preconditioner);
    let (jacobi, xj) = run(Preconditioner::Jacobi);
    let (multigrid, xm) = run(Preconditioner::Multigrid);
    let peak = xj.iter().cloned().fold(0.0, f64::max);
    let worst = largest_difference(&xj, &xm);
    eprintln!("block system: Jacobi {jacobi}, multigrid {multigrid} iterations");
    assert!(worst < 1e-6 * peak, "{worst} of {peak}");
    assert!(multigrid * 4 < jacobi, "{multigrid} against {jacobi}");
}

/// The multigrid solve is the same, bit for bit, on one thread and on all of them (200 × 200
/// particles, above the size where the sweeps go parallel).
#[test]
fn multigrid_is_independent_of_thread_count() {
    let a = lattice_ppe(200);
    let (_, all) = solve(&a, Preconditioner::Multigrid);
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let (_, serial) = one.install(|| solve(&a, Preconditioner::Multigrid));
    assert!(
        all.iter()
            .zip(&serial)
            .all(|(p, q)| p.to_bits() == q.to_bits())
    );
}

/// The stress form's matrix on an `m` × `m` lattice: central pair terms w r rᵀ/r² (re =
/// 3.1 l0) and a mass `mass` times smaller than a row's pair terms, as in the rigid ground.
fn lattice_stress(m: usize, mass: f64) -> BlockCsr<2> {
    let re: f64 = 3.1;
    let reach = re as i64;
    let mut a = BlockCsr::<2>::default();
    a.assemble(m * m, |row, cols, vals| {
        let (x, y) = ((row % m) as i64, (row / m) as i64);
        let own = vals.len();
        cols.push(row as u32);
        vals.extend([mass, 0.0, 0.0, mass]);
        for dy in -reach..=reach {
            for dx in -reach..=reach {
                let r2 = (dx * dx + dy * dy) as f64;
                let (i, j) = (x + dx, y + dy);
                let inside = (0..m as i64).contains(&i) && (0..m as i64).contains(&j);
                if r2 == 0.0 || r2.sqrt() >= re || !inside {
                    continue;
                }
                let w = (re / r2.sqrt() - 1.0) / r2;
                cols.push((j * m as i64 + i) as u32);
                let r = [dx as f64, dy as f64];
                for p in 0..2 {
                    for q in 0..2 {
                        vals[own + 2 * p + q] += w * r[p] * r[q];
                        vals.push(-w * r[p] * r[q]);
                    }
                }
            }
        }
    });
    a
}

/// On the stress form with a tiny mass term the rigid motions are nearly free: a multigrid
/// that keeps only the translations is weak there, and one that keeps the rotations too
/// ([`rigid_motions`]) converges in a few iterations, to the same solution.
#[test]
fn multigrid_keeps_the_rigid_motions_of_the_stress_form() {
    let m = 48;
    let a = lattice_stress(m, 1e-4);
    let n = 2 * m * m;
    let b: Vec<f64> = (0..n).map(|i| ((i * 7) % 11) as f64 - 5.0).collect();
    let points = lattice_points(m);
    let run = |preconditioner, rotations: bool| {
        let mut pcg = Pcg::default();
        if rotations {
            pcg.set_modes(|v| rigid_motions(&points, v));
        }
        solve_with(&mut pcg, &a, &b, preconditioner)
    };
    let (jacobi, xj) = run(Preconditioner::Jacobi, false);
    let (translations, _) = run(Preconditioner::Multigrid, false);
    let (rigid, xr) = run(Preconditioner::Multigrid, true);
    eprintln!("stress form: Jacobi {jacobi}, translations {translations}, rigid motions {rigid}");
    let peak = xj.iter().map(|v| v.abs()).fold(0.0, f64::max);
    let worst = largest_difference(&xj, &xr);
    assert!(worst < 1e-5 * peak, "{worst} of {peak}");
    assert!(rigid * 2 < translations, "{rigid} against {translations}");
}

/// The rigid motions are the null space of the stress form's pair terms: the product of the
/// matrix without mass and each motion vanishes to round-off.
#[test]
fn rigid_motions_are_the_null_space_of_the_pair_terms() {
    let m = 12;
    let a = lattice_stress(m, 0.0);
    let points = lattice_points(m);
    let mut modes = Vec::new();
    let count = rigid_motions(&points, &mut modes);
    assert_eq!(count, 3);
    let n = 2 * m * m;
    let mut y = vec![0.0; n];
    for c in 0..count {
        let x: Vec<f64> = (0..n).map(|i| modes[i * count + c]).collect();
        a.mul(&x, &mut y);
        let worst = y.iter().map(|v| v.abs()).fold(0.0, f64::max);
        assert!(worst < 1e-12, "motion {c}: {worst}");
    }
}

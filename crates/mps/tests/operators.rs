//! Validation 1: the MPS operators on a regular lattice reproduce exact derivatives in the
//! interior: the Laplacian of a quadratic field and the gradient and divergence of linear
//! fields, in 2D and 3D.

use mps::geometry::{Region, Role, Shape, fill};
use mps::neighbours::Neighbours;
use mps::operators::{divergence, gradient, laplacian};
use mps::{Domain, Kernel, Kind, NO_BODY, Vect};

fn check<const D: usize>(re_lap_ratio: f64) -> (f64, f64, f64) {
    let l0 = 0.01;
    let side = 0.2;
    let domain = Domain::<D>::new(Vect::<D>::zeros(), Vect::<D>::repeat(side));
    let kernel = Kernel::new(D, l0, 2.1, re_lap_ratio);
    let region = Region {
        shape: Shape::Box {
            min: Vect::<D>::zeros(),
            max: Vect::<D>::repeat(side),
        },
        role: Role::Fluid,
        material: 0,
        body: NO_BODY,
    };
    let p = fill(&domain, l0, kernel.re_max(), &[region]).unwrap();
    assert!(p.kind.iter().all(|&k| k == Kind::Fluid));
    let mut nb = Neighbours::<D>::new(kernel.re_max(), 0.0);
    nb.ensure(&domain, &p.position, &p.kind);
    // φ = Σ_a (a+1) x_a²  → ∇²φ = 2 Σ (a+1);   ψ = Σ_a (a+2) x_a → ∇ψ = (a+2);  u = x → ∇·u = D.
    let quad: Vec<f64> = p
        .position
        .iter()
        .map(|x| (0..D).map(|a| (a as f64 + 1.0) * x[a] * x[a]).sum())
        .collect();
    let lin: Vec<f64> = p
        .position
        .iter()
        .map(|x| (0..D).map(|a| (a as f64 + 2.0) * x[a]).sum())
        .collect();
    let exact_lap: f64 = (0..D).map(|a| 2.0 * (a as f64 + 1.0)).sum();
    let (mut e_lap, mut e_grad, mut e_div) = (0.0f64, 0.0f64, 0.0f64);
    let margin = kernel.re_max() + l0;
    for i in 0..p.len() {
        let x = p.position[i];
        if (0..D).any(|a| x[a] < margin || x[a] > side - margin) {
            continue;
        }
        let lap = laplacian(&domain, &kernel, &nb, &p.position, &quad, i);
        e_lap = e_lap.max((lap - exact_lap).abs() / exact_lap);
        let g = gradient(&domain, &kernel, &nb, &p.position, &lin, i);
        for a in 0..D {
            e_grad = e_grad.max((g[a] - (a as f64 + 2.0)).abs() / (a as f64 + 2.0));
        }
        let d = divergence(&domain, &kernel, &nb, &p.position, &p.position, i);
        e_div = e_div.max((d - D as f64).abs() / D as f64);
    }
    (e_lap, e_grad, e_div)
}

#[test]
fn operators_are_exact_enough_in_2d() {
    let (lap, grad, div) = check::<2>(3.1);
    println!(
        "2D: Laplacian error {:.3}%, gradient {:.3}%, divergence {:.3}%",
        100.0 * lap,
        100.0 * grad,
        100.0 * div
    );
    assert!(lap < 0.03 && grad < 0.03 && div < 0.03);
}

#[test]
fn operators_are_exact_enough_in_3d() {
    let (lap, grad, div) = check::<3>(3.1);
    println!(
        "3D: Laplacian error {:.3}%, gradient {:.3}%, divergence {:.3}%",
        100.0 * lap,
        100.0 * grad,
        100.0 * div
    );
    assert!(lap < 0.03 && grad < 0.03 && div < 0.03);
}

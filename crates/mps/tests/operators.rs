//! Validation 1: the MPS operators on a regular lattice reproduce exact derivatives in the
//! interior: the Laplacian of a quadratic field and the gradient and divergence of linear
//! fields, in 2D and 3D.

use mps::geometry::{Region, Role, Shape, fill};
use mps::neighbours::Neighbours;
use mps::operators::{divergence, gradient, laplacian};
use mps::terms::repulsion::PairRepulsion;
use mps::terms::viscosity::{ExplicitViscosity, ViscousForm};
use mps::terms::{Context, ExplicitTerm};
use mps::{Domain, Kernel, Kind, Material, NO_BODY, Particles, Vect};

/// Spacing and side of the test lattice (m).
const L0: f64 = 0.01;
const SIDE: f64 = 0.2;

/// A full lattice of fluid particles filling a cube of side `SIDE`, with its kernel and
/// neighbour lists.
fn lattice<const D: usize>(re_lap_ratio: f64) -> (Domain<D>, Kernel, Particles<D>, Neighbours<D>) {
    let domain = Domain::<D>::new(Vect::<D>::zeros(), Vect::<D>::repeat(SIDE));
    let kernel = Kernel::new(D, L0, 2.1, re_lap_ratio);
    let region = Region {
        shape: Shape::Box {
            min: Vect::<D>::zeros(),
            max: Vect::<D>::repeat(SIDE),
        },
        role: Role::Fluid,
        material: 0,
        body: NO_BODY,
    };
    let p = fill(&domain, L0, kernel.re_max(), &[region]).unwrap();
    assert!(p.kind.iter().all(|&k| k == Kind::Fluid));
    let mut nb = Neighbours::<D>::new(kernel.re_min(), kernel.re_max(), 0.0);
    nb.ensure(&domain, &p.position, &p.kind);
    (domain, kernel, p, nb)
}

/// Whether particle position `x` lies farther than `margin` from every face of the cube.
fn interior<const D: usize>(x: &Vect<D>, margin: f64) -> bool {
    (0..D).all(|a| x[a] > margin && x[a] < SIDE - margin)
}

fn check<const D: usize>(re_lap_ratio: f64) -> (f64, f64, f64) {
    let (domain, kernel, p, nb) = lattice::<D>(re_lap_ratio);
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
    let margin = kernel.re_max() + L0;
    for i in 0..p.len() {
        if !interior(&p.position[i], margin) {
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

/// On a full lattice the operators are exact for these fields by construction of n0 and λ;
/// what is left is rounding (measured below 1e-13), so the bar is 1e-10 (was 3 %).
const BAR_EXACT: f64 = 1e-10;

#[test]
fn operators_are_exact_enough_in_2d() {
    let (lap, grad, div) = check::<2>(3.1);
    println!("2D: Laplacian error {lap:.2e}, gradient {grad:.2e}, divergence {div:.2e}");
    assert!(lap < BAR_EXACT && grad < BAR_EXACT && div < BAR_EXACT);
}

#[test]
fn operators_are_exact_enough_in_3d() {
    let (lap, grad, div) = check::<3>(3.1);
    println!("3D: Laplacian error {lap:.2e}, gradient {grad:.2e}, divergence {div:.2e}");
    assert!(lap < BAR_EXACT && grad < BAR_EXACT && div < BAR_EXACT);
}

/// The viscous term in its two forms on a lattice interior (η = 1 Pa·s, ρ = 1 kg/m³):
/// returns the largest error over interior particles of the acceleration for a linear field
/// (exact: 0), simple shear u = (y², 0) (exact: (2, 0)), and the divergence-free
/// u = (x², −2xy) (exact: (2, 0)).
fn viscous<const D: usize>(form: ViscousForm) -> (f64, f64, f64) {
    let (domain, kernel, mut p, nb) = lattice::<D>(3.1);
    p.viscosity_pa_s.iter_mut().for_each(|v| *v = 1.0);
    let materials = [Material::newtonian("fluid", 1.0, 1.0)];
    let margin = kernel.re_max() + L0;
    let mut worst = |field: &dyn Fn(&Vect<D>) -> Vect<D>, exact: Vect<D>| {
        p.velocity = p.position.iter().map(field).collect();
        let ctx = Context {
            domain: &domain,
            kernel: &kernel,
            materials: &materials,
            neighbours: &nb,
            dt: 1.0,
            gravity_m_per_s2: Vect::<D>::zeros(),
        };
        let mut acc = vec![Vect::<D>::zeros(); p.len()];
        ExplicitViscosity { form }.accelerate(&ctx, &p, &mut acc);
        (0..p.len())
            .filter(|&i| interior(&p.position[i], margin))
            .map(|i| (acc[i] - exact).norm())
            .fold(0.0f64, f64::max)
    };
    let mut two = Vect::<D>::zeros();
    two[0] = 2.0;
    let linear = worst(
        &|x| Vect::<D>::from_fn(|a, _| (a as f64 + 1.0) * x[(a + 1) % D]),
        Vect::<D>::zeros(),
    );
    let shear = worst(
        &|x| {
            let mut u = Vect::<D>::zeros();
            u[0] = x[1] * x[1];
            u
        },
        two,
    );
    let extension = worst(
        &|x| {
            let mut u = Vect::<D>::zeros();
            u[0] = x[0] * x[0];
            u[1] = -2.0 * x[0] * x[1];
            u
        },
        two,
    );
    (linear, shear, extension / 2.0)
}

/// The Laplacian form is exact for all three fields. The stress form is exact for linear
/// fields and simple shear (its normalisation); for the divergence-free extension its
/// error is the lattice's fourth-moment anisotropy, 13 % in 2D and 5 % in 3D at re = 3.1 l0
/// (docs/validation.md).
#[test]
fn viscous_forms_on_a_lattice() {
    for (dim, (l, s, e), (ls, ss, es)) in [
        (
            2,
            viscous::<2>(ViscousForm::Laplacian),
            viscous::<2>(ViscousForm::Stress),
        ),
        (
            3,
            viscous::<3>(ViscousForm::Laplacian),
            viscous::<3>(ViscousForm::Stress),
        ),
    ] {
        println!(
            "{dim}D Laplacian: linear {l:.2e}, shear {s:.2e}, extension {:.3}%; stress: linear {ls:.2e}, shear {ss:.2e}, extension {:.3}%",
            100.0 * e,
            100.0 * es
        );
        assert!(l < 1e-8 && s < 1e-8 && e < 1e-8);
        assert!(ls < 1e-8 && ss < 1e-8);
        assert!(
            es < if dim == 2 { 0.14 } else { 0.06 },
            "{dim}D extension {es}"
        );
    }
}

/// The pair repulsion leaves a lattice at spacing l0 alone (every pair is at l0 or farther)
/// and pushes a pair that has closed in apart, with equal and opposite momentum:
/// δu = Δt λ |p_i + p_j| √(l0/r − 1)/(ρ r) along the pair.
#[test]
fn pair_repulsion_acts_only_on_pairs_closer_than_the_spacing() {
    let (domain, kernel, mut p, mut nb) = lattice::<2>(3.1);
    p.pressure.iter_mut().for_each(|x| *x = 1000.0);
    let materials = [Material::newtonian("fluid", 1000.0, 1e-3)];
    let repulsion = PairRepulsion { coefficient: 0.05 };
    let dt = 1e-3;
    let kicks = |p: &mut Particles<2>, nb: &Neighbours<2>| -> Vec<Vect<2>> {
        let ctx = Context {
            domain: &domain,
            kernel: &kernel,
            materials: &materials,
            neighbours: nb,
            dt,
            gravity_m_per_s2: Vect::<2>::zeros(),
        };
        let before = p.velocity.clone();
        let mut buffer = Vec::new();
        repulsion.apply(&ctx, p, &mut buffer);
        p.velocity.iter().zip(&before).map(|(a, b)| a - b).collect()
    };
    // Lattice pairs lie at l0 up to rounding, where χ = √(l0/r − 1) vanishes like a square
    // root: their kicks are rounding-small against the displaced pair's.
    let r = 0.8 * L0;
    let expected = dt * 0.05 * 2000.0 * (L0 / r - 1.0).sqrt() / (1000.0 * r);
    let lattice_kick = kicks(&mut p, &nb)
        .iter()
        .map(|k| k.norm())
        .fold(0.0, f64::max);
    assert!(lattice_kick < 1e-6 * expected, "{lattice_kick}");
    // On a fresh lattice, move an interior particle 0.2 l0 towards its right-hand neighbour.
    let (_, _, fresh, _) = lattice::<2>(3.1);
    p.position = fresh.position;
    p.velocity = fresh.velocity;
    let centre = Vect::<2>::new(0.105, 0.105);
    let i = (0..p.len())
        .min_by(|&a, &b| {
            let da = (p.position[a] - centre).norm();
            da.total_cmp(&(p.position[b] - centre).norm())
        })
        .unwrap();
    let right = p.position[i] + Vect::<2>::new(L0, 0.0);
    let j = (0..p.len())
        .find(|&k| (p.position[k] - right).norm() < 1e-9)
        .unwrap();
    p.position[i][0] += 0.2 * L0;
    nb.ensure(&domain, &p.position, &p.kind);
    let k = kicks(&mut p, &nb);
    let close = 1e-6 * expected;
    assert!(
        (k[i][0] + expected).abs() < close && k[i][1].abs() < close,
        "{}",
        k[i]
    );
    assert!(
        (k[j][0] - expected).abs() < close && k[j][1].abs() < close,
        "{}",
        k[j]
    );
    let others = (0..p.len()).filter(|&m| m != i && m != j);
    assert!(others.map(|m| k[m].norm()).fold(0.0, f64::max) < close);
}

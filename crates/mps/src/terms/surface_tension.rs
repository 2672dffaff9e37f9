//! Surface tension by an inter-particle potential (Kondo, Koshizuka & Takimoto 2007, Trans.
//! JSME B 73, 1415–1422): every pair of particles closer than re attracts with the force
//! F(r) = C (r − l0)(re − r) along their line of centres. The force repels below l0, and on
//! a full lattice it cancels. A free surface has missing partners, so it pulls inwards, and
//! the pressure equation turns that pull into the Laplace pressure.
//!
//! The coefficient C is calibrated from σ by the energy of a cut: splitting the lattice
//! along a lattice plane breaks the bonds across it and costs 2σ per unit area,
//! 2σ = −(C/l0^(D−1)) Σ u(r_ij), with u(r) = −∫_r^re (s − l0)(re − s) ds summed over
//! the partners j above the plane of one column of particles i below it.
//! The pressure inside is not σ/R alone. The pull on the surface layers is balanced by a
//! pressure jump of its own across any surface, flat or not: the cohesive pressure
//! p_c = (C/l0^(D−1)) Σ F(r_ij)·n/C over the same cut. The PPE's pressure inside a body of
//! this fluid is therefore p_c + σκ, and [`SurfaceTension::cohesive_pressure_pa`] gives p_c.
//! Walls count as partners, so a flat wall is neutral (a 90° contact angle). Pairs of two
//! materials use the mean of their coefficients, so a fluid–fluid interface carries no
//! tension of its own.

use super::{Context, ExplicitTerm};
use crate::neighbours::CHUNK;
use crate::operators::for_each_within;
use crate::particles::{Kind, Particles};
use crate::vector::Vect;
use rayon::prelude::*;

pub struct SurfaceTension {
    /// C of each material (N/m² in 3D; N/m³ per unit depth in 2D).
    coefficients: Vec<f64>,
    /// Radius of the interaction (m).
    radius_m: f64,
    /// Largest σ/ρ over the materials, for the capillary time-step limit.
    max_sigma_over_rho: f64,
    /// p_c/C of the lattice.
    cohesive_per_coefficient: f64,
}

/// u(r)/C: the potential of one pair, zero at re.
fn potential(r: f64, l0: f64, re: f64) -> f64 {
    let antiderivative = |s: f64| -s.powi(3) / 3.0 + (l0 + re) * s * s / 2.0 - l0 * re * s;
    -(antiderivative(re) - antiderivative(r.min(re)))
}

/// (Σ u(r_ij)/C, Σ F(r_ij)·n/C) over the partners above a lattice plane of one column
/// below it.
fn cut_sums(dim: usize, l0: f64, re: f64) -> (f64, f64) {
    let k = (re / l0).ceil() as i64 + 1;
    let (mut energy, mut normal_force) = (0.0, 0.0);
    // i at heights −(a + ½) l0 (a ≥ 0), j at (b + ½) l0 (b ≥ 0), any lateral offset.
    for a in 0..k {
        for b in 0..k {
            let dz = (a + b + 1) as f64 * l0;
            let lateral: Vec<(i64, i64)> = if dim == 2 {
                (-k..=k).map(|x| (x, 0)).collect()
            } else {
                (-k..=k)
                    .flat_map(|x| (-k..=k).map(move |y| (x, y)))
                    .collect()
            };
            for (x, y) in lateral {
                let r = (dz * dz + ((x * x + y * y) as f64) * l0 * l0).sqrt();
                if r < re {
                    energy += potential(r, l0, re);
                    normal_force += (r - l0) * (re - r) * dz / r;
                }
            }
        }
    }
    (energy, normal_force)
}

impl SurfaceTension {
    /// For materials with surface tensions `sigma_n_per_m` and densities `rho`, in `dim`
    /// dimensions at spacing `l0`, interacting within `radius_m`.
    pub fn new(dim: usize, l0: f64, radius_m: f64, sigma_n_per_m: &[f64], rho: &[f64]) -> Self {
        let (s, normal) = cut_sums(dim, l0, radius_m);
        let coefficients = sigma_n_per_m
            .iter()
            .map(|&sigma| -2.0 * sigma * l0.powi(dim as i32 - 1) / s)
            .collect();
        let max_sigma_over_rho = sigma_n_per_m
            .iter()
            .zip(rho)
            .map(|(s, r)| s / r)
            .fold(0.0, f64::max);
        Self {
            coefficients,
            radius_m,
            max_sigma_over_rho,
            cohesive_per_coefficient: normal / l0.powi(dim as i32 - 1),
        }
    }

    /// The cohesive pressure p_c (Pa) of material `material` behind a free surface.
    pub fn cohesive_pressure_pa(&self, material: usize) -> f64 {
        self.coefficients[material] * self.cohesive_per_coefficient
    }
}

impl<const D: usize> ExplicitTerm<D> for SurfaceTension {
    fn name(&self) -> &'static str {
        "surface tension"
    }

    fn accelerate(&self, ctx: &Context<D>, p: &Particles<D>, acc: &mut [Vect<D>]) {
        let l0 = ctx.kernel.spacing_m;
        let re = self.radius_m;
        let volume = l0.powi(D as i32);
        acc.par_iter_mut()
            .enumerate()
            .with_min_len(CHUNK)
            .for_each(|(i, a)| {
                if p.kind[i] != Kind::Fluid {
                    return;
                }
                let ci = self.coefficients[p.material[i] as usize];
                let mut force = Vect::<D>::zeros();
                for_each_within(
                    ctx.domain,
                    ctx.neighbours,
                    &p.position,
                    i,
                    re,
                    |j, r, r2, _| {
                        let cj = if p.kind[j] == Kind::Fluid {
                            self.coefficients[p.material[j] as usize]
                        } else {
                            ci
                        };
                        let d = r2.sqrt();
                        force += r * (0.5 * (ci + cj) * (d - l0) * (re - d) / d);
                    },
                );
                *a += force / (ctx.density(p, i) * volume);
            });
    }

    /// The capillary limit Δt ≤ 0.5 √(ρ l0³/(2πσ)) (Brackbill, Kothe & Zemach 1992).
    fn max_time_step(&self, ctx: &Context<D>, _p: &Particles<D>) -> Option<f64> {
        (self.max_sigma_over_rho > 0.0).then(|| {
            0.5 * (ctx.kernel.spacing_m.powi(3)
                / (2.0 * std::f64::consts::PI * self.max_sigma_over_rho))
                .sqrt()
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn potential_is_zero_at_the_radius_and_binds_at_the_spacing() {
        assert_eq!(potential(3.1, 1.0, 3.1), 0.0);
        assert!(potential(1.0, 1.0, 3.1) < 0.0);
        // u' = (r − l0)(re − r): the potential has its minimum at l0.
        let h = 1e-6;
        let slope = (potential(2.0 + h, 1.0, 3.1) - potential(2.0 - h, 1.0, 3.1)) / (2.0 * h);
        assert!((slope - 1.0 * 1.1).abs() < 1e-6);
    }

    /// 2D, l0 = 2.5 mm, re = 3.1 l0, σ = 0.5 N/m: p_c = 411 Pa (the square-drop case).
    #[test]
    fn cohesive_pressure_of_the_drop_case() {
        let st = SurfaceTension::new(2, 0.0025, 3.1 * 0.0025, &[0.5], &[1000.0]);
        assert!((st.cohesive_pressure_pa(0) - 411.15).abs() < 0.01);
    }

    #[test]
    fn coefficient_is_attractive_and_linear_in_sigma() {
        for dim in [2, 3] {
            let (l0, re, sigma) = (0.01, 0.031, 0.072);
            let st = SurfaceTension::new(dim, l0, re, &[sigma], &[1000.0]);
            let c = st.coefficients[0];
            // Attractive, and proportional to σ.
            assert!(c > 0.0);
            let double = SurfaceTension::new(dim, l0, re, &[2.0 * sigma], &[1000.0]);
            assert!((double.coefficients[0] / c - 2.0).abs() < 1e-12);
            assert!(st.cohesive_pressure_pa(0) > 0.0);
        }
    }
}

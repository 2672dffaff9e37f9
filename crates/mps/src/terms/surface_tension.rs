//! Surface tension as the free-surface pressure condition of Young and Laplace: the pressure
//! of a free-surface particle is σκ instead of 0, with κ the curvature of the surface through
//! it (2D) or the sum of its principal curvatures (3D). The pressure Poisson equation carries
//! the jump into the fluid, so a drop at rest holds exactly the Laplace pressure, and the
//! pressure differences along a surface of uneven curvature drive it towards a circle or a
//! sphere. This is the sharp-interface form of the continuum surface force of Brackbill,
//! Kothe & Zemach (1992), whose force integrated across the interface is the same jump; it
//! is imposed as a pressure boundary condition as in the ghost-fluid method of Kang, Fedkiw &
//! Liu (2000), J. Sci. Comput. 15, 323–360.
//!
//! The curvature at surface particle i is that of a quadratic height function h(s, t) fitted
//! by weighted least squares to the free-surface particles within the fit radius, in a frame
//! whose h axis is the outward normal −Σ r w/|r| (normalised) and whose s, t axes span the
//! tangent plane (the osculating jets of Cazals & Pouget 2005, Comput. Aided Geom. Des. 22,
//! 121–146). With h = a + b s + c t + d s² + e s t + f t² at the origin,
//!
//! κ = −[(1 + c²) 2d − 2 b c e + (1 + b²) 2f] / (1 + b² + c²)^{3/2},
//!
//! which is 1/R on a circle and 2/R on a sphere of radius R, outward convex positive. The
//! fit's own tilt (b, c) absorbs the error of the normal estimate. |κ| is capped at 1/l0,
//! the sharpest curvature the particles resolve, and the pressure uses the mean κ of the
//! particle and the surface particles within re_n, these weighted by w. A surface particle with too few surface neighbours for the
//! fit (a lone splash) keeps p = 0 and does not enter its neighbours' means. The fit takes
//! surface particles by their flag alone, so a sheet thinner than re puts its other face
//! into the fit; thin jets and films are beyond it.
//!
//! The inter-particle potential of Kondo, Koshizuka & Takimoto (2007), tried first, failed
//! the square-drop test: its cohesive pressure (411 Pa for the test's drop) is 23 times the
//! Laplace pressure it should add, and the drop drifted and shed particles
//! (docs/validation.md).

use super::Context;
use crate::neighbours::CHUNK;
use crate::operators::for_each_within;
use crate::particles::{Kind, Particles};
use crate::vector::Vect;
use nalgebra::{SMatrix, SVector};
use rayon::prelude::*;

pub struct SurfaceTension {
    /// σ of each material (N/m).
    sigma_n_per_m: Vec<f64>,
    /// Largest σ/ρ over the materials, for the capillary time-step limit.
    max_sigma_over_rho: f64,
}

/// The fraction of Brackbill's capillary time step taken. The curvature is explicit, and
/// measured on the square drop (l0 = 2.5 mm, σ = 0.5 N/m, limit 2.2 ms): at 0.5 the drop
/// stays a rounded square (largest radius 1.13 R) with an inside pressure of 0.72 σ/R, at
/// 0.23 it is not round, at 0.14 round but with a pressure that swings by ±80 % from step to
/// step; at 0.1 it is round and within 6 % of σ/R (docs/validation.md).
const CAPILLARY_STEP: f64 = 0.1;

/// The terms of the height function: 1, s, t, s², st, t² (in 2D the t terms stay zero).
const TERMS: usize = 6;

impl SurfaceTension {
    /// For materials with surface tensions `sigma_n_per_m` and densities `rho`.
    pub fn new(sigma_n_per_m: &[f64], rho: &[f64]) -> Self {
        let max_sigma_over_rho = sigma_n_per_m
            .iter()
            .zip(rho)
            .map(|(s, r)| s / r)
            .fold(0.0, f64::max);
        Self {
            sigma_n_per_m: sigma_n_per_m.to_vec(),
            max_sigma_over_rho,
        }
    }

    /// Writes the Young–Laplace pressure σκ (Pa) of every free-surface fluid particle into
    /// `out`, 0 for all others. Needs the surface flags of the current positions.
    pub fn surface_pressures<const D: usize>(
        &self,
        ctx: &Context<D>,
        p: &Particles<D>,
        out: &mut Vec<f64>,
    ) {
        let on_surface = |i: usize| p.kind[i] == Kind::Fluid && p.free_surface[i];
        let kappa: Vec<Option<f64>> = (0..p.len())
            .into_par_iter()
            .with_min_len(CHUNK)
            .map(|i| {
                if on_surface(i) {
                    curvature(ctx, p, i)
                } else {
                    None
                }
            })
            .collect();
        // The fit of one particle sees its neighbours' position noise; the mean over the
        // surface particles within re_n (weights w) smooths it over about two spacings.
        out.clear();
        out.par_extend((0..p.len()).into_par_iter().with_min_len(CHUNK).map(|i| {
            let sigma = self.sigma_n_per_m[p.material[i] as usize];
            let Some(own) = kappa[i].filter(|_| sigma > 0.0) else {
                return 0.0;
            };
            let (mut sum, mut weight) = (own, 1.0);
            for_each_within(
                ctx.domain,
                ctx.neighbours,
                &p.position,
                i,
                ctx.kernel.re_n,
                |j, _, _, w| {
                    if let Some(k) = kappa[j] {
                        sum += w * k;
                        weight += w;
                    }
                },
            );
            sigma * sum / weight
        }));
    }

    /// The capillary limit Δt ≤ 0.1 √(ρ l0³/(2πσ)) (Brackbill, Kothe & Zemach 1992,
    /// J. Comput. Phys. 100, 335–354, with the factor [`CAPILLARY_STEP`]).
    pub fn max_time_step(&self, spacing_m: f64) -> Option<f64> {
        (self.max_sigma_over_rho > 0.0).then(|| {
            CAPILLARY_STEP
                * (spacing_m.powi(3) / (2.0 * std::f64::consts::PI * self.max_sigma_over_rho))
                    .sqrt()
        })
    }
}

/// Two unit vectors that complete the unit normal `n` to an orthonormal frame (the second
/// is zero in 2D).
fn tangents<const D: usize>(n: &Vect<D>) -> (Vect<D>, Vect<D>) {
    let mut s = Vect::<D>::zeros();
    let mut t = Vect::<D>::zeros();
    if D == 2 {
        s[0] = -n[1];
        s[1] = n[0];
    } else {
        // Start from the axis least aligned with n.
        let axis = (0..D)
            .min_by(|&a, &b| n[a].abs().total_cmp(&n[b].abs()))
            .expect("D > 0");
        let mut e = Vect::<D>::zeros();
        e[axis] = 1.0;
        s = (e - n * n.dot(&e)).normalize();
        // t = n × s.
        t[0] = n[1] * s[2] - n[2] * s[1];
        t[1] = n[2] * s[0] - n[0] * s[2];
        t[2] = n[0] * s[1] - n[1] * s[0];
    }
    (s, t)
}

/// The curvature κ (1/m) of the free surface at surface particle `i`, convex positive;
/// `None` where too few surface particles surround it for the fit.
fn curvature<const D: usize>(ctx: &Context<D>, p: &Particles<D>, i: usize) -> Option<f64> {
    let l0 = ctx.kernel.spacing_m;
    let radius = ctx.kernel.re_lap;
    let mut inward = Vect::<D>::zeros();
    for_each_within(
        ctx.domain,
        ctx.neighbours,
        &p.position,
        i,
        ctx.kernel.re_n,
        |j, r, r2, w| {
            if p.kind[j] != Kind::Dummy {
                inward += r * (w / r2.sqrt());
            }
        },
    );
    if inward.norm() == 0.0 {
        return None;
    }
    let n = -inward.normalize();
    let (s, t) = tangents(&n);
    // Normal equations of the weighted fit; the particle itself enters at weight 1.
    let mut a = SMatrix::<f64, TERMS, TERMS>::zeros();
    let mut b = SVector::<f64, TERMS>::zeros();
    let mut points = 1;
    let mut add = |r: Vect<D>, weight: f64| {
        let (u, v, h) = (r.dot(&s) / l0, r.dot(&t) / l0, r.dot(&n) / l0);
        let phi = SVector::<f64, TERMS>::from([1.0, u, v, u * u, u * v, v * v]);
        a += phi * phi.transpose() * weight;
        b += phi * (h * weight);
    };
    add(Vect::<D>::zeros(), 1.0);
    for_each_within(
        ctx.domain,
        ctx.neighbours,
        &p.position,
        i,
        radius,
        |j, r, r2, _| {
            if p.kind[j] == Kind::Fluid && p.free_surface[j] {
                add(r, (1.0 - r2 / (radius * radius)).powi(2));
                points += 1;
            }
        },
    );
    // Two points more than the fit's unknowns: the three or four particles around a
    // vacancy inside the fluid (flagged by their number density) do not make a surface.
    let unknowns = if D == 2 { 3 } else { TERMS };
    if points < unknowns + 2 {
        return None;
    }
    if D == 2 {
        // The t terms do not exist: pin their coefficients to zero.
        for k in [2, 4, 5] {
            a[(k, k)] = 1.0;
        }
    }
    let x = a.cholesky()?.solve(&b);
    // Coefficients in units of l0: h/l0 = a + b u + c v + d u² + e uv + f v².
    let (hs, ht, hss, hst, htt) = (x[1], x[2], 2.0 * x[3], x[4], 2.0 * x[5]);
    let kappa = -((1.0 + ht * ht) * hss - 2.0 * hs * ht * hst + (1.0 + hs * hs) * htt)
        / (1.0 + hs * hs + ht * ht).powf(1.5);
    Some((kappa / l0).clamp(-1.0 / l0, 1.0 / l0))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::terms::fixture::{L0, lattice};

    /// (position, κ) of the surface particles of the lattice points within `k` spacings of
    /// the origin (per axis) for which `inside` holds.
    fn surface<const D: usize>(k: i64, inside: impl Fn(&Vect<D>) -> bool) -> Vec<(Vect<D>, f64)> {
        let (lat, mut p) = lattice::<D>(k, |x| inside(x).then_some(Kind::Fluid));
        let ctx = lat.ctx(1e-3);
        crate::Numerics::default()
            .free_surface()
            .detect(&ctx, &mut p);
        (0..p.len())
            .filter(|&i| p.free_surface[i])
            .map(|i| (p.position[i], curvature(&ctx, &p, i).unwrap_or(f64::NAN)))
            .collect()
    }

    /// Mean and spread of κR/(D − 1) over the outer surface particles of a lattice disc
    /// (2D) or ball (3D) of radius `r` spacings.
    fn ball<const D: usize>(r: f64) -> (f64, f64) {
        let radius = r * L0;
        let kappas: Vec<f64> = surface::<D>(r.ceil() as i64 + 1, |x| x.norm() <= radius)
            .into_iter()
            .filter(|(x, _)| x.norm() > radius - 1.5 * L0)
            .map(|(_, k)| k * radius / (D - 1) as f64)
            .collect();
        let n = kappas.len() as f64;
        let mean = kappas.iter().sum::<f64>() / n;
        let spread = (kappas.iter().map(|k| (k - mean).powi(2)).sum::<f64>() / n).sqrt();
        (mean, spread)
    }

    #[test]
    fn curvature_of_a_lattice_disc_and_ball() {
        for r in [8.0, 12.0, 16.0] {
            let (mean, spread) = ball::<2>(r);
            println!("2D, R = {r} l0: κR = {mean:.3} ± {spread:.3}");
            assert!((mean - 1.0).abs() < 0.1, "2D R = {r}: κR = {mean}");
        }
        let (mean, spread) = ball::<3>(8.0);
        println!("3D, R = 8 l0: κR/2 = {mean:.3} ± {spread:.3}");
        assert!((mean - 1.0).abs() < 0.1, "3D: κR/2 = {mean}");
    }

    /// The flat faces of a lattice block, away from its edges, have no curvature.
    #[test]
    fn a_flat_surface_has_no_curvature() {
        let faces = surface::<2>(10, |x| x[1] <= 0.0)
            .into_iter()
            .filter(|(x, _)| x[1] > -0.5 * L0 && x[0].abs() < 5.0 * L0);
        let mut count = 0;
        for (x, k) in faces {
            assert!(k.abs() < 1e-9, "κ = {k} at {x:?}");
            count += 1;
        }
        assert_eq!(count, 9);
    }

    #[test]
    fn capillary_time_step() {
        let st = SurfaceTension::new(&[0.072, 0.0], &[1000.0, 1500.0]);
        let dt = st.max_time_step(0.01).unwrap();
        assert!((dt - 0.1 * (1e-6 / (2.0 * std::f64::consts::PI * 7.2e-5)).sqrt()).abs() < 1e-12);
        assert!(
            SurfaceTension::new(&[0.0], &[1000.0])
                .max_time_step(0.01)
                .is_none()
        );
    }
}

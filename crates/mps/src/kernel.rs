//! The MPS weight function and the lattice constants of Koshizuka & Oka (1996).
//!
//! w(r) = re/r − 1 for 0 < r < re, 0 otherwise. The reference number density n0 and the
//! Laplacian coefficient λ = Σ r² w / Σ w are summed over a full cubic lattice of spacing l0,
//! as in Koshizuka & Oka (1996), Nucl. Sci. Eng. 123, 421–434.

/// The MPS weight w(r) = re/r − 1 (zero at and beyond `re`, and for coincident particles).
#[inline(always)]
pub fn weight(r: f64, re: f64) -> f64 {
    if r >= re || r <= 0.0 {
        0.0
    } else {
        re / r - 1.0
    }
}

/// Kernel radii and lattice constants for one particle spacing.
#[derive(Clone, Debug, PartialEq)]
pub struct Kernel {
    /// Particle spacing l0 (m).
    pub spacing_m: f64,
    /// Radius for number density, gradient and divergence (m).
    pub re_n: f64,
    /// Radius for the Laplacian (m).
    pub re_lap: f64,
    /// Reference number density at `re_n`.
    pub n0: f64,
    /// Reference number density at `re_lap`.
    pub n0_lap: f64,
    /// λ = Σ r² w / Σ w at `re_lap` (m²).
    pub lambda: f64,
    /// The shear moment Σ r² w e_x² e_y² at `re_lap` (m², e = r/|r|), which normalises the
    /// stress form of the viscous term ([`Kernel::stress_coefficient`]).
    pub shear_moment_m2: f64,
    /// Neighbour count within `re_n` on the full lattice.
    pub neighbours0: usize,
    pub dim: usize,
}

impl Kernel {
    /// Builds the kernel for spacing `l0` and radii given as multiples of it
    /// (Koshizuka's common choice: 2.1 and 4.0 in 2D; MPS-Basic: 2.1 and 3.1).
    pub fn new(dim: usize, spacing_m: f64, re_n_ratio: f64, re_lap_ratio: f64) -> Self {
        let re_n = re_n_ratio * spacing_m;
        let re_lap = re_lap_ratio * spacing_m;
        let (n0, _, _, neighbours0) = lattice_sums(dim, spacing_m, re_n);
        let (n0_lap, r2w, shear_moment_m2, _) = lattice_sums(dim, spacing_m, re_lap);
        Self {
            spacing_m,
            re_n,
            re_lap,
            n0,
            n0_lap,
            lambda: r2w / n0_lap,
            shear_moment_m2,
            neighbours0,
            dim,
        }
    }

    /// The smaller of the two radii.
    pub fn re_min(&self) -> f64 {
        self.re_n.min(self.re_lap)
    }

    /// The largest radius any operator uses.
    pub fn re_max(&self) -> f64 {
        self.re_n.max(self.re_lap)
    }

    /// Laplacian prefactor 2D/(λ n0): ⟨∇²φ⟩_i = (2D/(λ n0)) Σ_j (φ_j − φ_i) w_ij.
    pub fn laplacian_coefficient(&self) -> f64 {
        2.0 * self.dim as f64 / (self.lambda * self.n0_lap)
    }

    /// Prefactor 2/B of the central (stress) form of the viscous term,
    /// ⟨∇·(2ηD)⟩_i = (2/B) Σ_j η_ij [(u_j − u_i)·e_ij] e_ij w_ij at `re_lap`, with B the
    /// lattice's shear moment: exact for simple shear on the lattice (see
    /// [`crate::terms::viscosity::ViscousForm::Stress`]).
    pub fn stress_coefficient(&self) -> f64 {
        2.0 / self.shear_moment_m2
    }

    /// Gradient and divergence prefactor D/n0.
    pub fn gradient_coefficient(&self) -> f64 {
        self.dim as f64 / self.n0
    }
}

/// (Σ w, Σ r² w, Σ r² w e_x² e_y², count) over the lattice points around the origin,
/// within `re`.
fn lattice_sums(dim: usize, l0: f64, re: f64) -> (f64, f64, f64, usize) {
    let k = (re / l0).ceil() as i64 + 1;
    let range = -k..=k;
    let mut n = 0.0;
    let mut r2w = 0.0;
    let mut shear = 0.0;
    let mut count = 0;
    let mut visit = |offset: &[i64]| {
        let r2: f64 = offset.iter().map(|&o| (o as f64 * l0).powi(2)).sum();
        let w = weight(r2.sqrt(), re);
        if w > 0.0 {
            n += w;
            r2w += r2 * w;
            // r² e_x² e_y² = x² y² / r².
            shear += w * (offset[0] as f64 * l0).powi(2) * (offset[1] as f64 * l0).powi(2) / r2;
            count += 1;
        }
    };
    for i in range.clone() {
        for j in range.clone() {
            if dim == 2 {
                visit(&[i, j]);
            } else {
                for l in range.clone() {
                    visit(&[i, j, l]);
                }
            }
        }
    }
    (n, r2w, shear, count)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weight_is_zero_outside_radius() {
        assert_eq!(weight(2.0, 2.0), 0.0);
        assert_eq!(weight(0.0, 2.0), 0.0);
        assert!((weight(1.0, 2.0) - 1.0).abs() < 1e-15);
    }

    #[test]
    fn lattice_constants_match_known_values() {
        // 2D, re = 2.1 l0: 12 neighbours (4 at 1, 4 at √2, 4 at 2).
        let k = Kernel::new(2, 1.0, 2.1, 2.1);
        assert_eq!(k.neighbours0, 12);
        let expected =
            4.0 * (2.1 - 1.0) + 4.0 * (2.1 / 2f64.sqrt() - 1.0) + 4.0 * (2.1 / 2.0 - 1.0);
        assert!((k.n0 - expected).abs() < 1e-12);
        // 3D, re = 2.1 l0: 6 + 12 + 8 + 6 lattice points within 2.1 (r = 1, √2, √3, 2).
        let k3 = Kernel::new(3, 1.0, 2.1, 2.1);
        assert_eq!(k3.neighbours0, 32);
        // λ scales with l0².
        let a = Kernel::new(3, 1.0, 2.1, 3.1);
        let b = Kernel::new(3, 0.01, 2.1, 3.1);
        assert!((b.lambda / a.lambda - 1e-4).abs() < 1e-12);
        assert!((b.shear_moment_m2 / a.shear_moment_m2 - 1e-4).abs() < 1e-12);
    }

    /// The fourth moment of a cubic lattice is nearly isotropic at re = 3.1 l0: the shear
    /// moment is within 3.5 % of Σ r² w/(D(D + 2)), its isotropic value, in 2D and 3D, so
    /// the stress form's coefficient is close to (D + 2) times the Laplacian's.
    #[test]
    fn shear_moment_is_nearly_isotropic_at_the_laplacian_radius() {
        for dim in [2, 3] {
            let k = Kernel::new(dim, 1.0, 2.1, 3.1);
            let isotropic = k.lambda * k.n0_lap / (dim * (dim + 2)) as f64;
            let ratio = k.shear_moment_m2 / isotropic;
            assert!((ratio - 1.0).abs() < 0.035, "{dim}D: {ratio}");
        }
    }
}

//! Pressure: the pressure Poisson equation (PPE) and the pressure-gradient correction.
//!
//! The PPE is written for several densities, ∇·(∇p/ρ) − α p/Δt² = RHS, with the mixed
//! source term of Tanaka & Masunaga (2010), J. Comput. Phys. 229, 4279–4290:
//!
//! RHS_i = (1 − γ)/Δt ⟨∇·u*⟩_i − γ/Δt² (n*_i − n0)/n0 (the density error limited to
//! ±`max_density_error`),
//!
//! and the weak-compressibility term α p/Δt² of Ikeda et al. (2001). The pair coefficient
//! uses the interface density 2/(ρ_i + ρ_j) (Shakibaeinia & Jin 2012), which keeps the matrix
//! symmetric; free-surface particles are Dirichlet (p = 0) and dummy particles are left out.
//! Two pressure gradients ([`PressureGradient`]):
//! - Koshizuka's minimum-pressure form, ⟨∇p⟩_i = (D/n0) Σ_j (p_j − p̂_i) r_ij/|r_ij|² w_ij,
//!   with p̂_i the least pressure around i. Its repulsion (p_i − p̂_i) Σ r w/r² makes a square
//!   lattice under a pressure gradient shear-unstable (docs/validation.md, hydrostatic tank).
//! - The corrected form, ⟨∇p⟩_i = C_i Σ_j (p_j − p_i) r_ij/|r_ij|² w_ij with
//!   C_i = [Σ_j r_ij r_ijᵀ w_ij/|r_ij|²]⁻¹ (Randles & Libersky 1996; Khayyer & Gotoh 2011),
//!   exact for linear fields on any arrangement. It has no repulsion, so it is used with
//!   particle shifting ([`super::shifting`]), and where particles are compressed
//!   (n > 1.03 n0) half the minimum-pressure repulsion is added.
//!
//! Two wall pressures ([`WallPressure`]): the PPE's own values at the wall particles, or the
//! values extrapolated from the fluid after the solve (Adami, Hu & Adams 2012,
//! J. Comput. Phys. 231, 7057–7075): p_w = Σ_f [p_f + ρ_f g·(x_w − x_f)] w_wf / Σ_f w_wf, for
//! wall and dummy particles alike, negative values kept. With them the corrected gradient sees
//! a linear hydrostatic field through the wall.

use super::Context;
use crate::neighbours::CHUNK;
use crate::operators::{divergence, for_each_within};
use crate::particles::{Kind, Particles};
use crate::solve::{Csr, Pcg, SolveStats, SolverSettings};
use crate::vector::Vect;
use nalgebra::SMatrix;
use rayon::prelude::*;

/// The pressure-gradient operator.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PressureGradient {
    MinimumPressure,
    Corrected,
}

/// Where the wall particles' pressures come from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WallPressure {
    /// The PPE's solution at the wall particles.
    Solved,
    /// Extrapolated from the fluid (Adami et al. 2012), dummies included.
    Extrapolated,
}

/// Settings of the pressure solve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PressureSettings {
    pub gradient: PressureGradient,
    pub wall_pressure: WallPressure,
    /// γ of the mixed source term (0: divergence only; 1: number density only).
    pub source_blend: f64,
    /// α, compressibility (1/Pa): regularises enclosed fluid, adds a small diagonal.
    pub compressibility_per_pa: f64,
    pub solver: SolverSettings,
    /// Set negative pressures to zero after the solve (suppresses tensile clumping).
    pub clamp_negative: bool,
    /// The density error |n* − n0|/n0 the source term acts on is limited to this. The kernel
    /// w = re/r − 1 is singular, so two particles pushed together give an unbounded n* and,
    /// through γ/Δt², an explosive pressure (a slumping Bingham block blew up this way at
    /// Δt = 10 ms); such pair defects are left to the collision treatment.
    pub max_density_error: f64,
}

impl Default for PressureSettings {
    fn default() -> Self {
        Self {
            gradient: PressureGradient::MinimumPressure,
            wall_pressure: WallPressure::Solved,
            source_blend: 0.01,
            compressibility_per_pa: 0.45e-9,
            solver: SolverSettings {
                relative_tolerance: 1e-6,
                max_iterations: 2000,
            },
            clamp_negative: true,
            max_density_error: 0.2,
        }
    }
}

/// The pressure solver with its buffers, kept between steps.
#[derive(Default)]
pub struct PressureSolver {
    pub settings: PressureSettings,
    matrix: Csr,
    pcg: Pcg,
    row_of: Vec<u32>,
    unknowns: Vec<u32>,
    rhs: Vec<f64>,
    solution: Vec<f64>,
}

const NO_ROW: u32 = u32::MAX;

/// With the corrected gradient, particles whose number density exceeds this multiple of n0
/// also get [`COMPRESSION_REPULSION`] times the minimum-pressure repulsion. Measured: without
/// it the 2D dam break blows up at 0.06 s; applied everywhere at 0.5 it spoils the hydrostatic
/// tank (190 % pressure error); with this onset (1.01 or 1.03) both pass.
const COMPRESSION_REPULSION_ONSET: f64 = 1.03;
const COMPRESSION_REPULSION: f64 = 0.5;

impl PressureSolver {
    pub fn new(settings: PressureSettings) -> Self {
        Self {
            settings,
            ..Default::default()
        }
    }

    /// Rows of the last solve.
    pub fn unknowns(&self) -> usize {
        self.unknowns.len()
    }

    /// Assembles and solves the PPE at the predicted state; writes `p.pressure`.
    /// Needs number densities and surface flags of the predicted state.
    pub fn solve<const D: usize>(&mut self, ctx: &Context<D>, p: &mut Particles<D>) -> SolveStats {
        self.number_unknowns(p);
        self.assemble(ctx, p);
        let s = self.settings;
        self.solution.clear();
        self.solution.extend(
            self.unknowns
                .iter()
                .map(|&i| p.pressure[i as usize].max(0.0)),
        );
        let stats = self
            .pcg
            .solve(&self.matrix, &self.rhs, &mut self.solution, s.solver);
        let (row_of, sol) = (&self.row_of, &self.solution);
        p.pressure
            .par_iter_mut()
            .enumerate()
            .with_min_len(CHUNK)
            .for_each(|(i, pi)| {
                let r = row_of[i];
                *pi = if r == NO_ROW { 0.0 } else { sol[r as usize] };
                if s.clamp_negative && *pi < 0.0 {
                    *pi = 0.0;
                }
            });
        if s.wall_pressure == WallPressure::Extrapolated {
            self.extrapolate_walls(ctx, p);
        }
        stats
    }

    /// Adami et al. (2012) wall pressures for every wall and dummy particle.
    fn extrapolate_walls<const D: usize>(&mut self, ctx: &Context<D>, p: &mut Particles<D>) {
        let g = ctx.gravity_m_per_s2;
        let pp = &*p;
        let walls: Vec<f64> = (0..pp.len())
            .into_par_iter()
            .with_min_len(CHUNK)
            .map(|i| {
                if pp.kind[i] == Kind::Fluid {
                    return pp.pressure[i];
                }
                let (mut sum, mut weight) = (0.0, 0.0);
                for_each_within(
                    ctx.domain,
                    ctx.neighbours,
                    &pp.position,
                    i,
                    ctx.kernel.re_lap,
                    |j, r, _, w| {
                        if pp.kind[j] == Kind::Fluid {
                            // r = x_f − x_w; the wall is at x_w = x_f − r.
                            sum += w * (pp.pressure[j] - ctx.density(pp, j) * g.dot(&r));
                            weight += w;
                        }
                    },
                );
                if weight > 0.0 { sum / weight } else { 0.0 }
            })
            .collect();
        p.pressure = walls;
    }

    fn number_unknowns<const D: usize>(&mut self, p: &Particles<D>) {
        self.row_of.clear();
        self.unknowns.clear();
        for i in 0..p.len() {
            if p.kind[i] != Kind::Dummy && !p.free_surface[i] {
                self.row_of.push(self.unknowns.len() as u32);
                self.unknowns.push(i as u32);
            } else {
                self.row_of.push(NO_ROW);
            }
        }
    }

    fn assemble<const D: usize>(&mut self, ctx: &Context<D>, p: &Particles<D>) {
        let k = ctx.kernel;
        let re_lap = k.re_lap;
        let lap = k.laplacian_coefficient();
        let dt = ctx.dt;
        let gamma = self.settings.source_blend;
        let cap = self.settings.max_density_error;
        let shift = self.settings.compressibility_per_pa / (dt * dt);
        let (row_of, unknowns) = (&self.row_of, &self.unknowns);
        self.matrix.assemble(unknowns.len(), |row, cols, vals| {
            let i = unknowns[row] as usize;
            let mut diag = shift;
            let diag_at = cols.len();
            cols.push(row as u32);
            vals.push(0.0);
            for_each_within(
                ctx.domain,
                ctx.neighbours,
                &p.position,
                i,
                re_lap,
                |j, _, _, w| {
                    if p.kind[j] != Kind::Dummy {
                        let a = lap * w / ctx.interface_density(p, i, j);
                        diag += a;
                        if row_of[j] != NO_ROW {
                            cols.push(row_of[j]);
                            vals.push(-a);
                        }
                    }
                },
            );
            vals[diag_at] = diag;
        });
        self.rhs.clear();
        self.rhs
            .par_extend(unknowns.par_iter().with_min_len(CHUNK).map(|&i| {
                let i = i as usize;
                let div = divergence(ctx.domain, k, ctx.neighbours, &p.position, &p.velocity, i);
                let compression = ((p.number_density[i] - k.n0) / k.n0).clamp(-cap, cap);
                -(1.0 - gamma) / dt * div + gamma / (dt * dt) * compression
            }));
    }

    /// Corrects fluid velocities and positions with the chosen pressure gradient:
    /// u += −Δt ∇p/ρ, x += −Δt² ∇p/ρ (`dv` is a work buffer).
    pub fn correct<const D: usize>(
        &self,
        ctx: &Context<D>,
        p: &mut Particles<D>,
        dv: &mut Vec<Vect<D>>,
    ) {
        let re = ctx.kernel.re_n;
        let coef = ctx.kernel.gradient_coefficient();
        dv.clear();
        dv.resize(p.len(), Vect::<D>::zeros());
        let pp = &*p;
        let corrected = self.settings.gradient == PressureGradient::Corrected;
        // Dummy layers complete the number density only (with them in the corrected gradient
        // the hydrostatic tank blows up within 0.01 s).
        let counts = |j: usize| pp.kind[j] != Kind::Dummy;
        // p̂_i: the least pressure of i and its neighbours.
        let min_around = |i: usize| {
            let mut least = pp.pressure[i];
            for_each_within(
                ctx.domain,
                ctx.neighbours,
                &pp.position,
                i,
                re,
                |j, _, _, _| {
                    if counts(j) {
                        least = least.min(pp.pressure[j]);
                    }
                },
            );
            least
        };
        dv.par_iter_mut()
            .enumerate()
            .with_min_len(CHUNK)
            .for_each(|(i, a)| {
                if pp.kind[i] != Kind::Fluid {
                    return;
                }
                let base = if corrected {
                    pp.pressure[i]
                } else {
                    min_around(i)
                };
                // g = Σ (p_j − base) r w/(r² ρ_ij); with the corrected gradient also the
                // moment matrix m and the repulsion direction Σ r w/(r² ρ_ij).
                let mut g = Vect::<D>::zeros();
                let mut m = SMatrix::<f64, D, D>::zeros();
                let mut spread = Vect::<D>::zeros();
                for_each_within(
                    ctx.domain,
                    ctx.neighbours,
                    &pp.position,
                    i,
                    re,
                    |j, r, r2, w| {
                        if counts(j) {
                            let rho = ctx.interface_density(pp, i, j);
                            g += r * ((pp.pressure[j] - base) / r2 * w / rho);
                            if corrected {
                                m += r * r.transpose() * (w / r2);
                                spread += r * (w / r2 / rho);
                            }
                        }
                    },
                );
                if !corrected {
                    g *= coef;
                } else {
                    // A degenerate support (a lone particle) falls back to the plain sum.
                    g = match m.try_inverse() {
                        Some(c) => c * g,
                        None => g * coef,
                    };
                    if pp.number_density[i] > COMPRESSION_REPULSION_ONSET * ctx.kernel.n0 {
                        // Where particles crowd (impacts, splashes landing) the corrected
                        // gradient alone lets them pair up; half the minimum-pressure
                        // repulsion is added there. At rest n stays below the onset, so
                        // hydrostatics are untouched.
                        g += spread
                            * ((pp.pressure[i] - min_around(i)) * COMPRESSION_REPULSION * coef);
                    }
                }
                *a = -g * ctx.dt;
            });
        p.kick(dv, ctx.dt);
    }
}

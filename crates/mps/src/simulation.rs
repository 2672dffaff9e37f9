//! The simulation: its state and the semi-implicit time step ([`Simulation::step`]), a list
//! of phases, each one call to a term ([`crate::terms`]), to a boundary (the nozzles'
//! inflow, the outflow, the bodies' motion: `boundary/`) or to the guard ([`crate::guard`]).
//! The settings are in [`crate::config`].

use crate::bodies::{Body, Loads, Nozzle, Outlet};
use crate::boundary::{inflow, kinematics, outflow};
use crate::config::Corrections;
use crate::guard;
use crate::material::Material;
use crate::neighbours::Neighbours;
use crate::particles::{Kind, Particles};
use crate::solve::SolveStats;
use crate::terms::gravity::Gravity;
use crate::terms::pressure::PressureSolver;
use crate::terms::surface_tension::SurfaceTension;
use crate::terms::viscosity::{ExplicitViscosity, ImplicitViscosity, body_loads, update_viscosity};
use crate::terms::{Context, ExplicitTerm};
use crate::vector::Vect;
use rayon::prelude::*;

pub use crate::config::{Config, ViscosityScheme};
pub use crate::guard::StepError;
pub use state::{State, StateError};

mod state;

fn context<'a, const D: usize>(
    config: &'a Config<D>,
    materials: &'a [Material],
    neighbours: &'a Neighbours<D>,
    dt: f64,
) -> Context<'a, D> {
    Context {
        domain: &config.domain,
        kernel: &config.kernel,
        materials,
        neighbours,
        dt,
        gravity_m_per_s2: config.gravity_m_per_s2,
    }
}

/// Growth of the time step per step during the start-up ramp.
const STARTUP_GROWTH: f64 = 1.05;

/// What one step did.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepReport {
    pub step: u64,
    pub time_s: f64,
    pub dt_s: f64,
    pub pressure: SolveStats,
    pub collisions: usize,
    /// The implicit viscosity solve (its slowest velocity component), if any.
    pub viscosity: Option<SolveStats>,
    pub removed: usize,
    pub max_speed_m_per_s: f64,
    pub neighbour_rebuilds: u32,
}

/// A running MPS simulation.
pub struct Simulation<const D: usize> {
    /// The settings. [`Simulation::new`] builds the viscosity scheme, the pressure solver
    /// (from `pressure`) and the lists of corrections (from `collision`, `pair_repulsion` and
    /// `shifting`) from them: set those before.
    pub config: Config<D>,
    pub particles: Particles<D>,
    pub materials: Vec<Material>,
    /// Moving bodies, indexed by [`Particles::body`]; the caller sets their motion between
    /// steps and reads their loads after each.
    pub bodies: Vec<Body<D>>,
    /// Inflow nozzles; the caller may switch them and change their flow between steps.
    pub nozzles: Vec<Nozzle<D>>,
    /// Outflows; each counts the particles it removed.
    pub outlets: Vec<Outlet<D>>,
    /// Particles emitted by the nozzles so far.
    emitted: usize,
    next_id: u32,
    explicit: Vec<Box<dyn ExplicitTerm<D>>>,
    /// Corrections of the predicted positions, before the number density (collision).
    before_pressure: Corrections<D>,
    /// Corrections after the pressure-gradient correction (pair repulsion, shifting).
    after_pressure: Corrections<D>,
    implicit_viscosity: Option<ImplicitViscosity<D>>,
    /// The Young–Laplace pressure of the free surface, when a material has a surface tension.
    surface_tension: Option<SurfaceTension>,
    /// σκ of each particle this step (empty without surface tension).
    surface_pressure: Vec<f64>,
    pressure: PressureSolver,
    neighbours: Neighbours<D>,
    time_s: f64,
    steps: u64,
    removed: usize,
    max_speed: f64,
    /// The accelerations of the prediction, then the work buffer of the later phases.
    buffer: Vec<Vect<D>>,
    loads: Loads<D>,
}

impl<const D: usize> Simulation<D> {
    /// A simulation with gravity, surface tension when a material has one, the viscosity
    /// scheme of `config` and its corrections (collision before the pressure; pair repulsion,
    /// then shifting, after it).
    pub fn new(config: Config<D>, particles: Particles<D>, materials: Vec<Material>) -> Self {
        let mut explicit: Vec<Box<dyn ExplicitTerm<D>>> = vec![Box::new(Gravity {
            acceleration_m_per_s2: config.gravity_m_per_s2,
        })];
        let surface_tension = materials
            .iter()
            .any(|m| m.surface_tension_n_per_m > 0.0)
            .then(|| {
                let sigma: Vec<f64> = materials
                    .iter()
                    .map(|m| m.surface_tension_n_per_m)
                    .collect();
                let rho: Vec<f64> = materials.iter().map(|m| m.density_kg_per_m3).collect();
                SurfaceTension::new(&sigma, &rho)
            });
        let scheme = match config.viscosity {
            ViscosityScheme::Auto(solver) => {
                let nu = materials
                    .iter()
                    .map(Material::max_kinematic_viscosity_m2_per_s)
                    .fold(0.0, f64::max);
                let limit = ExplicitViscosity::time_step_limit(config.kernel.spacing_m, nu);
                if limit >= config.time.max_step_s && config.smagorinsky.is_none() {
                    ViscosityScheme::Explicit
                } else {
                    ViscosityScheme::Implicit(solver)
                }
            }
            other => other,
        };
        let implicit_viscosity = match scheme {
            ViscosityScheme::Implicit(solver) | ViscosityScheme::Auto(solver) => Some(
                ImplicitViscosity::new(solver, config.viscous_form, config.viscous_warm_start),
            ),
            ViscosityScheme::Explicit => {
                explicit.push(Box::new(ExplicitViscosity {
                    form: config.viscous_form,
                }));
                None
            }
        };
        let next_id = particles.id.iter().max().map_or(0, |m| m + 1);
        let skin = config.neighbour_skin_ratio * config.kernel.spacing_m;
        let neighbours = Neighbours::new(config.kernel.re_min(), config.kernel.re_max(), skin);
        let pressure = PressureSolver::new(config.pressure, config.viscous_form);
        let before_pressure = config.corrections_before_pressure();
        let after_pressure = config.corrections_after_pressure();
        Self {
            config,
            particles,
            materials,
            bodies: Vec::new(),
            nozzles: Vec::new(),
            outlets: Vec::new(),
            emitted: 0,
            next_id,
            explicit,
            before_pressure,
            after_pressure,
            implicit_viscosity,
            surface_tension,
            surface_pressure: Vec::new(),
            pressure,
            neighbours,
            time_s: 0.0,
            steps: 0,
            removed: 0,
            max_speed: 0.0,
            buffer: Vec::new(),
            loads: Loads::default(),
        }
    }

    /// Gives the walls whose particles carry a [`Particles::body`] index their bodies.
    pub fn set_bodies(&mut self, bodies: Vec<Body<D>>) {
        self.bodies = bodies;
    }

    /// Replaces the explicit terms (the defaults are gravity, and viscosity when explicit).
    pub fn set_explicit_terms(&mut self, terms: Vec<Box<dyn ExplicitTerm<D>>>) {
        self.explicit = terms;
    }

    pub fn time_s(&self) -> f64 {
        self.time_s
    }

    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Particles emitted by the nozzles so far.
    pub fn emitted(&self) -> usize {
        self.emitted
    }

    /// Particles removed so far because they left the domain.
    pub fn removed(&self) -> usize {
        self.removed
    }

    /// Neighbour-list rebuilds so far.
    pub fn neighbour_builds(&self) -> u64 {
        self.neighbours.builds()
    }

    fn context(&self, dt: f64) -> Context<'_, D> {
        context(&self.config, &self.materials, &self.neighbours, dt)
    }

    /// The next time step: Courant limit, the terms' own limits and the user maximum.
    pub fn next_time_step(&self) -> f64 {
        let c = &self.config;
        let mut dt = c.time.max_step_s;
        if let Some(first) = c.time.first_step_s {
            dt = dt.min(first * STARTUP_GROWTH.powi(self.steps.min(1_000) as i32));
        }
        let jets = self
            .nozzles
            .iter()
            .filter(|n| n.active)
            .map(|n| n.speed_m_per_s)
            .fold(0.0, f64::max);
        let fastest = self.max_speed.max(jets);
        if fastest > 0.0 {
            dt = dt.min(c.time.courant * c.kernel.spacing_m / fastest);
        }
        let ctx = self.context(dt);
        for t in &self.explicit {
            if let Some(limit) = t.max_time_step(&ctx, &self.particles) {
                dt = dt.min(limit);
            }
        }
        if let Some(limit) = self
            .surface_tension
            .as_ref()
            .and_then(|s| s.max_time_step(c.kernel.spacing_m))
        {
            dt = dt.min(limit);
        }
        dt
    }

    fn ensure_neighbours(&mut self) {
        let p = &self.particles;
        self.neighbours
            .ensure(&self.config.domain, &p.position, &p.kind);
    }

    /// Advances one step towards the time `target_s` (the end of the run, or of a stage),
    /// landing on it without a step much shorter than the others: when the remainder is
    /// under two natural steps it is split in halves. A step cut short by a factor k gives
    /// the PPE's density-error term a velocity kick k times its usual size (it scales as
    /// γ·err·l0/Δt), which is why output times are never landed on (docs/validation.md).
    pub fn step_towards(&mut self, target_s: f64) -> Result<StepReport, StepError> {
        let natural = self.next_time_step();
        let remaining = target_s - self.time_s;
        let dt = if remaining > natural && remaining < 2.0 * natural {
            0.5 * remaining
        } else {
            remaining.min(natural)
        };
        self.step(dt)
    }

    /// Advances one step, of at most `max_dt_s` ([`Simulation::phases`]). Called from
    /// outside the thread pool, the step runs on one of its workers, so that each of its
    /// parallel loops starts inside the pool instead of waking it and waiting: two context
    /// switches a step instead of two a loop (docs/performance.md).
    pub fn step(&mut self, max_dt_s: f64) -> Result<StepReport, StepError> {
        if rayon::current_thread_index().is_some() {
            self.phases(max_dt_s)
        } else {
            rayon::scope(|_| self.phases(max_dt_s))
        }
    }

    /// One step: the phases below, in order.
    fn phases(&mut self, max_dt_s: f64) -> Result<StepReport, StepError> {
        // Time step: the Courant and term limits, capped; one too short means a blow-up.
        let dt = self.next_time_step().min(max_dt_s);
        guard::check_time_step(dt, self.config.time.min_step_s, self.steps, self.time_s)?;
        // Inflow: the active nozzles emit the rows they owe, or drive the fluid in their way.
        self.emit(dt);
        // Every `reorder_every` steps, the particles are sorted by cell, for memory locality.
        self.reorder_if_due();
        // The neighbour list of the prediction (the rebuilds from here on are reported).
        let builds = self.neighbours.builds();
        self.ensure_neighbours();
        // Bodies: their particles take the rigid velocity, which the viscous terms see.
        kinematics::set_body_velocities(&self.bodies, &mut self.particles);
        // Prediction: viscosities, explicit terms, pressure predictor, implicit viscosity.
        let viscosity = self.predict_velocity(dt);
        // The viscous loads on the bodies, from the predicted velocities, before any move.
        self.record_viscous_loads(dt);
        // Motion: the fluid to its predicted positions; bodies, nozzles and outlets rigidly.
        self.advance(dt);
        // Corrections of the predicted state (collision), before the density is measured.
        let collisions = self.correct_before_pressure(dt);
        // Number density and free surface, on a neighbour list brought up to date.
        self.detect_free_surface(dt);
        // Pressure: the Poisson equation (with σκ at the surface in the classic projection).
        let pressure = self.solve_pressure(dt);
        // The pressure loads on the bodies, from the new pressures.
        self.record_pressure_loads(dt);
        // Projection: the pressure-gradient correction of velocities and positions.
        self.correct_pressure(dt);
        // Corrections of the projected state (pair repulsion, then shifting).
        self.correct_after_pressure(dt);
        // The clock: the outflow and the guard see the end of the step.
        self.time_s += dt;
        self.steps += 1;
        // Outflow: periodic axes wrap; fluid out of the domain or in an outlet is removed.
        let removed = self.remove_escaped();
        // Guard: stops on a non-finite state, a runaway or no fluid; keeps the top speed.
        self.check()?;
        Ok(StepReport {
            step: self.steps,
            time_s: self.time_s,
            dt_s: dt,
            pressure,
            collisions,
            viscosity,
            removed,
            max_speed_m_per_s: self.max_speed,
            neighbour_rebuilds: (self.neighbours.builds() - builds) as u32,
        })
    }

    /// Inflow ([`inflow::emit`]); new particles invalidate the neighbour list.
    fn emit(&mut self, dt: f64) {
        let added = inflow::emit(
            &mut self.nozzles,
            &self.bodies,
            &self.materials,
            self.config.kernel.spacing_m,
            &mut self.particles,
            &mut self.next_id,
            dt,
        );
        if added > 0 {
            self.emitted += added;
            self.neighbours.invalidate();
        }
    }

    /// Every `reorder_every` steps (0: never), sorts the particles by cell.
    fn reorder_if_due(&mut self) {
        let every = self.config.reorder_every;
        if every > 0 && self.steps.is_multiple_of(every) {
            self.ensure_neighbours();
            let order = self.neighbours.cell_order().to_vec();
            self.particles.permute(&order);
            self.neighbours.invalidate();
        }
    }

    /// The predicted velocity: the apparent viscosities; the explicit accelerations and the
    /// pressure predictor, u* = u + a Δt for the fluid; then the implicit viscosity solve, if
    /// the scheme is implicit (its statistics).
    fn predict_velocity(&mut self, dt: f64) -> Option<SolveStats> {
        let acc = &mut self.buffer;
        acc.clear();
        acc.resize(self.particles.len(), Vect::<D>::zeros());
        let ctx = context(&self.config, &self.materials, &self.neighbours, dt);
        let c = &self.config;
        update_viscosity(
            &ctx,
            &mut self.particles,
            c.shear_rate_invariant,
            c.smagorinsky,
        );
        for term in &self.explicit {
            term.accelerate(&ctx, &self.particles, acc);
        }
        self.pressure.predict(&ctx, &self.particles, acc);
        let p = &mut self.particles;
        p.velocity
            .par_iter_mut()
            .zip(acc.par_iter().zip(p.kind.par_iter()))
            .for_each(|(u, (a, k))| {
                if *k == Kind::Fluid {
                    *u += a * dt;
                }
            });
        self.implicit_viscosity
            .as_mut()
            .and_then(|v| v.solve(&ctx, p))
    }

    /// The viscous force of the fluid on each body (nothing without bodies).
    fn record_viscous_loads(&mut self, dt: f64) {
        let nb = self.bodies.len();
        if nb == 0 {
            return;
        }
        let ctx = context(&self.config, &self.materials, &self.neighbours, dt);
        self.loads.reset(self.particles.len(), nb);
        let form = self.config.viscous_form;
        body_loads(&ctx, &self.particles, form, &mut self.loads);
        for (b, body) in self.bodies.iter_mut().enumerate() {
            body.viscous_force_n = self.loads.total(b);
        }
    }

    /// Motion ([`kinematics::advance`]).
    fn advance(&mut self, dt: f64) {
        kinematics::advance(
            &mut self.bodies,
            &mut self.nozzles,
            &mut self.outlets,
            &mut self.particles,
            dt,
        );
    }

    /// Applies the corrections before the pressure, in order, each on a neighbour list
    /// brought up to date first; returns the sum of their counts (the collisions).
    fn correct_before_pressure(&mut self, dt: f64) -> usize {
        let mut count = 0;
        for correction in &self.before_pressure {
            let p = &self.particles;
            self.neighbours
                .ensure(&self.config.domain, &p.position, &p.kind);
            let ctx = context(&self.config, &self.materials, &self.neighbours, dt);
            count += correction.apply(&ctx, &mut self.particles, &mut self.buffer);
        }
        count
    }

    /// Number density and free-surface detection, on a neighbour list brought up to date.
    fn detect_free_surface(&mut self, dt: f64) {
        self.ensure_neighbours();
        let ctx = context(&self.config, &self.materials, &self.neighbours, dt);
        self.config.free_surface.detect(&ctx, &mut self.particles);
    }

    /// The pressure Poisson equation. The classic projection takes σκ as the surface
    /// pressure; the incremental scheme does not use it (see [`PressureSolver::solve`]).
    fn solve_pressure(&mut self, dt: f64) -> SolveStats {
        let ctx = context(&self.config, &self.materials, &self.neighbours, dt);
        if let (Some(st), false) = (&self.surface_tension, self.config.pressure.incremental) {
            st.surface_pressures(&ctx, &self.particles, &mut self.surface_pressure);
        }
        self.pressure
            .solve(&ctx, &mut self.particles, &self.surface_pressure)
    }

    /// The pressure force of the fluid on each body (nothing without bodies).
    fn record_pressure_loads(&mut self, dt: f64) {
        let nb = self.bodies.len();
        if nb == 0 {
            return;
        }
        let ctx = context(&self.config, &self.materials, &self.neighbours, dt);
        self.loads.reset(self.particles.len(), nb);
        PressureSolver::body_loads(&ctx, &self.particles, &mut self.loads);
        for (b, body) in self.bodies.iter_mut().enumerate() {
            body.pressure_force_n = self.loads.total(b);
        }
    }

    /// The pressure-gradient correction of the fluid's velocities and positions.
    fn correct_pressure(&mut self, dt: f64) {
        let ctx = context(&self.config, &self.materials, &self.neighbours, dt);
        self.pressure
            .correct(&ctx, &mut self.particles, &mut self.buffer);
    }

    /// Applies the corrections after the pressure, in order, all on the neighbour list of
    /// the pressure solve (it is not brought up to date between them).
    fn correct_after_pressure(&mut self, dt: f64) {
        let ctx = context(&self.config, &self.materials, &self.neighbours, dt);
        for correction in &self.after_pressure {
            correction.apply(&ctx, &mut self.particles, &mut self.buffer);
        }
    }

    /// Outflow ([`outflow::remove_escaped`]); returns how many particles it removed, and
    /// counts those that left the domain.
    fn remove_escaped(&mut self) -> usize {
        let domain = &self.config.domain;
        let removed = outflow::remove_escaped(domain, &mut self.outlets, &mut self.particles);
        self.removed += removed.out_of_domain;
        if removed.total > 0 {
            self.neighbours.invalidate();
        }
        removed.total
    }

    /// The guard ([`guard::check`]); records the largest fluid speed for the next Courant
    /// limit.
    fn check(&mut self) -> Result<(), StepError> {
        let limit = self.config.max_velocity_m_per_s;
        let (step, time_s) = (self.steps, self.time_s);
        self.max_speed = guard::check(&self.particles, &self.nozzles, limit, step, time_s)?;
        Ok(())
    }

    /// Kinetic and potential energy of the fluid (J per metre in 2D, J in 3D), with particle
    /// mass ρ l0^D and potential measured from the domain floor.
    pub fn fluid_energy(&self) -> (f64, f64) {
        let p = &self.particles;
        let vol = self.config.kernel.spacing_m.powi(D as i32);
        let g = self.config.gravity_m_per_s2;
        let (mut kinetic, mut potential) = (0.0, 0.0);
        for i in 0..p.len() {
            if p.kind[i] == Kind::Fluid {
                let m = self.materials[p.material[i] as usize].density_kg_per_m3 * vol;
                kinetic += 0.5 * m * p.velocity[i].norm_squared();
                potential -= m * g.dot(&(p.position[i] - self.config.domain.min));
            }
        }
        (kinetic, potential)
    }
}

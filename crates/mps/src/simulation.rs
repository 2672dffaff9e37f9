//! The simulation: state and the semi-implicit time step. The settings are in
//! [`crate::config`], the blow-up guard in [`crate::guard`].

use crate::bodies::{Body, Loads, NO_BODY, Nozzle, Outlet};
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
    implicit_viscosity: Option<ImplicitViscosity>,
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
    buffer: Vec<Vect<D>>,
    loads: Loads<D>,
}

impl<const D: usize> Simulation<D> {
    /// A simulation with gravity, surface tension when a material has one, and the viscosity
    /// scheme of `config`.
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
                if limit >= config.max_time_step_s && config.smagorinsky.is_none() {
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
        let neighbours = Neighbours::new(config.kernel.re_max(), skin);
        let pressure = PressureSolver::new(config.pressure, config.viscous_form);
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
        let mut dt = c.max_time_step_s;
        if let Some(first) = c.first_time_step_s {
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
            dt = dt.min(c.courant * c.kernel.spacing_m / fastest);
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

    fn ensure_neighbours(&mut self) -> u32 {
        let p = &self.particles;
        self.neighbours
            .ensure(&self.config.domain, &p.position, &p.kind) as u32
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

    /// Advances one step, of at most `max_dt_s`.
    pub fn step(&mut self, max_dt_s: f64) -> Result<StepReport, StepError> {
        let dt = self.next_time_step().min(max_dt_s);
        guard::check_time_step(dt, self.config.min_time_step_s, self.steps, self.time_s)?;
        self.emit(dt);
        let mut rebuilds = 0;
        if self.config.reorder_every > 0 && self.steps.is_multiple_of(self.config.reorder_every) {
            self.reorder_by_cell();
        }
        rebuilds += self.ensure_neighbours();

        // 1. Apparent viscosities, explicit terms, implicit viscosity → predicted velocity,
        //    then predicted position.
        let mut acc = std::mem::take(&mut self.buffer);
        acc.clear();
        acc.resize(self.particles.len(), Vect::<D>::zeros());
        self.set_body_velocities();
        let ctx = context(&self.config, &self.materials, &self.neighbours, dt);
        update_viscosity(
            &ctx,
            &mut self.particles,
            self.config.shear_rate_invariant,
            self.config.smagorinsky,
        );
        for term in &self.explicit {
            term.accelerate(&ctx, &self.particles, &mut acc);
        }
        self.pressure.predict(&ctx, &self.particles, &mut acc);
        let p = &mut self.particles;
        p.velocity
            .par_iter_mut()
            .zip(acc.par_iter().zip(p.kind.par_iter()))
            .for_each(|(u, (a, k))| {
                if *k == Kind::Fluid {
                    *u += a * dt;
                }
            });
        let viscosity = self
            .implicit_viscosity
            .as_mut()
            .and_then(|v| v.solve(&ctx, p));
        let nb = self.bodies.len();
        if nb > 0 {
            self.loads.reset(p.len(), nb);
            body_loads(&ctx, p, self.config.viscous_form, &mut self.loads);
            for (b, body) in self.bodies.iter_mut().enumerate() {
                body.viscous_force_n = self.loads.total(b);
            }
        }
        let bodies = &self.bodies;
        let centres: Vec<Vect<D>> = bodies
            .iter()
            .map(|b| b.centre_m + b.velocity_m_per_s * dt)
            .collect();
        for n in self.nozzles.iter_mut() {
            if let Some(b) = n.body {
                let tip = bodies[b].displace(&(n.position_m + n.direction), dt);
                n.position_m = bodies[b].displace(&n.position_m, dt);
                n.direction = (tip - n.position_m).normalize();
            }
        }
        p.velocity
            .par_iter()
            .zip(p.position.par_iter_mut())
            .zip(p.kind.par_iter().zip(p.body.par_iter()))
            .for_each(|((u, x), (k, b))| {
                if *k == Kind::Fluid {
                    *x += *u * dt;
                } else if *b != NO_BODY {
                    *x = bodies[*b as usize].displace(x, dt);
                }
            });

        // The rotation axes, and the outlets, move with their bodies.
        for o in self.outlets.iter_mut() {
            if let Some(b) = o.body {
                o.shape.translate(&(centres[b] - self.bodies[b].centre_m));
            }
        }
        for (b, c) in self.bodies.iter_mut().zip(centres) {
            b.centre_m = c;
        }

        // 2. Collisions, 3. number density and free surface, 4. pressure.
        rebuilds += self.ensure_neighbours();
        let mut collisions = 0;
        if let Some(col) = self.config.collision {
            let ctx = context(&self.config, &self.materials, &self.neighbours, dt);
            collisions = col.apply(&ctx, &mut self.particles, &mut acc);
        }
        rebuilds += self.ensure_neighbours();
        let ctx = context(&self.config, &self.materials, &self.neighbours, dt);
        self.config.free_surface.detect(&ctx, &mut self.particles);
        // The classic projection takes σκ as the surface pressure; the incremental scheme
        // does not use it (see [`PressureSolver::solve`]).
        if let (Some(st), false) = (&self.surface_tension, self.config.pressure.incremental) {
            st.surface_pressures(&ctx, &self.particles, &mut self.surface_pressure);
        }
        let stats = self
            .pressure
            .solve(&ctx, &mut self.particles, &self.surface_pressure);
        if nb > 0 {
            self.loads.reset(self.particles.len(), nb);
            PressureSolver::body_loads(&ctx, &self.particles, &mut self.loads);
            for (b, body) in self.bodies.iter_mut().enumerate() {
                body.pressure_force_n = self.loads.total(b);
            }
        }
        self.pressure.correct(&ctx, &mut self.particles, &mut acc);
        if let Some(repulsion) = self.config.pair_repulsion {
            repulsion.apply(&ctx, &mut self.particles, &mut acc);
        }
        if let Some(shifting) = self.config.shifting {
            shifting.apply(&ctx, &mut self.particles, &mut acc);
        }
        self.buffer = acc;

        self.time_s += dt;
        self.steps += 1;
        let removed = self.remove_escaped();
        self.check()?;
        Ok(StepReport {
            step: self.steps,
            time_s: self.time_s,
            dt_s: dt,
            pressure: stats,
            collisions,
            viscosity,
            removed,
            max_speed_m_per_s: self.max_speed,
            neighbour_rebuilds: rebuilds,
        })
    }

    /// Emits the rows of particles the active nozzles owe after `dt`, or drives the fluid
    /// in their way (see [`Nozzle`]).
    fn emit(&mut self, dt: f64) {
        let l0 = self.config.kernel.spacing_m;
        let volume = l0.powi(D as i32);
        let before = self.particles.len();
        let clear = 0.9 * l0;
        for n in self.nozzles.iter_mut().filter(|n| n.active) {
            let rho = self.materials[n.material as usize].density_kg_per_m3;
            n.pending_m3 += n.flow_m3_per_s * dt;
            n.impulse_n_s += rho * n.flow_m3_per_s * n.speed_m_per_s * dt;
            let row = n.row(l0);
            let row_volume = row.len() as f64 * volume;
            // Volume and momentum not delivered while the way was shut are not stored beyond
            // two rows' worth: a long-blocked nozzle would otherwise fire a solid burst, a
            // row every 0.9 l0, when it opens (several times the jet's momentum flux). The
            // volume given up is counted.
            let cap = 2.0 * row_volume;
            if n.pending_m3 > cap {
                n.lost_m3 += n.pending_m3 - cap;
                n.pending_m3 = cap;
            }
            n.impulse_n_s = n.impulse_n_s.min(rho * cap * n.speed_m_per_s);
            if n.pending_m3 < row_volume {
                continue;
            }
            let p = &mut self.particles;
            let dir = n.direction;
            let near = |j: usize| {
                row.iter()
                    .any(|x| (p.position[j] - x).norm_squared() < clear * clear)
            };
            let blockers: Vec<usize> = (0..p.len()).into_par_iter().filter(|&j| near(j)).collect();
            // A wall in the way makes the volume wait.
            if blockers.iter().any(|&j| p.kind[j] != Kind::Fluid) {
                continue;
            }
            let carried = n.body.map(|b| &self.bodies[b]);
            let jet = |x: &Vect<D>| {
                let mut u = dir * n.speed_m_per_s;
                if let Some(b) = carried {
                    u += b.velocity_at(x);
                }
                u
            };
            if blockers.is_empty() {
                for x in &row {
                    self.particles.push(Kind::Fluid, n.material, *x);
                    *self.particles.velocity.last_mut().expect("just pushed") = jet(x);
                    // Ids stay unique after removals: new ones continue the count.
                    *self.particles.id.last_mut().expect("just pushed") = self.next_id;
                    self.next_id += 1;
                }
                n.pending_m3 -= row_volume;
                n.impulse_n_s -= rho * row_volume * n.speed_m_per_s;
                continue;
            }
            for j in blockers {
                let mass = self.materials[p.material[j] as usize].density_kg_per_m3 * volume;
                let target = jet(&p.position[j]).dot(&dir);
                let lack = mass * (target - p.velocity[j].dot(&dir));
                let give = lack.min(n.impulse_n_s);
                if give > 0.0 {
                    p.velocity[j] += dir * (give / mass);
                    n.impulse_n_s -= give;
                }
            }
        }
        let added = self.particles.len() - before;
        if added > 0 {
            self.emitted += added;
            self.neighbours.invalidate();
        }
    }

    /// Gives every body particle its body's rigid velocity.
    fn set_body_velocities(&mut self) {
        if self.bodies.is_empty() {
            return;
        }
        let bodies = &self.bodies;
        let p = &mut self.particles;
        p.velocity
            .par_iter_mut()
            .zip(p.position.par_iter().zip(p.body.par_iter()))
            .for_each(|(u, (x, b))| {
                if *b != NO_BODY {
                    *u = bodies[*b as usize].velocity_at(x);
                }
            });
    }

    fn reorder_by_cell(&mut self) {
        self.ensure_neighbours();
        let order = self.neighbours.cell_order().to_vec();
        self.particles.permute(&order);
        self.neighbours.invalidate();
    }

    /// Wraps periodic axes and removes fluid particles that left the domain or entered an
    /// outlet.
    fn remove_escaped(&mut self) -> usize {
        let domain = &self.config.domain;
        if domain.has_periodic_axis() {
            self.particles
                .position
                .par_iter_mut()
                .for_each(|x| domain.wrap(x));
        }
        let p = &self.particles;
        let outlets = &self.outlets;
        // Which outlet takes each particle (usize::MAX: it left the domain; None: it stays).
        let taken: Vec<Option<usize>> = (0..p.len())
            .into_par_iter()
            .map(|i| {
                let x = &p.position[i];
                if !domain.contains(x) {
                    return Some(usize::MAX);
                }
                if p.kind[i] != Kind::Fluid {
                    return None;
                }
                outlets.iter().position(|o| o.shape.contains(x, 0.0))
            })
            .collect();
        let mut keep = Vec::with_capacity(p.len());
        for (i, t) in taken.iter().enumerate() {
            match t {
                None => keep.push(i as u32),
                Some(usize::MAX) => self.removed += 1,
                Some(o) => self.outlets[*o].count(p.material[i]),
            }
        }
        let gone = p.len() - keep.len();
        if gone > 0 {
            self.particles.permute(&keep);
            self.neighbours.invalidate();
        }
        gone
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

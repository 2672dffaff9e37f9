//! The evolving state of a [`Simulation`], which a checkpoint saves and a restart restores,
//! so that a restarted run continues bit for bit. Everything else (the settings, the terms,
//! the solvers' buffers) is rebuilt from the case: the solvers start every step afresh from
//! the particles' fields (the pressure and the viscous velocity are their warm starts).

use super::Simulation;
use crate::bodies::{Body, Nozzle, Outlet};
use crate::neighbours::ListState;
use crate::particles::Particles;
use serde::{Deserialize, Serialize};

/// Everything that changes as a [`Simulation`] runs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct State<const D: usize> {
    pub particles: Particles<D>,
    pub bodies: Vec<Body<D>>,
    /// The nozzles with their bookkeeping (pending volume and impulse, volume given up).
    pub nozzles: Vec<Nozzle<D>>,
    pub outlets: Vec<Outlet<D>>,
    emitted: usize,
    next_id: u32,
    time_s: f64,
    steps: u64,
    removed: usize,
    /// The largest fluid speed of the last step, which sets the next Courant limit.
    max_speed: f64,
    neighbours: ListState<D>,
}

/// A [`State`] that does not fit the simulation it is given to.
#[derive(Debug, thiserror::Error, PartialEq)]
#[error("the saved state does not fit this simulation: {0}")]
pub struct StateError(String);

impl<const D: usize> Simulation<D> {
    /// The state to save (a copy).
    pub fn state(&self) -> State<D> {
        State {
            particles: self.particles.clone(),
            bodies: self.bodies.clone(),
            nozzles: self.nozzles.clone(),
            outlets: self.outlets.clone(),
            emitted: self.emitted,
            next_id: self.next_id,
            time_s: self.time_s,
            steps: self.steps,
            removed: self.removed,
            max_speed: self.max_speed,
            neighbours: self.neighbours.state(),
        }
    }

    /// Replaces the state by a saved one, from a simulation built the same way; refuses one
    /// whose bodies, nozzles, outlets or materials do not match this simulation's.
    pub fn restore(&mut self, state: State<D>) -> Result<(), StateError> {
        let counts = [
            ("bodies", state.bodies.len(), self.bodies.len()),
            ("nozzles", state.nozzles.len(), self.nozzles.len()),
            ("outlets", state.outlets.len(), self.outlets.len()),
        ];
        if let Some((what, saved, here)) = counts.iter().find(|(_, a, b)| a != b) {
            return Err(StateError(format!("{saved} {what} saved, {here} here")));
        }
        let materials = self.materials.len();
        let p = &state.particles;
        let lengths = [
            p.kind.len(),
            p.material.len(),
            p.position.len(),
            p.velocity.len(),
            p.pressure.len(),
            p.number_density.len(),
            p.free_surface.len(),
            p.wall_distance_m.len(),
            p.viscosity_pa_s.len(),
            p.shear_rate_per_s.len(),
            p.body.len(),
            p.viscous_velocity.len(),
        ];
        if lengths.iter().any(|&n| n != p.id.len()) {
            return Err(StateError("the particle arrays differ in length".into()));
        }
        if p.material.iter().any(|&m| m as usize >= materials) {
            return Err(StateError(format!(
                "a particle of material {} where there are {materials}",
                p.material.iter().max().unwrap_or(&0)
            )));
        }
        let kinds = state.particles.kind.clone();
        self.neighbours
            .restore(&self.config.domain, &kinds, state.neighbours);
        self.particles = state.particles;
        self.bodies = state.bodies;
        self.nozzles = state.nozzles;
        self.outlets = state.outlets;
        self.emitted = state.emitted;
        self.next_id = state.next_id;
        self.time_s = state.time_s;
        self.steps = state.steps;
        self.removed = state.removed;
        self.max_speed = state.max_speed;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Config;
    use crate::domain::Domain;
    use crate::geometry::{Region, Role, Shape, fill};
    use crate::material::Material;
    use crate::particles::NO_BODY;
    use crate::vector::Vect;

    /// A water column in a tank with a nozzle spraying into it: 2D, l0 = 20 mm.
    fn sim() -> Simulation<2> {
        let v = |x: f64, y: f64| Vect::<2>::new(x, y);
        let domain = Domain::new(v(-0.1, -0.1), v(0.5, 0.5));
        let mut config = Config::new(domain.clone(), 0.02);
        // Steps set by the Courant limit, so that the fastest speed carries over.
        config.time.max_step_s = 0.01;
        let tank = Shape::Tank {
            inner_min: v(0.0, 0.0),
            inner_max: v(0.4, 0.4),
            open_top: true,
        };
        let water = Shape::Box {
            min: v(0.0, 0.0),
            max: v(0.2, 0.2),
        };
        let regions = [(tank, Role::Wall), (water, Role::Fluid)].map(|(shape, role)| Region {
            shape,
            role,
            material: 0,
            body: NO_BODY,
        });
        let re_max = config.kernel.re_max();
        let particles = fill(&domain, 0.02, re_max, &regions).unwrap();
        let water = Material::newtonian("water", 1000.0, 1e-3);
        let mut sim = Simulation::new(config, particles, vec![water]);
        sim.nozzles.push(Nozzle {
            material: 0,
            body: None,
            position_m: v(0.3, 0.3),
            direction: v(0.0, -1.0),
            speed_m_per_s: 1.0,
            flow_m3_per_s: 0.02,
            across: 1,
            pending_m3: 0.0,
            impulse_n_s: 0.0,
            lost_m3: 0.0,
            active: true,
        });
        sim
    }

    fn run(sim: &mut Simulation<2>, steps: usize) {
        for _ in 0..steps {
            sim.step(f64::INFINITY).unwrap();
        }
    }

    /// A simulation restored from the state of another, saved between steps (including a
    /// step whose neighbour list is still valid), continues bit for bit as the other does:
    /// its state prints the same (Debug prints every f64 exactly).
    #[test]
    fn a_restored_simulation_continues_bit_for_bit() {
        let mut a = sim();
        run(&mut a, 37);
        let saved = a.state();
        run(&mut a, 40);
        let mut b = sim();
        b.restore(saved).unwrap();
        run(&mut b, 40);
        assert!(a.emitted() > 0);
        assert_eq!(format!("{:?}", a.state()), format!("{:?}", b.state()));
    }

    /// A state with another number of nozzles is refused, naming them.
    #[test]
    fn a_state_of_another_simulation_is_refused() {
        let mut saved = sim().state();
        saved.nozzles.clear();
        let e = sim().restore(saved).unwrap_err();
        assert_eq!(
            e.to_string(),
            "the saved state does not fit this simulation: 0 nozzles saved, 1 here"
        );
    }
}

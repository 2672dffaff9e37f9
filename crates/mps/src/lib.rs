//! `mps` — a Moving Particle Semi-implicit engine (Koshizuka & Oka 1996), generic over the
//! dimension (`D = 2` or `D = 3`).
//!
//! The engine knows particles, materials, walls and the equations of incompressible flow; it
//! knows nothing of jet grouting. One time step ([`Simulation::step`]) is a short list of
//! replaceable terms, each in its own file under [`terms`]:
//!
//! 1. explicit accelerations ([`terms::ExplicitTerm`]: gravity, viscosity) → predicted velocity
//!    and position,
//! 2. corrections of the predicted state ([`terms::Correction`]): collision treatment
//!    against clumping ([`terms::collision`]),
//! 3. number density and free-surface detection ([`terms::free_surface`]),
//! 4. pressure Poisson equation and pressure-gradient correction ([`terms::pressure`]),
//! 5. corrections of the projected state, when switched on: pair repulsion
//!    ([`terms::repulsion`]), then shifting ([`terms::shifting`]).
//!
//! Around them the step lets the nozzles emit, moves the bodies and what they carry, removes
//! the fluid that left through an outlet or out of the domain, and checks for a blow-up
//! ([`guard`]). The settings of a run are a [`Config`] ([`config`]), made from one [`Numerics`]
//! ([`settings`]), of which the named [`Scheme`]s are presets.
//!
//! Conventions: SI units throughout; the last axis is vertical (y in 2D, z in 3D).

pub mod bodies;
pub(crate) mod boundary;
pub mod config;
pub mod domain;
pub mod geometry;
pub mod guard;
pub mod io;
pub mod kernel;
pub mod material;
pub mod mesh;
pub mod neighbours;
pub mod operators;
pub mod particles;
pub mod rheology;
pub mod settings;
pub mod simulation;
pub mod solve;
pub mod terms;
pub mod vector;

pub use bodies::{Body, NO_BODY};
pub use config::Config;
pub use domain::Domain;
pub use guard::StepError;
pub use kernel::Kernel;
pub use material::Material;
pub use particles::{Kind, Particles};
pub use rheology::{Rheology, RheologyError, ShearRateInvariant};
pub use settings::{Numerics, Scheme, TimeStepping};
pub use simulation::{Simulation, State, StepReport};
pub use vector::Vect;

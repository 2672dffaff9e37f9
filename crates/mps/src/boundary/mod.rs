//! The open and moving boundaries of the time step, outside the physics of the fluid: the
//! nozzles' inflow ([`inflow`]), the outflow through outlets and out of the domain
//! ([`outflow`]), and the prescribed motion of the bodies and of what they carry
//! ([`kinematics`]). Each is a free function of the pieces of state it needs.

pub(crate) mod inflow;
pub(crate) mod kinematics;
pub(crate) mod outflow;

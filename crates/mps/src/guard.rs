//! The blow-up guard: why a run stops ([`StepError`]) and the checks of each step that stop
//! it.

use crate::bodies::Nozzle;
use crate::particles::{Kind, Particles};
use crate::vector::Vect;
use rayon::prelude::*;

/// Why a run stopped.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum StepError {
    #[error(
        "the run blew up at step {step} (t = {time_s:.6} s): particle {id} has a non-finite {what}"
    )]
    NonFinite {
        step: u64,
        time_s: f64,
        id: u32,
        what: &'static str,
    },
    #[error(
        "the run blew up at step {step} (t = {time_s:.6} s): particle {id} reached {speed_m_per_s:.3e} m/s, above the limit of {limit_m_per_s} m/s"
    )]
    Runaway {
        step: u64,
        time_s: f64,
        id: u32,
        speed_m_per_s: f64,
        limit_m_per_s: f64,
    },
    #[error(
        "the run blew up at step {step} (t = {time_s:.6} s): the time step fell to {dt_s:.3e} s, below the minimum {min_s:.3e} s"
    )]
    TimeStepTooSmall {
        step: u64,
        time_s: f64,
        dt_s: f64,
        min_s: f64,
    },
    #[error("no fluid particle is left at step {step} (t = {time_s:.6} s)")]
    NoFluid { step: u64, time_s: f64 },
}

/// A step shorter than `min_s` means the run has blown up.
pub(crate) fn check_time_step(
    dt_s: f64,
    min_s: f64,
    step: u64,
    time_s: f64,
) -> Result<(), StepError> {
    if dt_s < min_s {
        return Err(StepError::TimeStepTooSmall {
            step,
            time_s,
            dt_s,
            min_s,
        });
    }
    Ok(())
}

/// The guard after a step: no non-finite state, no fluid particle faster than
/// `limit_m_per_s`, some fluid left (or an active nozzle about to emit it). Returns the
/// largest fluid speed, for the next Courant limit.
pub(crate) fn check<const D: usize>(
    p: &Particles<D>,
    nozzles: &[Nozzle<D>],
    limit_m_per_s: f64,
    step: u64,
    time_s: f64,
) -> Result<f64, StepError> {
    let worst = (0..p.len())
        .into_par_iter()
        .filter(|&i| p.kind[i] == Kind::Fluid)
        .map(|i| (p.velocity[i].norm(), i))
        .reduce(
            || (-1.0, usize::MAX),
            |a, b| if b.0 > a.0 || b.0.is_nan() { b } else { a },
        );
    if worst.1 == usize::MAX {
        // Before an active nozzle's first row there is legitimately no fluid.
        if nozzles.iter().any(|n| n.active) {
            return Ok(0.0);
        }
        return Err(StepError::NoFluid { step, time_s });
    }
    let id = p.id[worst.1];
    let bad = |v: &Vect<D>| !v.iter().all(|x| x.is_finite());
    let broken =
        |i: usize| bad(&p.position[i]) || bad(&p.velocity[i]) || !p.pressure[i].is_finite();
    if let Some(i) = (0..p.len()).into_par_iter().find_first(|&i| broken(i)) {
        let what = if p.pressure[i].is_finite() {
            "position or velocity"
        } else {
            "pressure"
        };
        return Err(StepError::NonFinite {
            step,
            time_s,
            id: p.id[i],
            what,
        });
    }
    if worst.0 > limit_m_per_s {
        return Err(StepError::Runaway {
            step,
            time_s,
            id,
            speed_m_per_s: worst.0,
            limit_m_per_s,
        });
    }
    Ok(worst.0)
}

//! The `[reduction]` table: applied to the case as read, then checked against the ground.

use super::CaseError;
use super::checker::Checker;
use super::raw::RawReduction;
use crate::model::{Case, Reduction, rod_jets};
use crate::reduction::MIN_DYNAMIC_PRESSURE_OVER_YIELD;
use mps::Rheology;
use toml::Spanned;

/// Reads `[reduction]`, applies it, and checks that the reduced grout jets can still cut
/// the ground (see [`crate::reduction`]).
pub(super) fn read_reduction(
    c: &Checker,
    r: &Spanned<RawReduction>,
    case: &mut Case,
) -> Result<(), CaseError> {
    let factor = |key: &str, f: &Option<Spanned<f64>>| match f {
        None => Ok(1.0),
        Some(v) if *v.get_ref() >= 1.0 && v.get_ref().is_finite() => Ok(*v.get_ref()),
        Some(v) => c.err(
            key,
            v.span(),
            format!("must be a number ≥ 1 (1: faithful), got {}", v.get_ref()),
        ),
    };
    let reduction = Reduction {
        jet_factor: factor("reduction.jet", &r.get_ref().jet)?,
        time_factor: factor("reduction.time", &r.get_ref().time)?,
    };
    reduction.apply(case);
    let Some(col) = &case.column else {
        return Ok(());
    };
    let Rheology::Bingham {
        yield_stress_pa, ..
    } = case.materials[col.ground].rheology
    else {
        return Ok(());
    };
    let jets: Vec<(usize, f64)> = rod_jets(&case.stages, &case.nozzles, col.body)
        .map(|j| (j.material, j.speed_m_per_s))
        .collect();
    let span = r.get_ref().jet.as_ref().map_or(r.span(), |j| j.span());
    for (material, speed) in jets {
        let m = &case.materials[material];
        let dynamic_pa = 0.5 * m.density_kg_per_m3 * speed * speed;
        let limit =
            |ratio: f64| reduction.jet_factor * (dynamic_pa / (ratio * yield_stress_pa)).sqrt();
        let what = format!(
            "reduction.jet = {}: the reduced {} jet ({speed:.2} m/s, ρv²/2 = {:.1} kPa)",
            reduction.jet_factor,
            m.name,
            dynamic_pa / 1e3
        );
        if dynamic_pa <= yield_stress_pa {
            return c.err(
                "reduction.jet",
                span,
                format!(
                    "{what} cannot cut the ground (yield value {:.1} kPa); use at most {:.1}",
                    yield_stress_pa / 1e3,
                    limit(1.0)
                ),
            );
        }
        if dynamic_pa < MIN_DYNAMIC_PRESSURE_OVER_YIELD * yield_stress_pa {
            let warning = format!(
                "{}: {what} is under {MIN_DYNAMIC_PRESSURE_OVER_YIELD} times the ground's yield value ({:.1} kPa): its potential core is more than half its reach, where the reduction is not exact; at most {:.1} keeps it",
                c.name,
                yield_stress_pa / 1e3,
                limit(MIN_DYNAMIC_PRESSURE_OVER_YIELD)
            );
            if !case.warnings.contains(&warning) {
                case.warnings.push(warning);
            }
        }
    }
    Ok(())
}

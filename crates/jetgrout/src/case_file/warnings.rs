//! Warnings: legal but doubtful settings, for the user to read (the CLI prints them).

use crate::model::{Case, MaterialSpec};
use mps::Rheology;
use mps::settings::PressureScheme;
use mps::terms::pressure::PressureGradient;

/// Above this yield parameter the guideline finds that soil does not keep its shape.
pub const YIELD_PARAMETER_WARNING: f64 = 1e-3;

/// A Bingham material whose yield parameter is above [`YIELD_PARAMETER_WARNING`].
pub(super) fn yield_parameter_warnings(
    source_name: &str,
    materials: &[MaterialSpec],
) -> Vec<String> {
    materials
        .iter()
        .filter_map(|m| match m.rheology {
            Rheology::Bingham {
                yield_parameter, ..
            } if yield_parameter > YIELD_PARAMETER_WARNING => Some(format!(
                "{source_name}: materials.{}.yield_parameter = {yield_parameter:e} is above {YIELD_PARAMETER_WARNING:e}; the guideline finds that soil does not keep its shape there",
                m.name
            )),
            _ => None,
        })
        .collect()
}

/// Surface tension set in the case file where the pressure solver does not apply it: with
/// the incremental scheme, or with the minimum-pressure gradient. A library material named
/// by a region (`set_in_file` false for it) carries its own surface tension, which the user
/// did not set, so it is not warned about (docs/reliability.md).
pub(super) fn surface_tension_warning(
    source_name: &str,
    case: &Case,
    set_in_file: impl Fn(&str) -> bool,
) -> Option<String> {
    let m = case
        .materials
        .iter()
        .find(|m| m.surface_tension_n_per_m > 0.0 && set_in_file(&m.name))?;
    let why = if case.numerics.pressure_scheme == PressureScheme::Incremental {
        "the incremental pressure scheme does not apply it"
    } else if case.numerics.pressure_gradient != PressureGradient::Corrected {
        "the minimum-pressure gradient cannot pull a surface in"
    } else {
        return None;
    };
    Some(format!(
        "{source_name}: materials.{}.surface_tension is set, but {why}: surface tension needs numerics.pressure_gradient = \"corrected\" and the classic pressure scheme",
        m.name
    ))
}

//! Warnings: legal but doubtful settings, for the user to read (the CLI prints them).

use crate::model::MaterialSpec;
use mps::Rheology;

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

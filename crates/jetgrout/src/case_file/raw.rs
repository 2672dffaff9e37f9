//! The TOML schema of a case file: what serde reads, spans kept for the messages.

use crate::units::Quantity;
use serde::Deserialize;
use std::collections::BTreeMap;
use toml::Spanned;

pub(super) type Q = Spanned<Quantity>;

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub(super) struct RawCase {
    pub(super) name: Option<String>,
    pub(super) description: Option<String>,
    pub(super) dimension: Spanned<u8>,
    pub(super) spacing: Q,
    pub(super) end_time: Q,
    pub(super) gravity: Option<Spanned<Vec<Quantity>>>,
    pub(super) domain: RawDomain,
    /// Read into [`mps::TimeStepping`] (`settings`).
    #[serde(default)]
    pub(super) time: super::settings::RawSettings,
    /// Read key by key into [`mps::Numerics`] over a scheme's values (`settings`).
    #[serde(default)]
    pub(super) numerics: super::settings::RawSettings,
    #[serde(default)]
    pub(super) output: RawOutput,
    #[serde(default)]
    pub(super) materials: BTreeMap<String, RawMaterial>,
    #[serde(rename = "region")]
    pub(super) regions: Spanned<Vec<Spanned<RawRegion>>>,
    #[serde(rename = "nozzle", default)]
    pub(super) nozzles: Vec<Spanned<RawNozzle>>,
    #[serde(rename = "body", default)]
    pub(super) bodies: Vec<Spanned<RawBody>>,
    #[serde(rename = "stage", default)]
    pub(super) stages: Vec<Spanned<RawStage>>,
    pub(super) column: Option<Spanned<RawColumn>>,
    pub(super) reduction: Option<Spanned<RawReduction>>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub(super) struct RawReduction {
    pub(super) jet: Option<Spanned<f64>>,
    pub(super) time: Option<Spanned<f64>>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub(super) struct RawColumn {
    pub(super) ground: Spanned<String>,
    pub(super) grout: Spanned<Vec<String>>,
    pub(super) body: Spanned<String>,
    pub(super) rod_radius: Q,
    pub(super) plane: Option<Spanned<String>>,
    pub(super) surface: Option<Q>,
    pub(super) mixing_distance: Option<Q>,
    pub(super) grout_fraction: Option<Q>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub(super) struct RawDomain {
    pub(super) min: Spanned<Vec<Quantity>>,
    pub(super) max: Spanned<Vec<Quantity>>,
    pub(super) periodic: Option<Vec<bool>>,
}

#[derive(Deserialize, Debug, Default)]
#[serde(deny_unknown_fields)]
pub(super) struct RawOutput {
    pub(super) vtk_every: Option<Q>,
    pub(super) csv_every: Option<Q>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub(super) struct RawMaterial {
    pub(super) density: Q,
    pub(super) viscosity: Option<Q>,
    pub(super) yield_stress: Option<Q>,
    pub(super) plastic_viscosity: Option<Q>,
    pub(super) yield_parameter: Option<Spanned<f64>>,
    pub(super) critical_shear_rate: Option<Q>,
    pub(super) surface_tension: Option<Q>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub(super) struct RawRegion {
    pub(super) kind: Spanned<String>,
    pub(super) shape: Option<Spanned<String>>,
    pub(super) material: Option<Spanned<String>>,
    pub(super) min: Option<Spanned<Vec<Quantity>>>,
    pub(super) centre: Option<Spanned<Vec<Quantity>>>,
    pub(super) max: Option<Spanned<Vec<Quantity>>>,
    pub(super) base: Option<Spanned<Vec<Quantity>>>,
    pub(super) axis: Option<Spanned<Vec<f64>>>,
    pub(super) radius: Option<Q>,
    pub(super) height: Option<Q>,
    pub(super) open_top: Option<bool>,
    pub(super) body: Option<Spanned<String>>,
    pub(super) file: Option<Spanned<String>>,
    pub(super) unit: Option<Spanned<String>>,
    pub(super) offset: Option<Spanned<Vec<Quantity>>>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub(super) struct RawNozzle {
    pub(super) material: Spanned<String>,
    pub(super) position: Spanned<Vec<Quantity>>,
    pub(super) direction: Spanned<Vec<f64>>,
    pub(super) diameter: Q,
    pub(super) speed: Option<Q>,
    pub(super) pressure: Option<Q>,
    pub(super) flow: Option<Q>,
    pub(super) start: Option<Q>,
    pub(super) end: Option<Q>,
    pub(super) body: Option<Spanned<String>>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub(super) struct RawStage {
    pub(super) name: Option<String>,
    pub(super) duration: Q,
    pub(super) body: Spanned<String>,
    pub(super) vertical_speed: Option<Q>,
    pub(super) rotation: Option<Q>,
    pub(super) material: Option<Spanned<String>>,
    pub(super) pressure: Option<Q>,
    pub(super) flow: Option<Q>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub(super) struct RawBody {
    pub(super) name: Spanned<String>,
    pub(super) centre: Spanned<Vec<Quantity>>,
    pub(super) velocity: Option<Spanned<Vec<Quantity>>>,
    pub(super) rotation: Option<Q>,
}

//! The frame of a case: dimension, spacing, end time, gravity and domain; `[time]`,
//! `[numerics]` and `[output]`.

use super::CaseError;
use super::checker::Checker;
use super::raw::{RawCase, RawOutput};
use crate::model::{MaterialSpec, Numerics, Scheme};
use crate::units::{Dimension, Quantity};
use mps::TimeStepping;
use mps::settings::SettingError;
use serde::Serialize;
use serde::de::DeserializeOwned;
use std::collections::BTreeMap;
use toml::Spanned;

/// The top-level keys and `[domain]`, in SI.
pub(super) struct Domain {
    pub(super) dimension: usize,
    pub(super) spacing_m: f64,
    pub(super) end_time_s: f64,
    pub(super) gravity_m_per_s2: Vec<f64>,
    pub(super) domain_min: Vec<f64>,
    pub(super) domain_max: Vec<f64>,
    pub(super) periodic: Vec<bool>,
}

/// Reads `dimension`, `spacing`, `end_time`, `gravity` and `[domain]`.
pub(super) fn read_domain(c: &Checker, raw: &RawCase) -> Result<Domain, CaseError> {
    let dimension = *raw.dimension.get_ref() as usize;
    if dimension != 2 && dimension != 3 {
        return c.err(
            "dimension",
            raw.dimension.span(),
            format!("must be 2 or 3, got {dimension}"),
        );
    }
    let spacing_m = c.positive("spacing", &raw.spacing, Dimension::Length)?;
    let end_time_s = c.positive("end_time", &raw.end_time, Dimension::Time)?;
    let gravity_m_per_s2 = match &raw.gravity {
        Some(g) => c.vector("gravity", g, dimension, Dimension::Acceleration)?,
        None => (0..dimension)
            .map(|a| if a == dimension - 1 { -9.81 } else { 0.0 })
            .collect(),
    };
    let domain_min = c.vector("domain.min", &raw.domain.min, dimension, Dimension::Length)?;
    let domain_max = c.vector("domain.max", &raw.domain.max, dimension, Dimension::Length)?;
    if let Some(a) = (0..dimension).find(|&a| domain_max[a] <= domain_min[a]) {
        return c.err(
            "domain.max",
            raw.domain.max.span(),
            format!(
                "component {a} must exceed domain.min ({} ≤ {})",
                domain_max[a], domain_min[a]
            ),
        );
    }
    let periodic = raw
        .domain
        .periodic
        .clone()
        .unwrap_or_else(|| vec![false; dimension]);
    if periodic.len() != dimension {
        return c.err(
            "domain.periodic",
            raw.domain.min.span(),
            format!("needs {dimension} entries"),
        );
    }
    Ok(Domain {
        dimension,
        spacing_m,
        end_time_s,
        gravity_m_per_s2,
        domain_min,
        domain_max,
        periodic,
    })
}

/// A section of engine settings as the case file gives it: each key's value and where.
pub(super) type RawSettings = BTreeMap<String, Spanned<toml::Value>>;

/// The `[time]` keys and their units (all of them carry units, the Courant number none).
const TIME_KEYS: [(&str, Dimension); 4] = [
    ("max_step", Dimension::Time),
    ("min_step", Dimension::Time),
    ("first_step", Dimension::Time),
    ("courant", Dimension::Dimensionless),
];

/// The `[numerics]` keys that carry units, with their dimensions; every other key is a plain
/// number, a word or a switch, read by serde as the engine's [`Numerics`] declares it.
const NUMERICS_UNIT_KEYS: [(&str, Dimension); 2] = [
    ("compressibility", Dimension::Compressibility),
    ("max_velocity", Dimension::Velocity),
];

/// Reads `[time]` into the engine's [`TimeStepping`], over its defaults.
pub(super) fn read_time(c: &Checker, raw: &RawSettings) -> Result<TimeStepping, CaseError> {
    let time = overlay(c, "time", raw, TimeStepping::default(), &TIME_KEYS)?;
    time.check().or_else(|e| setting_error(c, "time", raw, e))?;
    Ok(time)
}

/// `[numerics]` as read: the scheme, its values with the case's keys over them, and those
/// keys (in alphabetical order).
pub(super) struct ReadNumerics {
    pub(super) scheme: Scheme,
    pub(super) numerics: Numerics,
    pub(super) overrides: Vec<String>,
}

/// Reads `[numerics]`: the scheme it names (or the one the materials call for), then the
/// other keys into the engine's [`Numerics`] over the scheme's values, checked against the
/// engine's ranges.
pub(super) fn read_numerics(
    c: &Checker,
    raw: &RawSettings,
    materials: &[MaterialSpec],
) -> Result<ReadNumerics, CaseError> {
    let scheme = match raw.get("scheme") {
        None => Scheme::for_rheologies(materials.iter().map(|m| &m.rheology)),
        Some(v) => match v.get_ref().as_str().and_then(Scheme::from_name) {
            Some(s) => s,
            None => {
                return c.err(
                    "numerics.scheme",
                    v.span(),
                    format!(
                        "{} is not a scheme (use one of: {})",
                        v.get_ref(),
                        Scheme::names()
                    ),
                );
            }
        },
    };
    let mut keys = raw.clone();
    keys.remove("scheme");
    let numerics = overlay(c, "numerics", &keys, scheme.numerics(), &NUMERICS_UNIT_KEYS)?;
    numerics
        .check()
        .or_else(|e| setting_error(c, "numerics", raw, e))?;
    // A coefficient of a term the settings switch off would be silently inert.
    for (key, needs) in numerics.inert_keys() {
        if let Some(v) = raw.get(key) {
            return c.err(
                &format!("numerics.{key}"),
                v.span(),
                format!("applies with {needs} only, which this case's numerics do not set"),
            );
        }
    }
    Ok(ReadNumerics {
        scheme,
        numerics,
        overrides: keys.into_keys().collect(),
    })
}

/// A scheme's every setting as a `[numerics]` section a case file can take as it is (SI
/// numbers; the keys its PPE source or switches leave inert are left out, since a case file
/// may not set them).
pub fn scheme_section(scheme: Scheme) -> String {
    let numerics = scheme.numerics();
    let mut table = toml::Table::try_from(&numerics).expect("engine settings serialise");
    for (key, _) in numerics.inert_keys() {
        table.remove(key);
    }
    let mut out = format!(
        "# Every [numerics] setting of the {0} scheme, in SI (docs/case-file.md).\n[numerics]\nscheme = \"{0}\"\n",
        scheme.name()
    );
    for (key, value) in table {
        // Rust's shortest round-trip form (4.5e-10, not 0.00000000045) is valid TOML.
        let value = match value {
            toml::Value::Float(f) => format!("{f:?}"),
            other => other.to_string(),
        };
        out.push_str(&format!("{key} = {value}\n"));
    }
    out
}

/// Lays the keys of `[section]` over `preset` and deserialises the result into the engine's
/// settings type `T`. Keys in `units` are converted to SI first; each key is deserialised
/// alone before they are put together, so that an error names the key it is about.
fn overlay<T: Serialize + DeserializeOwned>(
    c: &Checker,
    section: &str,
    raw: &RawSettings,
    preset: T,
    units: &[(&str, Dimension)],
) -> Result<T, CaseError> {
    let mut table = toml::Table::try_from(preset).expect("engine settings serialise");
    for (key, spanned) in raw {
        let name = format!("{section}.{key}");
        let error = |message: String| c.err::<T>(&name, spanned.span(), message);
        let mut value = spanned.get_ref().clone();
        if let Some((_, dim)) = units.iter().find(|(k, _)| k == key) {
            let q: Quantity = match value.try_into() {
                Ok(q) => q,
                Err(e) => return error(e.message().to_string()),
            };
            value = toml::Value::Float(c.q(&name, &Spanned::new(spanned.span(), q), *dim)?);
        }
        let alone = toml::Table::from_iter([(key.clone(), value.clone())]);
        if let Err(e) = toml::Value::Table(alone).try_into::<T>() {
            return error(e.message().to_string());
        }
        table.insert(key.clone(), value);
    }
    Ok(toml::Value::Table(table)
        .try_into()
        .expect("every key was read alone"))
}

/// An engine range check's error, at the key's line; a default the file does not set (a
/// `min_step` above a `max_step` the file lowers) is said to be one.
fn setting_error<T>(
    c: &Checker,
    section: &str,
    raw: &RawSettings,
    e: SettingError,
) -> Result<T, CaseError> {
    let key = format!("{section}.{}", e.key);
    match raw.get(e.key) {
        Some(v) => c.err(&key, v.span(), e.message),
        None => c.err(
            &key,
            0..0,
            format!("{} (the default; set it in [{section}])", e.message),
        ),
    }
}

/// Reads `[output]`: the VTK and CSV frame intervals (s).
pub(super) fn read_output(
    c: &Checker,
    o: &RawOutput,
) -> Result<(Option<f64>, Option<f64>), CaseError> {
    let vtk_every_s = o
        .vtk_every
        .as_ref()
        .map(|q| c.positive("output.vtk_every", q, Dimension::Time))
        .transpose()?;
    let csv_every_s = o
        .csv_every
        .as_ref()
        .map(|q| c.positive("output.csv_every", q, Dimension::Time))
        .transpose()?;
    Ok((vtk_every_s, csv_every_s))
}

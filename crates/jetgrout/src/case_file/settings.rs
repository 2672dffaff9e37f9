//! The frame of a case: dimension, spacing, end time, gravity and domain; `[time]`,
//! `[numerics]` and `[output]`.

use super::CaseError;
use super::checker::Checker;
use super::raw::{RawCase, RawOutput, RawTime};
use crate::model::{MaterialSpec, Numerics, Scheme};
use crate::units::{Dimension, Quantity};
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

/// The time-step limits of `[time]`, in s.
pub(super) struct Steps {
    pub(super) max_time_step_s: f64,
    pub(super) min_time_step_s: f64,
    pub(super) first_time_step_s: Option<f64>,
    pub(super) courant: f64,
}

/// Reads `[time]`: the step limits, the start-up ramp and the Courant number.
pub(super) fn read_time(c: &Checker, t: &RawTime) -> Result<Steps, CaseError> {
    let max_time_step_s = c.opt(
        "time.max_step",
        &t.max_step,
        Dimension::Time,
        1e-3,
        1e-12,
        10.0,
    )?;
    let min_time_step_s = c.opt(
        "time.min_step",
        &t.min_step,
        Dimension::Time,
        1e-9,
        0.0,
        max_time_step_s,
    )?;
    let first_time_step_s = t
        .first_step
        .as_ref()
        .map(|_| {
            c.opt(
                "time.first_step",
                &t.first_step,
                Dimension::Time,
                0.0,
                min_time_step_s,
                max_time_step_s,
            )
        })
        .transpose()?;
    let courant = c.opt(
        "time.courant",
        &t.courant,
        Dimension::Dimensionless,
        0.2,
        1e-4,
        1.0,
    )?;
    Ok(Steps {
        max_time_step_s,
        min_time_step_s,
        first_time_step_s,
        courant,
    })
}

/// The `[numerics]` keys that carry units, with their dimensions; every other key is a plain
/// number, a word or a switch, read by serde as the engine's [`Numerics`] declares it.
const QUANTITY_KEYS: [(&str, Dimension); 2] = [
    ("compressibility", Dimension::Compressibility),
    ("max_velocity", Dimension::Velocity),
];

/// `[numerics]` as read: the scheme, its values with the case's keys over them, and those
/// keys (in alphabetical order).
pub(super) struct ReadNumerics {
    pub(super) scheme: Scheme,
    pub(super) numerics: Numerics,
    pub(super) overrides: Vec<String>,
}

/// Reads `[numerics]`: the scheme it names (or the one the materials call for), then each
/// other key deserialised into the engine's [`Numerics`] over the scheme's values and
/// checked against the engine's ranges.
pub(super) fn read_numerics(
    c: &Checker,
    raw: &BTreeMap<String, Spanned<toml::Value>>,
    materials: &[MaterialSpec],
) -> Result<ReadNumerics, CaseError> {
    let scheme = match raw.get("scheme") {
        None => Scheme::for_rheologies(materials.iter().map(|m| &m.rheology)),
        Some(v) => match v.get_ref().as_str().and_then(Scheme::from_name) {
            Some(s) => s,
            None => {
                let names: Vec<&str> = Scheme::ALL.iter().map(|s| s.name()).collect();
                return c.err(
                    "numerics.scheme",
                    v.span(),
                    format!(
                        "{} is not a scheme (use one of: {})",
                        v.get_ref(),
                        names.join(", ")
                    ),
                );
            }
        },
    };
    let mut table = toml::Table::try_from(scheme.numerics()).expect("a scheme serialises");
    let overrides: Vec<String> = raw.keys().filter(|k| *k != "scheme").cloned().collect();
    for key in &overrides {
        let spanned = &raw[key];
        let mut value = spanned.get_ref().clone();
        if let Some((_, dim)) = QUANTITY_KEYS.iter().find(|(k, _)| k == key) {
            let q: Quantity = value
                .clone()
                .try_into()
                .map_err(|e: toml::de::Error| invalid(c, key, spanned, e.message().to_string()))?;
            value = toml::Value::Float(c.q(
                &format!("numerics.{key}"),
                &Spanned::new(spanned.span(), q),
                *dim,
            )?);
        }
        // Each key alone over the defaults, so that an error names the key it is about.
        let alone = toml::Table::from_iter([(key.clone(), value.clone())]);
        if let Err(e) = toml::Value::Table(alone).try_into::<Numerics>() {
            return Err(invalid(c, key, spanned, e.message().to_string()));
        }
        table.insert(key.clone(), value);
    }
    let numerics: Numerics = toml::Value::Table(table)
        .try_into()
        .expect("every key was read alone");
    let span_of = |key: &str| raw.get(key).map_or(0..0, |v| v.span());
    if let Err(e) = numerics.check() {
        return c.err(&format!("numerics.{}", e.key), span_of(e.key), e.message);
    }
    // Each source has its own coefficient; the other one's would be silently inert.
    let inert = numerics.inert_source_key();
    if raw.contains_key(inert) {
        let source = match inert {
            "source_blend" => "\"mixed\"",
            _ => "\"number-density\"",
        };
        return c.err(
            &format!("numerics.{inert}"),
            span_of(inert),
            format!(
                "applies to ppe_source = {source} only, and this case's PPE source is the other one"
            ),
        );
    }
    Ok(ReadNumerics {
        scheme,
        numerics,
        overrides,
    })
}

fn invalid(c: &Checker, key: &str, v: &Spanned<toml::Value>, message: String) -> CaseError {
    c.err::<()>(&format!("numerics.{key}"), v.span(), message)
        .unwrap_err()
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

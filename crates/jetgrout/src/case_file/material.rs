//! `[materials.NAME]` tables, and material names looked up in the case or the library.

use super::CaseError;
use super::checker::Checker;
use super::raw::RawMaterial;
use crate::library;
use crate::model::MaterialSpec;
use crate::units::Dimension;
use mps::Rheology;
use std::collections::BTreeMap;
use toml::Spanned;

/// Reads every `[materials.NAME]` table, in name order.
pub(super) fn read_materials(
    c: &Checker,
    raw: &BTreeMap<String, RawMaterial>,
) -> Result<Vec<MaterialSpec>, CaseError> {
    let mut materials = Vec::new();
    for (name, m) in raw {
        materials.push(read_material(c, name, m)?);
    }
    Ok(materials)
}

/// A `[materials.NAME]` table: Newtonian with `viscosity`, or Bingham bi-viscosity with
/// `yield_stress`, `plastic_viscosity` and one of `yield_parameter`, `critical_shear_rate`.
fn read_material(c: &Checker, name: &str, m: &RawMaterial) -> Result<MaterialSpec, CaseError> {
    let key = |f: &str| format!("materials.{name}.{f}");
    let density = c.positive(&key("density"), &m.density, Dimension::Density)?;
    let surface_tension = match &m.surface_tension {
        Some(q) => c.q(&key("surface_tension"), q, Dimension::SurfaceTension)?,
        None => 0.0,
    };
    if surface_tension < 0.0 {
        let span = m.surface_tension.as_ref().map_or(0..0, |q| q.span());
        return c.err(&key("surface_tension"), span, "must not be negative");
    }
    let rheology = match (&m.yield_stress, &m.plastic_viscosity) {
        (None, None) => {
            for (field, given) in [
                (
                    "yield_parameter",
                    m.yield_parameter.as_ref().map(|q| q.span()),
                ),
                (
                    "critical_shear_rate",
                    m.critical_shear_rate.as_ref().map(|q| q.span()),
                ),
            ] {
                if let Some(span) = given {
                    return c.err(
                        &key(field),
                        span,
                        "needs yield_stress and plastic_viscosity (a Bingham material)",
                    );
                }
            }
            let viscosity_pa_s = match &m.viscosity {
                Some(q) => c.positive(&key("viscosity"), q, Dimension::Viscosity)?,
                None => 0.0,
            };
            Rheology::Newtonian { viscosity_pa_s }
        }
        (Some(tau), Some(eta)) => {
            if let Some(v) = &m.viscosity {
                return c.err(
                    &key("viscosity"),
                    v.span(),
                    "a Bingham material takes plastic_viscosity, not viscosity",
                );
            }
            let tau_pa = c.positive(&key("yield_stress"), tau, Dimension::Pressure)?;
            let eta_pa_s = c.positive(&key("plastic_viscosity"), eta, Dimension::Viscosity)?;
            let law = match (&m.yield_parameter, &m.critical_shear_rate) {
                (Some(cy), None) => Rheology::bingham(tau_pa, eta_pa_s, *cy.get_ref())
                    .map_err(|e| (key("yield_parameter"), cy.span(), e)),
                (None, Some(rate)) => {
                    let rate_per_s =
                        c.positive(&key("critical_shear_rate"), rate, Dimension::Rate)?;
                    Rheology::bingham_from_critical_shear_rate(tau_pa, eta_pa_s, rate_per_s)
                        .map_err(|e| (key("critical_shear_rate"), rate.span(), e))
                }
                (Some(cy), Some(_)) => {
                    return c.err(
                        &key("yield_parameter"),
                        cy.span(),
                        "give yield_parameter or critical_shear_rate, not both (Eq. 8 links them)",
                    );
                }
                (None, None) => {
                    return c.err(
                        &key("yield_stress"),
                        tau.span(),
                        "a Bingham material needs yield_parameter or critical_shear_rate",
                    );
                }
            };
            match law {
                Ok(l) => l,
                Err((k, span, e)) => return c.err(&k, span, e.to_string()),
            }
        }
        (Some(tau), None) => {
            return c.err(
                &key("yield_stress"),
                tau.span(),
                "needs plastic_viscosity too",
            );
        }
        (None, Some(eta)) => {
            return c.err(
                &key("plastic_viscosity"),
                eta.span(),
                "needs yield_stress too",
            );
        }
    };
    Ok(MaterialSpec {
        name: name.to_string(),
        density_kg_per_m3: density,
        rheology,
        surface_tension_n_per_m: surface_tension,
    })
}

/// The index of the material `name` names: defined in the case, or taken from the library
/// (and then added to `materials`).
pub(super) fn material_index(
    c: &Checker,
    key: &str,
    name: &Spanned<String>,
    materials: &mut Vec<MaterialSpec>,
) -> Result<usize, CaseError> {
    if let Some(m) = materials.iter().position(|m| &m.name == name.get_ref()) {
        return Ok(m);
    }
    if let Some(m) = library::find(name.get_ref()) {
        materials.push(m);
        return Ok(materials.len() - 1);
    }
    let known: Vec<&str> = materials.iter().map(|m| m.name.as_str()).collect();
    c.err(
        key,
        name.span(),
        format!(
            "unknown material \"{}\" (defined: {}; library: {})",
            name.get_ref(),
            if known.is_empty() {
                "none".into()
            } else {
                known.join(", ")
            },
            library::names().join(", ")
        ),
    )
}

//! `[[body]]`, `[[nozzle]]` and `[[stage]]` tables: what moves, what sprays, and the schedule.

use super::CaseError;
use super::checker::Checker;
use super::material::material_index;
use super::raw::{RawBody, RawNozzle, RawStage};
use crate::model::{BodySpec, MaterialSpec, NozzleSpec, SpraySpec, StageSpec};
use crate::units::Dimension;
use toml::Spanned;

/// Reads every `[[body]]`; names must be unique.
pub(super) fn read_bodies(
    c: &Checker,
    raw: &[Spanned<RawBody>],
    dimension: usize,
) -> Result<Vec<BodySpec>, CaseError> {
    let mut bodies: Vec<BodySpec> = Vec::new();
    for (k, b) in raw.iter().enumerate() {
        let key = |f: &str| format!("body[{k}].{f}");
        let r = b.get_ref();
        if bodies.iter().any(|o| &o.name == r.name.get_ref()) {
            return c.err(&key("name"), r.name.span(), "names a body twice");
        }
        bodies.push(BodySpec {
            name: r.name.get_ref().clone(),
            centre_m: c.vector(&key("centre"), &r.centre, dimension, Dimension::Length)?,
            velocity_m_per_s: match &r.velocity {
                Some(v) => c.vector(&key("velocity"), v, dimension, Dimension::Velocity)?,
                None => vec![0.0; dimension],
            },
            angular_velocity_rad_per_s: match &r.rotation {
                Some(q) => c.q(&key("rotation"), q, Dimension::AngularVelocity)?,
                None => 0.0,
            },
        });
    }
    Ok(bodies)
}

/// The index of the body `name` names, if any.
pub(super) fn body_index(
    c: &Checker,
    bodies: &[BodySpec],
    key: &str,
    name: &Option<Spanned<String>>,
) -> Result<Option<usize>, CaseError> {
    match name {
        None => Ok(None),
        Some(n) => match bodies.iter().position(|b| &b.name == n.get_ref()) {
            Some(i) => Ok(Some(i)),
            None => c.err(
                key,
                n.span(),
                format!("no [[body]] is named \"{}\"", n.get_ref()),
            ),
        },
    }
}

/// Reads every `[[nozzle]]`, with the body it is mounted on.
pub(super) fn read_nozzles(
    c: &Checker,
    raw: &[Spanned<RawNozzle>],
    dimension: usize,
    end_time_s: f64,
    bodies: &[BodySpec],
    materials: &mut Vec<MaterialSpec>,
) -> Result<Vec<NozzleSpec>, CaseError> {
    let mut nozzles = Vec::new();
    for (k, r) in raw.iter().enumerate() {
        let mut n = read_nozzle(c, k, r, dimension, end_time_s, materials)?;
        n.body = body_index(c, bodies, &format!("nozzle[{k}].body"), &r.get_ref().body)?;
        nozzles.push(n);
    }
    Ok(nozzles)
}

fn read_nozzle(
    c: &Checker,
    k: usize,
    r: &Spanned<RawNozzle>,
    dim: usize,
    end_time_s: f64,
    materials: &mut Vec<MaterialSpec>,
) -> Result<NozzleSpec, CaseError> {
    let key = |f: &str| format!("nozzle[{k}].{f}");
    let span = r.span();
    let r = r.get_ref();
    let material = material_index(c, &key("material"), &r.material, materials)?;
    let position_m = c.vector(&key("position"), &r.position, dim, Dimension::Length)?;
    let d = r.direction.get_ref();
    let norm = d.iter().map(|x| x * x).sum::<f64>().sqrt();
    if d.len() != dim || !(norm > 0.0 && norm.is_finite()) {
        return c.err(
            &key("direction"),
            r.direction.span(),
            format!("needs {dim} components, not all zero"),
        );
    }
    let direction = d.iter().map(|x| x / norm).collect();
    let diameter_m = c.positive(&key("diameter"), &r.diameter, Dimension::Length)?;
    let rho = materials[material].density_kg_per_m3;
    let speed_m_per_s = match (&r.speed, &r.pressure) {
        (Some(v), None) => c.positive(&key("speed"), v, Dimension::Velocity)?,
        (None, Some(p)) => {
            (2.0 * c.positive(&key("pressure"), p, Dimension::Pressure)? / rho).sqrt()
        }
        _ => return c.err(&key("speed"), span, "give either speed or pressure"),
    };
    let area = if dim == 2 {
        diameter_m
    } else {
        std::f64::consts::PI * diameter_m * diameter_m / 4.0
    };
    let flow_m3_per_s = match &r.flow {
        Some(q) => c.positive(&key("flow"), q, Dimension::FlowRate)?,
        None => area * speed_m_per_s,
    };
    let start_s = c.opt(
        &key("start"),
        &r.start,
        Dimension::Time,
        0.0,
        0.0,
        end_time_s,
    )?;
    let end_s = c.opt(
        &key("end"),
        &r.end,
        Dimension::Time,
        end_time_s,
        start_s,
        f64::INFINITY,
    )?;
    Ok(NozzleSpec {
        material,
        position_m,
        direction,
        diameter_m,
        speed_m_per_s,
        flow_m3_per_s,
        start_s,
        end_s,
        body: None,
    })
}

/// Reads every `[[stage]]`: a spraying stage names material, pressure and flow, and its body
/// must carry a nozzle.
pub(super) fn read_stages(
    c: &Checker,
    raw: &[Spanned<RawStage>],
    bodies: &[BodySpec],
    nozzles: &[NozzleSpec],
    materials: &mut Vec<MaterialSpec>,
) -> Result<Vec<StageSpec>, CaseError> {
    let mut stages = Vec::new();
    for (k, st) in raw.iter().enumerate() {
        let key = |f: &str| format!("stage[{k}].{f}");
        let r = st.get_ref();
        let body = body_index(c, bodies, &key("body"), &Some(r.body.clone()))?.expect("named");
        let spray = match (&r.material, &r.pressure, &r.flow) {
            (None, None, None) => None,
            (Some(m), Some(p), Some(q)) => {
                let material = material_index(c, &key("material"), m, materials)?;
                let rho = materials[material].density_kg_per_m3;
                let pressure = c.positive(&key("pressure"), p, Dimension::Pressure)?;
                Some(SpraySpec {
                    material,
                    speed_m_per_s: (2.0 * pressure / rho).sqrt(),
                    flow_m3_per_s: c.positive(&key("flow"), q, Dimension::FlowRate)?,
                })
            }
            _ => {
                return c.err(
                    &key("material"),
                    st.span(),
                    "a spraying stage needs material, pressure and flow (a dry stage none)",
                );
            }
        };
        if spray.is_some() && !nozzles.iter().any(|n| n.body == Some(body)) {
            return c.err(
                &key("body"),
                r.body.span(),
                format!("body \"{}\" has no nozzle to spray from", r.body.get_ref()),
            );
        }
        stages.push(StageSpec {
            name: r.name.clone().unwrap_or_else(|| format!("stage {k}")),
            duration_s: c.positive(&key("duration"), &r.duration, Dimension::Time)?,
            body,
            vertical_speed_m_per_s: match &r.vertical_speed {
                Some(q) => c.q(&key("vertical_speed"), q, Dimension::Velocity)?,
                None => 0.0,
            },
            angular_velocity_rad_per_s: match &r.rotation {
                Some(q) => c.q(&key("rotation"), q, Dimension::AngularVelocity)?,
                None => 0.0,
            },
            spray,
        });
    }
    Ok(stages)
}

/// A spraying stage must move its body. Checked after `[column]`, whose errors come first.
pub(super) fn check_motion(
    c: &Checker,
    raw: &[Spanned<RawStage>],
    stages: &[StageSpec],
) -> Result<(), CaseError> {
    for (k, st) in stages.iter().enumerate() {
        if st.spray.is_some()
            && st.vertical_speed_m_per_s == 0.0
            && st.angular_velocity_rad_per_s == 0.0
        {
            return c.err(
                &format!("stage[{k}].vertical_speed"),
                raw[k].span(),
                "a spraying stage needs motion: a vertical speed or a rotation (both are zero)",
            );
        }
    }
    Ok(())
}

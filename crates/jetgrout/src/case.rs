//! Case files (TOML): reading, unit conversion and checks, with errors that name the key and
//! its line. See docs/case-file.md for every key.

use crate::library;
use crate::model::{
    BodySpec, Case, ColumnSpec, MaterialSpec, NozzleSpec, Numerics, Plane, Reduction, Region,
    RegionKind, RegionShape, SpraySpec, StageSpec,
};
use crate::reduction::MIN_DYNAMIC_PRESSURE_OVER_YIELD;
use crate::units::{Dimension, Quantity, to_si};
use mps::Rheology;
use mps::mesh::TriangleMesh;
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::Path;
use std::sync::Arc;
use toml::Spanned;

/// A case-file error: one message naming the key (and line where known).
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum CaseError {
    #[error("cannot read case file {path}: {reason}")]
    Read { path: String, reason: String },
    #[error("{source_name}: {message}")]
    Syntax {
        source_name: String,
        message: String,
    },
    #[error("{source_name}:{line}: `{key}`: {message}")]
    Invalid {
        source_name: String,
        key: String,
        line: usize,
        message: String,
    },
}

type Q = Spanned<Quantity>;

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct RawCase {
    name: Option<String>,
    description: Option<String>,
    dimension: Spanned<u8>,
    spacing: Q,
    end_time: Q,
    gravity: Option<Spanned<Vec<Quantity>>>,
    domain: RawDomain,
    #[serde(default)]
    time: RawTime,
    #[serde(default)]
    numerics: RawNumerics,
    #[serde(default)]
    output: RawOutput,
    #[serde(default)]
    materials: BTreeMap<String, RawMaterial>,
    #[serde(rename = "region")]
    regions: Spanned<Vec<Spanned<RawRegion>>>,
    #[serde(rename = "nozzle", default)]
    nozzles: Vec<Spanned<RawNozzle>>,
    #[serde(rename = "body", default)]
    bodies: Vec<Spanned<RawBody>>,
    #[serde(rename = "stage", default)]
    stages: Vec<Spanned<RawStage>>,
    column: Option<Spanned<RawColumn>>,
    reduction: Option<Spanned<RawReduction>>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct RawReduction {
    jet: Option<Spanned<f64>>,
    time: Option<Spanned<f64>>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct RawColumn {
    ground: Spanned<String>,
    grout: Spanned<Vec<String>>,
    body: Spanned<String>,
    rod_radius: Q,
    plane: Option<Spanned<String>>,
    surface: Option<Q>,
    mixing_distance: Option<Q>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct RawDomain {
    min: Spanned<Vec<Quantity>>,
    max: Spanned<Vec<Quantity>>,
    periodic: Option<Vec<bool>>,
}

#[derive(Deserialize, Debug, Default)]
#[serde(deny_unknown_fields)]
struct RawTime {
    max_step: Option<Q>,
    min_step: Option<Q>,
    first_step: Option<Q>,
    courant: Option<Q>,
}

#[derive(Deserialize, Debug, Default)]
#[serde(deny_unknown_fields)]
struct RawNumerics {
    re_number_density: Option<Q>,
    re_laplacian: Option<Q>,
    source_blend: Option<Q>,
    max_density_error: Option<Q>,
    compressibility: Option<Q>,
    ppe_tolerance: Option<Q>,
    ppe_max_iterations: Option<Spanned<u32>>,
    clamp_negative_pressure: Option<bool>,
    pressure_gradient: Option<Spanned<String>>,
    wall_pressure: Option<Spanned<String>>,
    pressure_scheme: Option<Spanned<String>>,
    viscous_form: Option<Spanned<String>>,
    smagorinsky: Option<Q>,
    shifting: Option<Q>,
    pair_repulsion: Option<Q>,
    collision: Option<bool>,
    collision_distance: Option<Q>,
    restitution: Option<Q>,
    surface_number_density_ratio: Option<Q>,
    surface_neighbour_ratio: Option<Q>,
    neighbour_skin: Option<Q>,
    reorder_every: Option<u32>,
    max_velocity: Option<Q>,
}

#[derive(Deserialize, Debug, Default)]
#[serde(deny_unknown_fields)]
struct RawOutput {
    vtk_every: Option<Q>,
    csv_every: Option<Q>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct RawMaterial {
    density: Q,
    viscosity: Option<Q>,
    yield_stress: Option<Q>,
    plastic_viscosity: Option<Q>,
    yield_parameter: Option<Spanned<f64>>,
    critical_shear_rate: Option<Q>,
    surface_tension: Option<Q>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct RawRegion {
    kind: Spanned<String>,
    shape: Option<Spanned<String>>,
    material: Option<Spanned<String>>,
    min: Option<Spanned<Vec<Quantity>>>,
    centre: Option<Spanned<Vec<Quantity>>>,
    max: Option<Spanned<Vec<Quantity>>>,
    base: Option<Spanned<Vec<Quantity>>>,
    axis: Option<Spanned<Vec<f64>>>,
    radius: Option<Q>,
    height: Option<Q>,
    open_top: Option<bool>,
    body: Option<Spanned<String>>,
    file: Option<Spanned<String>>,
    unit: Option<Spanned<String>>,
    offset: Option<Spanned<Vec<Quantity>>>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct RawStage {
    name: Option<String>,
    duration: Q,
    body: Spanned<String>,
    vertical_speed: Option<Q>,
    rotation: Option<Q>,
    material: Option<Spanned<String>>,
    pressure: Option<Q>,
    flow: Option<Q>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct RawBody {
    name: Spanned<String>,
    centre: Spanned<Vec<Quantity>>,
    velocity: Option<Spanned<Vec<Quantity>>>,
    rotation: Option<Q>,
}

/// Above this yield parameter the guideline finds that soil does not keep its shape.
pub const YIELD_PARAMETER_WARNING: f64 = 1e-3;

struct Checker<'a> {
    source: &'a str,
    name: &'a str,
}

impl Checker<'_> {
    fn line(&self, span: std::ops::Range<usize>) -> usize {
        self.source[..span.start.min(self.source.len())]
            .matches('\n')
            .count()
            + 1
    }

    fn err<T>(
        &self,
        key: &str,
        span: std::ops::Range<usize>,
        message: impl Into<String>,
    ) -> Result<T, CaseError> {
        Err(CaseError::Invalid {
            source_name: self.name.into(),
            key: key.into(),
            line: self.line(span),
            message: message.into(),
        })
    }

    fn q(&self, key: &str, q: &Q, dim: Dimension) -> Result<f64, CaseError> {
        match to_si(q.get_ref(), dim) {
            Ok(v) if v.is_finite() => Ok(v),
            Ok(v) => self.err(key, q.span(), format!("{v} is not a finite number")),
            Err(m) => self.err(key, q.span(), m),
        }
    }

    fn positive(&self, key: &str, q: &Q, dim: Dimension) -> Result<f64, CaseError> {
        let v = self.q(key, q, dim)?;
        if v > 0.0 {
            Ok(v)
        } else {
            self.err(key, q.span(), format!("must be positive, got {v}"))
        }
    }

    /// A setting spelled as one of two words: `false` for `words.0`, `true` for `words.1`.
    fn either(
        &self,
        key: &str,
        value: &Option<Spanned<String>>,
        words: (&str, &str),
        default: bool,
        what: &str,
    ) -> Result<bool, CaseError> {
        let Some(v) = value else { return Ok(default) };
        match v.get_ref().as_str() {
            w if w == words.0 => Ok(false),
            w if w == words.1 => Ok(true),
            other => self.err(
                key,
                v.span(),
                format!(
                    "\"{other}\" is not {what} (use \"{}\" or \"{}\")",
                    words.0, words.1
                ),
            ),
        }
    }

    fn opt(
        &self,
        key: &str,
        q: &Option<Q>,
        dim: Dimension,
        default: f64,
        lo: f64,
        hi: f64,
    ) -> Result<f64, CaseError> {
        let Some(q) = q else { return Ok(default) };
        let v = self.q(key, q, dim)?;
        if v < lo || v > hi {
            self.err(
                key,
                q.span(),
                format!("{v} is outside the allowed range [{lo}, {hi}]"),
            )
        } else {
            Ok(v)
        }
    }

    fn vector(
        &self,
        key: &str,
        v: &Spanned<Vec<Quantity>>,
        dim: usize,
        unit: Dimension,
    ) -> Result<Vec<f64>, CaseError> {
        if v.get_ref().len() != dim {
            return self.err(
                key,
                v.span(),
                format!(
                    "needs {dim} components for a {dim}D case, got {}",
                    v.get_ref().len()
                ),
            );
        }
        v.get_ref()
            .iter()
            .map(|q| match to_si(q, unit) {
                Ok(x) if x.is_finite() => Ok(x),
                Ok(x) => self.err(key, v.span(), format!("{x} is not finite")),
                Err(m) => self.err(key, v.span(), m),
            })
            .collect()
    }
}

impl Case {
    /// Reads a case file from disk.
    pub fn from_file(path: &std::path::Path) -> Result<Case, CaseError> {
        let text = std::fs::read_to_string(path).map_err(|e| CaseError::Read {
            path: path.display().to_string(),
            reason: e.to_string(),
        })?;
        Case::from_toml(&text, &path.display().to_string())
    }

    /// Parses and checks case text; `source_name` appears in error messages.
    pub fn from_toml(text: &str, source_name: &str) -> Result<Case, CaseError> {
        let raw: RawCase = toml::from_str(text).map_err(|e| CaseError::Syntax {
            source_name: source_name.into(),
            message: e.to_string().trim_end().replace('\n', "\n  "),
        })?;
        let c = Checker {
            source: text,
            name: source_name,
        };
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
        let t = &raw.time;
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
        let n = &raw.numerics;
        let d = Numerics::default();
        let re_number_density = c.opt(
            "numerics.re_number_density",
            &n.re_number_density,
            Dimension::Dimensionless,
            d.re_number_density,
            1.5,
            5.0,
        )?;
        let numerics = Numerics {
            re_number_density,
            re_laplacian: c.opt(
                "numerics.re_laplacian",
                &n.re_laplacian,
                Dimension::Dimensionless,
                d.re_laplacian,
                1.5,
                6.0,
            )?,
            source_blend: c.opt(
                "numerics.source_blend",
                &n.source_blend,
                Dimension::Dimensionless,
                d.source_blend,
                0.0,
                1.0,
            )?,
            max_density_error: c.opt(
                "numerics.max_density_error",
                &n.max_density_error,
                Dimension::Dimensionless,
                d.max_density_error,
                1e-6,
                1e6,
            )?,
            compressibility_per_pa: c.opt(
                "numerics.compressibility",
                &n.compressibility,
                Dimension::Compressibility,
                d.compressibility_per_pa,
                0.0,
                1e-3,
            )?,
            ppe_tolerance: c.opt(
                "numerics.ppe_tolerance",
                &n.ppe_tolerance,
                Dimension::Dimensionless,
                d.ppe_tolerance,
                1e-14,
                0.1,
            )?,
            ppe_max_iterations: match &n.ppe_max_iterations {
                Some(v) if *v.get_ref() == 0 => {
                    return c.err(
                        "numerics.ppe_max_iterations",
                        v.span(),
                        "must be at least 1",
                    );
                }
                Some(v) => *v.get_ref() as usize,
                None => d.ppe_max_iterations,
            },
            clamp_negative_pressure: n
                .clamp_negative_pressure
                .unwrap_or(d.clamp_negative_pressure),
            corrected_gradient: c.either(
                "numerics.pressure_gradient",
                &n.pressure_gradient,
                ("minimum", "corrected"),
                d.corrected_gradient,
                "a pressure gradient",
            )?,
            extrapolated_wall_pressure: c.either(
                "numerics.wall_pressure",
                &n.wall_pressure,
                ("solved", "extrapolated"),
                d.extrapolated_wall_pressure,
                "a wall pressure",
            )?,
            incremental_pressure: c.either(
                "numerics.pressure_scheme",
                &n.pressure_scheme,
                ("projection", "incremental"),
                d.incremental_pressure,
                "a pressure scheme",
            )?,
            stress_viscosity: c.either(
                "numerics.viscous_form",
                &n.viscous_form,
                ("laplacian", "stress"),
                d.stress_viscosity,
                "a viscous form",
            )?,
            smagorinsky: c.opt(
                "numerics.smagorinsky",
                &n.smagorinsky,
                Dimension::Dimensionless,
                d.smagorinsky,
                0.0,
                0.5,
            )?,
            shifting: c.opt(
                "numerics.shifting",
                &n.shifting,
                Dimension::Dimensionless,
                d.shifting,
                0.0,
                0.1,
            )?,
            pair_repulsion: c.opt(
                "numerics.pair_repulsion",
                &n.pair_repulsion,
                Dimension::Dimensionless,
                d.pair_repulsion,
                0.0,
                1.0,
            )?,
            collision: n.collision.unwrap_or(d.collision),
            collision_distance: c.opt(
                "numerics.collision_distance",
                &n.collision_distance,
                Dimension::Dimensionless,
                d.collision_distance,
                0.0,
                1.0,
            )?,
            restitution: c.opt(
                "numerics.restitution",
                &n.restitution,
                Dimension::Dimensionless,
                d.restitution,
                0.0,
                1.0,
            )?,
            surface_number_density_ratio: c.opt(
                "numerics.surface_number_density_ratio",
                &n.surface_number_density_ratio,
                Dimension::Dimensionless,
                d.surface_number_density_ratio,
                0.5,
                1.0,
            )?,
            surface_neighbour_ratio: c.opt(
                "numerics.surface_neighbour_ratio",
                &n.surface_neighbour_ratio,
                Dimension::Dimensionless,
                d.surface_neighbour_ratio,
                0.0,
                1.0,
            )?,
            neighbour_skin: c.opt(
                "numerics.neighbour_skin",
                &n.neighbour_skin,
                Dimension::Dimensionless,
                d.neighbour_skin,
                0.0,
                2.0,
            )?,
            reorder_every: n.reorder_every.map_or(d.reorder_every, u64::from),
            max_velocity_m_per_s: c.opt(
                "numerics.max_velocity",
                &n.max_velocity,
                Dimension::Velocity,
                d.max_velocity_m_per_s,
                1e-6,
                1e5,
            )?,
        };
        let o = &raw.output;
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

        let mut materials = Vec::new();
        for (name, m) in &raw.materials {
            materials.push(read_material(&c, name, m)?);
        }
        let mut bodies: Vec<BodySpec> = Vec::new();
        for (k, b) in raw.bodies.iter().enumerate() {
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
        let body_index = |key: &str, name: &Option<Spanned<String>>| match name {
            None => Ok(None),
            Some(n) => match bodies.iter().position(|b| &b.name == n.get_ref()) {
                Some(i) => Ok(Some(i)),
                None => c.err(
                    key,
                    n.span(),
                    format!("no [[body]] is named \"{}\"", n.get_ref()),
                ),
            },
        };
        let mut regions = Vec::new();
        for (k, r) in raw.regions.get_ref().iter().enumerate() {
            let mut region = read_region(&c, k, r, dimension, &mut materials)?;

            region.body = body_index(&format!("region[{k}].body"), &r.get_ref().body)?;
            if region.body.is_some() && matches!(region.kind, RegionKind::Fluid | RegionKind::Void)
            {
                return c.err(
                    &format!("region[{k}].body"),
                    r.span(),
                    "only a wall or an outlet can belong to a body",
                );
            }
            regions.push(region);
        }
        let mut nozzles = Vec::new();
        for (k, r) in raw.nozzles.iter().enumerate() {
            let mut n = read_nozzle(&c, k, r, dimension, end_time_s, &mut materials)?;
            n.body = body_index(&format!("nozzle[{k}].body"), &r.get_ref().body)?;
            nozzles.push(n);
        }
        let mut stages = Vec::new();
        for (k, st) in raw.stages.iter().enumerate() {
            let key = |f: &str| format!("stage[{k}].{f}");
            let r = st.get_ref();
            let body = body_index(&key("body"), &Some(r.body.clone()))?.expect("named");
            let spray = match (&r.material, &r.pressure, &r.flow) {
                (None, None, None) => None,
                (Some(m), Some(p), Some(q)) => {
                    let material = material_index(&c, &key("material"), m, &mut materials)?;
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
        let column_span = raw.column.as_ref().map(|c| c.span());
        let column = match &raw.column {
            Some(col) => Some(read_column(
                &c,
                col,
                dimension,
                spacing_m,
                &regions,
                &bodies,
                &mut materials,
            )?),
            None => None,
        };
        if let (Some(col), Some(span)) = (&column, column_span) {
            check_grouting_zone(&c, col, span, &regions, &nozzles, &stages)?;
        }
        for (k, st) in stages.iter().enumerate() {
            if st.spray.is_some()
                && st.vertical_speed_m_per_s == 0.0
                && st.angular_velocity_rad_per_s == 0.0
            {
                return c.err(
                    &format!("stage[{k}].vertical_speed"),
                    raw.stages[k].span(),
                    "a spraying stage needs motion: a vertical speed or a rotation (both are zero)",
                );
            }
        }
        if !regions.iter().any(|r| r.kind == RegionKind::Fluid) && nozzles.is_empty() {
            return c.err(
                "region",
                raw.regions.span(),
                "the case has no fluid region and no nozzle",
            );
        }
        let density = |r: &Region| materials[r.material].density_kg_per_m3;
        let fluid: Vec<f64> = regions
            .iter()
            .filter(|r| r.kind == RegionKind::Fluid)
            .map(density)
            .collect();
        let (lo, hi) = fluid
            .iter()
            .fold((f64::MAX, 0.0f64), |(a, b), &d| (a.min(d), b.max(d)));
        if hi / lo > 20.0 {
            let span = raw
                .materials
                .values()
                .next()
                .map_or(0..0, |m| m.density.span());
            return c.err("materials", span, format!("fluid densities range from {lo} to {hi} kg/m³; a ratio above 20 is beyond this pressure solver"));
        }
        let mut case = Case {
            name: raw.name.unwrap_or_else(|| source_name.to_string()),
            description: raw.description.unwrap_or_default(),
            dimension,
            spacing_m,
            end_time_s,
            gravity_m_per_s2,
            domain_min,
            domain_max,
            periodic,
            max_time_step_s,
            min_time_step_s,
            first_time_step_s,
            courant,
            numerics,
            vtk_every_s,
            csv_every_s,
            warnings: materials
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
                .collect(),
            materials,
            regions,
            nozzles,
            bodies,
            stages,
            column,
            reduction: None,
        };
        let tension = case
            .materials
            .iter()
            .find(|m| m.surface_tension_n_per_m > 0.0);
        if let Some(m) = tension {
            let why = if case.numerics.incremental_pressure {
                Some("the incremental pressure scheme does not apply it")
            } else if !case.numerics.corrected_gradient {
                Some("the minimum-pressure gradient cannot pull a surface in")
            } else {
                None
            };
            if let Some(why) = why {
                case.warnings.push(format!(
                    "{source_name}: materials.{}.surface_tension is set, but {why}: surface tension needs numerics.pressure_gradient = \"corrected\" and the classic pressure scheme",
                    m.name
                ));
            }
        }
        if let Some(r) = &raw.reduction {
            read_reduction(&c, r, &mut case)?;
        }
        Ok(case)
    }
}

/// Reads `[reduction]`, applies it, and checks that the reduced grout jets can still cut
/// the ground (see [`crate::reduction`]).
fn read_reduction(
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
    let jets: Vec<(usize, f64)> = crate::soilcrete::rod_jets(case, col.body).collect();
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

/// The ground's bounding box: the boxes of its fluid regions.
fn ground_box(regions: &[Region], ground: usize) -> Option<(Vec<f64>, Vec<f64>)> {
    regions
        .iter()
        .filter(|r| r.kind == RegionKind::Fluid && r.material == ground)
        .filter_map(|r| match &r.shape {
            RegionShape::Box { min, max } => Some((min.clone(), max.clone())),
            _ => None,
        })
        .reduce(|(a, b), (c, d)| {
            (
                a.iter().zip(&c).map(|(x, y)| x.min(*y)).collect(),
                b.iter().zip(&d).map(|(x, y)| x.max(*y)).collect(),
            )
        })
}

/// Follows the rod through the stages: every nozzle that sprays grout must stay inside the
/// ground (across and in depth), so that the grouting zone lies within it.
fn check_grouting_zone(
    c: &Checker,
    col: &ColumnSpec,
    span: std::ops::Range<usize>,
    regions: &[Region],
    nozzles: &[NozzleSpec],
    stages: &[StageSpec],
) -> Result<(), CaseError> {
    let Some((lo, hi)) = ground_box(regions, col.ground) else {
        return Ok(());
    };
    let top = lo.len() - 1;
    let mut lift = 0.0;
    for (k, st) in stages.iter().enumerate() {
        let end = lift + st.vertical_speed_m_per_s * st.duration_s;
        let grout = st
            .spray
            .as_ref()
            .is_some_and(|s| col.grout.contains(&s.material));
        if st.body == col.body && grout {
            for (j, n) in nozzles
                .iter()
                .enumerate()
                .filter(|(_, n)| n.body == Some(col.body))
            {
                let r = n.position_m[..top]
                    .iter()
                    .map(|x| x * x)
                    .sum::<f64>()
                    .sqrt();
                let across = (0..top).all(|a| n.position_m[a] >= lo[a] && n.position_m[a] <= hi[a]);
                for z in [n.position_m[top] + lift, n.position_m[top] + end] {
                    if z < lo[top] {
                        return c.err(
                            &format!("stage[{k}]"),
                            span.clone(),
                            format!("the grouting zone is deeper than the ground: nozzle[{j}] reaches z = {z:.3} m, below the ground's bottom at {:.3} m", lo[top]),
                        );
                    }
                    if z > hi[top] + 1e-9 || !across {
                        return c.err(
                            &format!("nozzle[{j}].position"),
                            span.clone(),
                            format!("nozzle[{j}] sprays grout outside the ground in stage[{k}] (at z = {z:.3} m, {r:.3} m from the axis origin; the ground spans {lo:?}..{hi:?} m)"),
                        );
                    }
                }
            }
        }
        lift = end;
    }
    Ok(())
}

/// The `[column]` table: which materials are ground and grout, the rod, and in 2D the plane.
fn read_column(
    c: &Checker,
    col: &Spanned<RawColumn>,
    dim: usize,
    spacing_m: f64,
    regions: &[Region],
    bodies: &[BodySpec],
    materials: &mut Vec<MaterialSpec>,
) -> Result<ColumnSpec, CaseError> {
    let r = col.get_ref();
    let ground = material_index(c, "column.ground", &r.ground, materials)?;
    let mut grout = Vec::new();
    for g in r.grout.get_ref() {
        let name = Spanned::new(r.grout.span(), g.clone());
        grout.push(material_index(c, "column.grout", &name, materials)?);
    }
    if grout.is_empty() {
        return c.err("column.grout", r.grout.span(), "names no material");
    }
    let body = match bodies.iter().position(|b| &b.name == r.body.get_ref()) {
        Some(b) => b,
        None => {
            return c.err(
                "column.body",
                r.body.span(),
                format!("no [[body]] is named \"{}\"", r.body.get_ref()),
            );
        }
    };
    let plane = match (dim, r.plane.as_ref().map(|p| p.get_ref().as_str())) {
        (3, None) => Plane::Solid,
        (2, Some("horizontal")) => Plane::Horizontal,
        (2, Some("vertical")) => Plane::Vertical,
        (2, None) => {
            return c.err(
                "column.plane",
                col.span(),
                "a 2D case must say whether it is a \"horizontal\" slab or a \"vertical\" section",
            );
        }
        (_, Some(other)) => {
            let span = r.plane.as_ref().map_or(col.span(), |p| p.span());
            return c.err(
                "column.plane",
                span,
                format!(
                    "\"{other}\" is not a plane here (2D: horizontal or vertical; 3D: leave it out)"
                ),
            );
        }
        _ => unreachable!("the dimension is checked to be 2 or 3"),
    };
    let top = dim - 1;
    let ground_top = regions
        .iter()
        .filter(|g| g.kind == RegionKind::Fluid && g.material == ground)
        .filter_map(|g| match &g.shape {
            RegionShape::Box { max, .. } => Some(max[top]),
            RegionShape::Cylinder {
                base,
                axis,
                height_m,
                ..
            } => Some(base[top] + axis[top].max(0.0) * height_m),
            _ => None,
        })
        .fold(f64::NEG_INFINITY, f64::max);
    let surface_m = match (&r.surface, plane) {
        (_, Plane::Horizontal) => f64::INFINITY,
        (Some(q), _) => c.q("column.surface", q, Dimension::Length)?,
        (None, _) if ground_top.is_finite() => ground_top,
        (None, _) => {
            return c.err(
                "column.surface",
                col.span(),
                "no box or cylinder of the ground material gives the surface; set it",
            );
        }
    };
    Ok(ColumnSpec {
        ground,
        grout,
        body,
        plane,
        surface_m,
        rod_radius_m: c.positive("column.rod_radius", &r.rod_radius, Dimension::Length)?,
        mixing_distance_m: match &r.mixing_distance {
            Some(q) => c.positive("column.mixing_distance", q, Dimension::Length)?,
            None => 1.5 * spacing_m,
        },
    })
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
fn material_index(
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

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct RawNozzle {
    material: Spanned<String>,
    position: Spanned<Vec<Quantity>>,
    direction: Spanned<Vec<f64>>,
    diameter: Q,
    speed: Option<Q>,
    pressure: Option<Q>,
    flow: Option<Q>,
    start: Option<Q>,
    end: Option<Q>,
    body: Option<Spanned<String>>,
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

/// An STL region: `file` (relative to the case file's folder), `unit` of its numbers
/// (default m; CAD files are often in mm) and an `offset` added after scaling. The mesh must
/// be closed: every edge shared by two faces, all faces turned the same way.
fn read_stl(
    c: &Checker,
    key: &dyn Fn(&str) -> String,
    r: &RawRegion,
    span: std::ops::Range<usize>,
    dim: usize,
) -> Result<RegionShape, CaseError> {
    if dim != 3 {
        return c.err(&key("shape"), span, "an STL mesh needs a 3D case");
    }
    let Some(file) = &r.file else {
        return c.err(&key("file"), span, "is required for an STL region");
    };
    let base = Path::new(c.name).parent().unwrap_or(Path::new("."));
    let path = base.join(file.get_ref());
    let mut reader = match std::fs::File::open(&path) {
        Ok(f) => std::io::BufReader::new(f),
        Err(e) => {
            return c.err(
                &key("file"),
                file.span(),
                format!("cannot open {}: {e}", path.display()),
            );
        }
    };
    let mesh = match stl_io::read_stl(&mut reader) {
        Ok(m) => m,
        Err(e) => {
            return c.err(
                &key("file"),
                file.span(),
                format!("{} is not a readable STL file: {e}", path.display()),
            );
        }
    };
    if mesh.faces.is_empty() {
        return c.err(
            &key("file"),
            file.span(),
            format!("{} has no triangles", path.display()),
        );
    }
    if let Err(e) = mesh.validate() {
        return c.err(
            &key("file"),
            file.span(),
            format!(
                "{} is not a closed surface ({e}); walls from STL need closed solids",
                path.display()
            ),
        );
    }
    let scale = match &r.unit {
        None => 1.0,
        Some(u) => match to_si(
            &Quantity::Text(format!("1 {}", u.get_ref())),
            Dimension::Length,
        ) {
            Ok(v) => v,
            Err(e) => return c.err(&key("unit"), u.span(), e),
        },
    };
    let offset = match &r.offset {
        Some(o) => c.vector(&key("offset"), o, 3, Dimension::Length)?,
        None => vec![0.0; 3],
    };
    let point = |i: usize| -> [f64; 3] {
        let v = mesh.vertices[i];
        [0, 1, 2].map(|a| f64::from(v[a]) * scale + offset[a])
    };
    let triangles = mesh
        .faces
        .iter()
        .map(|f| {
            [
                point(f.vertices[0]),
                point(f.vertices[1]),
                point(f.vertices[2]),
            ]
        })
        .collect();
    Ok(RegionShape::Mesh(Arc::new(TriangleMesh::new(triangles))))
}

fn read_region(
    c: &Checker,
    k: usize,
    r: &Spanned<RawRegion>,
    dim: usize,
    materials: &mut Vec<MaterialSpec>,
) -> Result<Region, CaseError> {
    let key = |f: &str| format!("region[{k}].{f}");
    let span = r.span();
    let r = r.get_ref();
    let need_vec = |f: &str, v: &Option<Spanned<Vec<Quantity>>>| match v {
        Some(v) => c.vector(&key(f), v, dim, Dimension::Length),
        None => c.err(&key(f), span.clone(), "is required for this region"),
    };
    let kind = match r.kind.get_ref().as_str() {
        "fluid" => RegionKind::Fluid,
        "wall" | "tank" => RegionKind::Wall,
        "void" => RegionKind::Void,
        "outlet" => RegionKind::Outlet,
        other => {
            return c.err(
                &key("kind"),
                r.kind.span(),
                format!("unknown kind \"{other}\" (use fluid, wall, tank, void or outlet)"),
            );
        }
    };
    let material = match (&r.material, kind) {
        (Some(m), RegionKind::Fluid | RegionKind::Wall) => {
            material_index(c, &key("material"), m, materials)?
        }
        (None, RegionKind::Fluid | RegionKind::Wall) => {
            return c.err(
                &key("material"),
                span,
                "is required for a fluid or wall region",
            );
        }
        (Some(m), _) => {
            return c.err(
                &key("material"),
                m.span(),
                "a void or outlet holds no material",
            );
        }
        (None, _) => 0,
    };
    let boxed = || -> Result<(Vec<f64>, Vec<f64>), CaseError> {
        let (min, max) = (need_vec("min", &r.min)?, need_vec("max", &r.max)?);
        if let Some(a) = (0..dim).find(|&a| max[a] <= min[a]) {
            return c.err(
                &key("max"),
                r.max.as_ref().map_or(span.clone(), |m| m.span()),
                format!("component {a} must exceed min"),
            );
        }
        Ok((min, max))
    };
    let shape = if r.kind.get_ref() == "tank" {
        let (inner_min, inner_max) = boxed()?;
        RegionShape::Tank {
            inner_min,
            inner_max,
            open_top: r.open_top.unwrap_or(true),
        }
    } else {
        match r.shape.as_ref().map(|s| s.get_ref().as_str()) {
            Some("box") | None => {
                let (min, max) = boxed()?;
                RegionShape::Box { min, max }
            }
            Some("cylinder") => {
                let base = need_vec("base", &r.base)?;
                let axis = match &r.axis {
                    Some(a)
                        if a.get_ref().len() == dim && a.get_ref().iter().any(|x| *x != 0.0) =>
                    {
                        let n = a.get_ref().iter().map(|x| x * x).sum::<f64>().sqrt();
                        a.get_ref().iter().map(|x| x / n).collect()
                    }
                    Some(a) => {
                        return c.err(
                            &key("axis"),
                            a.span(),
                            format!("needs {dim} components, not all zero"),
                        );
                    }
                    None => (0..dim)
                        .map(|a| if a == dim - 1 { 1.0 } else { 0.0 })
                        .collect(),
                };
                let need = |f: &str, q: &Option<Q>| match q {
                    Some(q) => c.positive(&key(f), q, Dimension::Length),
                    None => c.err(&key(f), span.clone(), "is required for a cylinder"),
                };
                RegionShape::Cylinder {
                    base,
                    axis,
                    radius_m: need("radius", &r.radius)?,
                    height_m: need("height", &r.height)?,
                }
            }
            Some("ball") => RegionShape::Ball {
                centre: need_vec("centre", &r.centre)?,
                radius_m: match &r.radius {
                    Some(q) => c.positive(&key("radius"), q, Dimension::Length)?,
                    None => return c.err(&key("radius"), span.clone(), "is required for a ball"),
                },
            },
            Some("stl") => {
                if kind == RegionKind::Outlet {
                    return c.err(
                        &key("shape"),
                        span.clone(),
                        "an outlet cannot be an STL mesh",
                    );
                }
                read_stl(c, &key, r, span.clone(), dim)?
            }
            Some(other) => {
                let s = r.shape.as_ref().map_or(span.clone(), |s| s.span());
                return c.err(
                    &key("shape"),
                    s,
                    format!("unknown shape \"{other}\" (use box, cylinder, ball or stl)"),
                );
            }
        }
    };
    Ok(Region {
        kind,
        shape,
        material,
        body: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = r#"
dimension = 2
spacing = "10 mm"
end_time = 0.1
[domain]
min = [-0.1, -0.1]
max = [1.1, 0.7]
[materials.water]
density = 1000
viscosity = "1 mPa s"
[[region]]
kind = "tank"
material = "water"
min = [0, 0]
max = [1, 0.6]
[[region]]
kind = "fluid"
material = "water"
min = [0, 0]
max = ["250 mm", "0.5 m"]
"#;

    #[test]
    fn reads_a_good_case_in_si() {
        let c = Case::from_toml(GOOD, "good.toml").unwrap();
        assert_eq!(c.spacing_m, 0.01);
        assert_eq!(
            c.materials[0].rheology,
            mps::Rheology::Newtonian {
                viscosity_pa_s: 1e-3
            }
        );
        assert_eq!(
            c.regions[1].shape,
            RegionShape::Box {
                min: vec![0.0, 0.0],
                max: vec![0.25, 0.5]
            }
        );
        assert_eq!(c.gravity_m_per_s2, vec![0.0, -9.81]);
        assert_eq!(c.first_time_step_s, None);
    }

    #[test]
    fn the_start_up_ramp_is_read_and_bounded_by_the_step_limits() {
        let ramp = |first: &str| {
            GOOD.replace(
                "[domain]",
                &format!("[time]\nmax_step = \"50 ms\"\nfirst_step = {first}\n[domain]"),
            )
        };
        let c = Case::from_toml(&ramp("\"1 ms\""), "ramp.toml").unwrap();
        assert_eq!(c.first_time_step_s, Some(1e-3));
        let e = error_of(&ramp("\"0.1 s\""));
        assert!(
            e.contains("time.first_step") && e.contains("outside the allowed range"),
            "{e}"
        );
    }

    const BINGHAM: &str = "[materials.soil]\ndensity = 1600\nyield_stress = \"30 kPa\"\nplastic_viscosity = \"17000 Pa s\"\nCY\n[materials.water]";

    fn with_soil(cy: &str) -> String {
        GOOD.replace("[materials.water]", &BINGHAM.replace("CY", cy))
            .replace(
                "kind = \"fluid\"\nmaterial = \"water\"",
                "kind = \"fluid\"\nmaterial = \"soil\"",
            )
    }

    /// Surface tension with the minimum-pressure gradient, which cannot pull a surface in,
    /// is warned about; with the corrected gradient it is not.
    #[test]
    fn surface_tension_without_the_corrected_gradient_is_warned_about() {
        let text = GOOD.replace(
            "viscosity = \"1 mPa s\"",
            "viscosity = \"1 mPa s\"\nsurface_tension = \"72 mN/m\"",
        );
        let c = Case::from_toml(&text, "c.toml").unwrap();
        assert!((c.materials[0].surface_tension_n_per_m - 0.072).abs() < 1e-15);
        assert_eq!(c.warnings.len(), 1);
        assert!(c.warnings[0].contains("materials.water.surface_tension"));
        let corrected = format!("{text}[numerics]\npressure_gradient = \"corrected\"\n");
        assert!(
            Case::from_toml(&corrected, "c.toml")
                .unwrap()
                .warnings
                .is_empty()
        );
        let incremental = format!("{corrected}pressure_scheme = \"incremental\"\n");
        let c = Case::from_toml(&incremental, "c.toml").unwrap();
        assert_eq!(c.warnings.len(), 1);
        assert!(c.warnings[0].contains("incremental"));
    }

    #[test]
    fn bingham_materials_are_read_checked_and_warned_about() {
        let c = Case::from_toml(&with_soil("yield_parameter = 1e-4"), "c.toml").unwrap();
        let soil = c.materials.iter().find(|m| m.name == "soil").unwrap();
        assert_eq!(
            soil.rheology,
            mps::Rheology::bingham(30e3, 17e3, 1e-4).unwrap()
        );
        assert!(c.warnings.is_empty());
        let c = Case::from_toml(
            &with_soil("critical_shear_rate = \"3.5294e-4 1/s\""),
            "c.toml",
        )
        .unwrap();
        let Rheology::Bingham {
            yield_parameter, ..
        } = c
            .materials
            .iter()
            .find(|m| m.name == "soil")
            .unwrap()
            .rheology
        else {
            panic!()
        };
        assert!((yield_parameter - 1e-4).abs() < 1e-8);
        let c = Case::from_toml(&with_soil("yield_parameter = 2e-3"), "c.toml").unwrap();
        assert_eq!(c.warnings.len(), 1);
        assert!(
            c.warnings[0].contains("materials.soil.yield_parameter"),
            "{:?}",
            c.warnings
        );
        let e = error_of(&with_soil("yield_parameter = -1e-4"));
        assert!(
            e.contains("materials.soil.yield_parameter") && e.contains("above zero"),
            "{e}"
        );
        let e = error_of(&with_soil(
            "yield_parameter = 1e-4\ncritical_shear_rate = 0.001",
        ));
        assert!(e.contains("not both"), "{e}");
        let e = error_of(&with_soil(""));
        assert!(
            e.contains("needs yield_parameter or critical_shear_rate"),
            "{e}"
        );
        let e = error_of(&with_soil("yield_parameter = 1e-4\nviscosity = 3"));
        assert!(e.contains("plastic_viscosity, not viscosity"), "{e}");
    }

    #[test]
    fn library_materials_need_no_table() {
        let text = GOOD.replace(
            "kind = \"fluid\"\nmaterial = \"water\"",
            "kind = \"fluid\"\nmaterial = \"ground-60kPa\"",
        );
        let c = Case::from_toml(&text, "c.toml").unwrap();
        let g = &c.materials[c.regions[1].material];
        assert_eq!(g.name, "ground-60kPa");
        assert_eq!(g.density_kg_per_m3, 1600.0);
        let e = error_of(&GOOD.replace(
            "kind = \"fluid\"\nmaterial = \"water\"",
            "kind = \"fluid\"\nmaterial = \"granite\"",
        ));
        assert!(
            e.contains("unknown material \"granite\"")
                && e.contains("library: water, cement-slurry, ground-60kPa"),
            "{e}"
        );
    }

    fn error_of(text: &str) -> String {
        Case::from_toml(text, "case.toml").unwrap_err().to_string()
    }

    #[test]
    fn nozzles_are_read_and_checked() {
        let nozzle = "\n[[nozzle]]\nmaterial = \"water\"\nposition = [0.1, 0.2]\ndirection = [3, 4]\ndiameter = \"4 mm\"\n";
        let c = Case::from_toml(&format!("{GOOD}{nozzle}pressure = \"18 MPa\"\n"), "c").unwrap();
        let n = &c.nozzles[0];
        assert_eq!(n.direction, vec![0.6, 0.8]);
        // Eq. 1 with water: √(2 × 18e6 / 1000) = 189.7 m/s; Eq. 2: Q = d v in 2D.
        assert!((n.speed_m_per_s - 189.736_659_6).abs() < 1e-6);
        assert!((n.flow_m3_per_s - 0.004 * n.speed_m_per_s).abs() < 1e-12);
        let e = error_of(&format!("{GOOD}{nozzle}"));
        assert!(
            e.contains("nozzle[0].speed") && e.contains("either speed or pressure"),
            "{e}"
        );
        let e = error_of(&format!(
            "{GOOD}{}speed = 3\n",
            nozzle.replace("[3, 4]", "[0, 0]")
        ));
        assert!(e.contains("nozzle[0].direction"), "{e}");
        let e = error_of(&format!("{GOOD}{nozzle}speed = 3\nbody = \"rod\"\n"));
        assert!(e.contains("no [[body]] is named \"rod\""), "{e}");
        let rod = "\n[[body]]\nname = \"rod\"\ncentre = [0.1, 0.2]\nrotation = \"20 rpm\"\n";
        let on_rod = format!("{rod}{nozzle}speed = 3\nbody = \"rod\"\n");
        let c = Case::from_toml(&format!("{GOOD}{on_rod}"), "c").unwrap();
        assert_eq!(c.nozzles[0].body, Some(0));
        assert!((c.bodies[0].angular_velocity_rad_per_s - 2.094_395_1).abs() < 1e-6);
        let stage = "\n[[stage]]\nbody = \"rod\"\nduration = \"20 s\"\nvertical_speed = \"-1.5 m/min\"\nmaterial = \"water\"\npressure = \"9.4 MPa\"\n";
        let e = error_of(&format!("{GOOD}{on_rod}{stage}"));
        assert!(
            e.contains("stage[0].material") && e.contains("material, pressure and flow"),
            "{e}"
        );
        let c =
            Case::from_toml(&format!("{GOOD}{on_rod}{stage}flow = \"80 L/min\"\n"), "c").unwrap();
        let st = &c.stages[0];
        assert!((st.vertical_speed_m_per_s + 0.025).abs() < 1e-12);
        // Table 1, boring: 9.4 MPa water → 137.1 m/s (Eq. 1).
        assert!((st.spray.as_ref().unwrap().speed_m_per_s - 137.113).abs() < 1e-3);
        let e = error_of(&format!("{GOOD}{rod}{stage}flow = \"80 L/min\"\n"));
        assert!(e.contains("has no nozzle to spray from"), "{e}");
    }

    #[test]
    fn bad_input_names_key_and_line() {
        let e = error_of(&GOOD.replace("end_time = 0.1", "end_time = 0.1\nspeling = 3"));
        assert!(e.contains("speling"), "{e}");
        let e = error_of(&GOOD.replace(
            "[domain]",
            "[numerics]\nwall_pressure = \"mirrored\"\n[domain]",
        ));
        assert!(
            e.contains("numerics.wall_pressure")
                && e.contains(
                    "\"mirrored\" is not a wall pressure (use \"solved\" or \"extrapolated\")"
                ),
            "{e}"
        );
        let e = error_of(&GOOD.replace("\"10 mm\"", "-0.01"));
        assert!(
            e.contains("case.toml:3: `spacing`: must be positive"),
            "{e}"
        );
        let e = error_of(&GOOD.replace(
            "material = \"water\"\nmin = [0, 0]\nmax = [\"250",
            "material = \"oil\"\nmin = [0, 0]\nmax = [\"250",
        ));
        assert!(
            e.contains("unknown material \"oil\"") && e.contains("region[1].material"),
            "{e}"
        );
        let e = error_of(&GOOD.replace("\"10 mm\"", "\"10 MPa\""));
        assert!(e.contains("unknown unit \"MPa\""), "{e}");
        let e = error_of(&GOOD.replace("kind = \"fluid\"", "kind = \"wall\""));
        assert!(e.contains("no fluid region"), "{e}");
        let e = error_of("dimension = [");
        assert!(e.starts_with("case.toml: "), "{e}");
    }

    /// A 2D section with a rod, its nozzle and a schedule; `{STAGES}` and `{COLUMN}` are
    /// replaced by each test.
    const GROUTING: &str = r#"
dimension = 2
spacing = "20 mm"
end_time = 1
[domain]
min = [-1, -0.2]
max = [1, 3]
[materials.ground]
density = 1600
yield_stress = "30 kPa"
plastic_viscosity = "17000 Pa s"
yield_parameter = 1e-4
[[region]]
kind = "fluid"
material = "ground"
min = [-0.6, 0]
max = [0.6, 1.2]
[[region]]
kind = "void"
min = [-0.05, 0.8]
max = [0.05, 1.2]
[[body]]
name = "rod"
centre = [0, 1.0]
[[region]]
kind = "wall"
material = "ground"
min = [-0.025, 1.0]
max = [0.025, 2.5]
body = "rod"
[[nozzle]]
material = "cement-slurry"
body = "rod"
position = [0.03, 1.05]
direction = [1, 0]
diameter = "3.5 mm"
speed = "155 m/s"
{STAGES}
[column]
ground = "ground"
grout = ["cement-slurry"]
body = "rod"
rod_radius = "25 mm"
{COLUMN}
"#;

    fn grouting(stages: &str, column: &str) -> String {
        GROUTING
            .replace("{STAGES}", stages)
            .replace("{COLUMN}", column)
    }

    const BORE_AND_LIFT: &str = r#"
[[stage]]
body = "rod"
duration = 0.5
vertical_speed = -1
[[stage]]
body = "rod"
duration = 0.5
vertical_speed = 0.5
rotation = "20 rpm"
material = "cement-slurry"
pressure = "18 MPa"
flow = 0.5
"#;

    #[test]
    fn reads_a_jet_grouting_column() {
        let c = Case::from_toml(&grouting(BORE_AND_LIFT, "plane = \"vertical\""), "g").unwrap();
        let col = c.column.as_ref().unwrap();
        assert_eq!(col.plane, Plane::Vertical);
        assert_eq!(col.surface_m, 1.2, "the top of the ground box");
        assert_eq!(col.mixing_distance_m, 0.03);
        assert_eq!(c.regions[1].kind, RegionKind::Void);
    }

    #[test]
    fn bad_grouting_input_names_the_field() {
        let e = error_of(&grouting(BORE_AND_LIFT, ""));
        assert!(
            e.contains("column.plane") && e.contains("horizontal"),
            "{e}"
        );
        let deep = BORE_AND_LIFT.replace("vertical_speed = -1", "vertical_speed = -3");
        let e = error_of(&grouting(&deep, "plane = \"vertical\""));
        assert!(
            e.contains("stage[1]")
                && e.contains("deeper than the ground")
                && e.contains("nozzle[0]"),
            "{e}"
        );
        let high = BORE_AND_LIFT.replace("vertical_speed = 0.5", "vertical_speed = 2");
        let e = error_of(&grouting(&high, "plane = \"vertical\""));
        assert!(
            e.contains("nozzle[0]") && e.contains("outside the ground"),
            "{e}"
        );
        let still = BORE_AND_LIFT
            .replace("vertical_speed = 0.5", "vertical_speed = 0")
            .replace("rotation = \"20 rpm\"", "");
        let e = error_of(&grouting(&still, "plane = \"vertical\""));
        assert!(
            e.contains("stage[1].vertical_speed") && e.contains("needs motion"),
            "{e}"
        );
        let zero = BORE_AND_LIFT.replace("flow = 0.5", "flow = 0");
        let e = error_of(&grouting(&zero, "plane = \"vertical\""));
        assert!(e.contains("stage[1].flow") && e.contains("positive"), "{e}");
        let e = error_of(
            &grouting(BORE_AND_LIFT, "plane = \"vertical\"")
                .replace("kind = \"void\"", "kind = \"void\"\nmaterial = \"ground\""),
        );
        assert!(
            e.contains("region[1].material") && e.contains("no material"),
            "{e}"
        );
    }

    /// An ASCII STL of the cube [0, 100]³ (mm), less the faces listed in `skip`.
    fn cube_stl(skip: usize) -> String {
        let v = |i: usize| [(i & 1) * 100, ((i >> 1) & 1) * 100, ((i >> 2) & 1) * 100];
        let quads = [
            [0, 2, 3, 1],
            [4, 5, 7, 6],
            [0, 1, 5, 4],
            [2, 6, 7, 3],
            [0, 4, 6, 2],
            [1, 3, 7, 5],
        ];
        let mut out = String::from("solid cube\n");
        for q in &quads[skip..] {
            for t in [[q[0], q[1], q[2]], [q[0], q[2], q[3]]] {
                out += "facet normal 0 0 0\nouter loop\n";
                for i in t {
                    let p = v(i);
                    out += &format!("vertex {} {} {}\n", p[0], p[1], p[2]);
                }
                out += "endloop\nendfacet\n";
            }
        }
        out + "endsolid cube\n"
    }

    fn stl_case(dir: &std::path::Path, file: &str) -> String {
        format!(
            r#"
dimension = 3
spacing = "10 mm"
end_time = 0.1
[domain]
min = [-0.1, -0.1, -0.1]
max = [0.3, 0.3, 0.3]
[materials.steel]
density = 7850
[[region]]
kind = "wall"
material = "steel"
shape = "stl"
file = "{file}"
unit = "mm"
offset = ["50 mm", 0, 0]
[[region]]
kind = "fluid"
material = "water"
min = [0.2, 0.0, 0.0]
max = [0.25, 0.05, 0.05]
"#
        )
        .replace("{dir}", &dir.display().to_string())
    }

    #[test]
    fn stl_walls_are_read_scaled_and_checked() {
        let dir = std::env::temp_dir().join(format!("jetgrout-stl-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("cube.stl"), cube_stl(0)).unwrap();
        std::fs::write(dir.join("open.stl"), cube_stl(1)).unwrap();
        let name = dir.join("case.toml").display().to_string();
        let c = Case::from_toml(&stl_case(&dir, "cube.stl"), &name).unwrap();
        let RegionShape::Mesh(m) = &c.regions[0].shape else {
            panic!("not a mesh: {:?}", c.regions[0].shape)
        };
        assert!(
            (m.volume() - 1e-3).abs() < 1e-12,
            "0.1 m cube: {}",
            m.volume()
        );
        let (lo, hi) = m.bounds();
        let near = |a: [f64; 3], b: [f64; 3]| (0..3).all(|k| (a[k] - b[k]).abs() < 1e-12);
        assert!(
            near(lo, [0.05, 0.0, 0.0]) && near(hi, [0.15, 0.1, 0.1]),
            "{lo:?} {hi:?}"
        );
        // 10 × 10 × 10 lattice points of 10 mm lie inside.
        let inside = (0..40 * 40 * 40)
            .filter(|i| {
                let p = [i % 40, (i / 40) % 40, i / 1600].map(|k| -0.1 + (k as f64 + 0.5) * 0.01);
                m.contains(p)
            })
            .count();
        assert_eq!(inside, 1000);
        let e = Case::from_toml(&stl_case(&dir, "missing.stl"), &name)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("region[0].file") && e.contains("cannot open"),
            "{e}"
        );
        let e = Case::from_toml(&stl_case(&dir, "open.stl"), &name)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("region[0].file") && e.contains("not a closed surface"),
            "{e}"
        );
        let e = Case::from_toml(
            &stl_case(&dir, "cube.stl").replace("unit = \"mm\"", "unit = \"kPa\""),
            &name,
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("region[0].unit"), "{e}");
        std::fs::remove_dir_all(&dir).ok();
    }
}

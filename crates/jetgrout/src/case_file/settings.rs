//! The frame of a case: dimension, spacing, end time, gravity and domain; `[time]`,
//! `[numerics]` and `[output]`.

use super::CaseError;
use super::checker::Checker;
use super::raw::{RawCase, RawNumerics, RawOutput, RawTime};
use crate::model::{MaterialSpec, Numerics, Scheme};
use crate::units::Dimension;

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

/// The scheme `[numerics] scheme` names, or the one the materials call for.
pub(super) fn read_scheme(
    c: &Checker,
    n: &RawNumerics,
    materials: &[MaterialSpec],
) -> Result<Scheme, CaseError> {
    let Some(name) = &n.scheme else {
        return Ok(Scheme::for_materials(materials));
    };
    Scheme::from_name(name.get_ref()).map_or_else(
        || {
            c.err(
                "numerics.scheme",
                name.span(),
                format!(
                    "\"{}\" is not a scheme (use one of: {})",
                    name.get_ref(),
                    Scheme::NAMES.join(", ")
                ),
            )
        },
        Ok,
    )
}

/// The `[numerics]` keys a case sets beside `scheme`, in the file's order.
pub(super) fn numerics_overrides(source: &str) -> Vec<String> {
    let table: toml::Table = toml::from_str(source).unwrap_or_default();
    table
        .get("numerics")
        .and_then(|n| n.as_table())
        .map(|t| t.keys().filter(|k| *k != "scheme").cloned().collect())
        .unwrap_or_default()
}

/// Reads `[numerics]`, each key checked against its range, defaults from `scheme`.
pub(super) fn read_numerics(
    c: &Checker,
    n: &RawNumerics,
    scheme: Scheme,
) -> Result<Numerics, CaseError> {
    let d = scheme.numerics();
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
        number_density_source: c.either(
            "numerics.ppe_source",
            &n.ppe_source,
            ("mixed", "number-density"),
            d.number_density_source,
            "a PPE source",
        )?,
        source_blend: c.opt(
            "numerics.source_blend",
            &n.source_blend,
            Dimension::Dimensionless,
            d.source_blend,
            0.0,
            1.0,
        )?,
        density_relaxation: c.opt(
            "numerics.density_relaxation",
            &n.density_relaxation,
            Dimension::Dimensionless,
            d.density_relaxation,
            1e-3,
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
        ppe_multigrid: c.either(
            "numerics.ppe_preconditioner",
            &n.ppe_preconditioner,
            ("jacobi", "multigrid"),
            d.ppe_multigrid,
            "a preconditioner",
        )?,
        viscosity_multigrid: c.either(
            "numerics.viscosity_preconditioner",
            &n.viscosity_preconditioner,
            ("jacobi", "multigrid"),
            d.viscosity_multigrid,
            "a preconditioner",
        )?,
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
    // Each source has its own coefficient; the other one's would be silently inert.
    let inert = if numerics.number_density_source {
        n.source_blend
            .as_ref()
            .map(|q| ("numerics.source_blend", q, "\"mixed\""))
    } else {
        n.density_relaxation
            .as_ref()
            .map(|q| ("numerics.density_relaxation", q, "\"number-density\""))
    };
    if let Some((key, q, source)) = inert {
        return c.err(
            key,
            q.span(),
            format!(
                "applies to ppe_source = {source} only, and this case's PPE source is the other one"
            ),
        );
    }
    Ok(numerics)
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

//! Case files (TOML): reading, unit conversion and checks, with errors that name the key and
//! its line, into the types of [`crate::model`]. See docs/case-file.md for every key.

mod checker;
mod column;
mod limits;
mod material;
mod process;
mod raw;
mod reduction;
mod region;
mod settings;
#[cfg(test)]
mod settings_tests;
#[cfg(test)]
mod tests;
mod warnings;

pub use column::DEFAULT_GROUT_FRACTION;
pub use settings::scheme_section;
pub use warnings::YIELD_PARAMETER_WARNING;

use crate::model::{Case, MaterialSpec, NozzleSpec, Region, RegionKind};
use checker::Checker;
use raw::RawCase;
use settings::Domain;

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

impl Case {
    /// Reads a case file from disk; returns the case and the file's text (which a run keeps
    /// beside its outputs).
    pub fn from_file(path: &std::path::Path) -> Result<(Case, String), CaseError> {
        let text = std::fs::read_to_string(path).map_err(|e| CaseError::Read {
            path: path.display().to_string(),
            reason: e.to_string(),
        })?;
        Ok((Case::from_toml(&text, &path.display().to_string())?, text))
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
        let Domain {
            dimension,
            spacing_m,
            end_time_s,
            gravity_m_per_s2,
            domain_min,
            domain_max,
            periodic,
        } = settings::read_domain(&c, &raw)?;
        let time = settings::read_time(&c, &raw.time)?;
        let (vtk_every_s, csv_every_s) = settings::read_output(&c, &raw.output)?;

        let mut materials = material::read_materials(&c, &raw.materials)?;
        let bodies = process::read_bodies(&c, &raw.bodies, dimension)?;
        let regions = region::read_regions(
            &c,
            raw.regions.get_ref(),
            dimension,
            &bodies,
            &mut materials,
        )?;
        let nozzles = process::read_nozzles(
            &c,
            &raw.nozzles,
            dimension,
            end_time_s,
            &bodies,
            &mut materials,
        )?;
        let stages = process::read_stages(&c, &raw.stages, &bodies, &nozzles, &mut materials)?;
        let column = match &raw.column {
            Some(col) => {
                let spec = column::read_column(
                    &c,
                    col,
                    dimension,
                    spacing_m,
                    &regions,
                    &bodies,
                    &mut materials,
                )?;
                column::check_grouting_zone(&c, &spec, col.span(), &regions, &nozzles, &stages)?;
                column::check_jets_cut(&c, &spec, col.span(), &materials, &nozzles, &stages)?;
                Some(spec)
            }
            None => None,
        };
        process::check_motion(&c, &raw.stages, &stages)?;
        check_fluids(&c, &raw, &regions, &nozzles, &materials)?;
        // The scheme follows from the materials, so the numerics are read once they are.
        let settings::ReadNumerics {
            scheme,
            numerics,
            overrides,
        } = settings::read_numerics(&c, &raw.numerics, &materials)?;
        let mut case = Case {
            name: raw.name.clone().unwrap_or_else(|| source_name.to_string()),
            description: raw.description.clone().unwrap_or_default(),
            dimension,
            spacing_m,
            end_time_s,
            gravity_m_per_s2,
            domain_min,
            domain_max,
            periodic,
            time,
            scheme,
            numerics_overrides: overrides,
            numerics,
            vtk_every_s,
            csv_every_s,
            warnings: warnings::yield_parameter_warnings(source_name, &materials),
            materials,
            regions,
            nozzles,
            bodies,
            stages,
            column,
            reduction: None,
        };
        if let Some(r) = &raw.reduction {
            reduction::read_reduction(&c, r, &mut case)?;
        }
        limits::check_limits(&c, &raw, &case)?;
        limits::check_surface_tension(&c, &raw, &case)?;
        Ok(case)
    }
}

/// The case must have something to move (a fluid region or a nozzle), and fluid densities
/// within what the pressure solver handles.
fn check_fluids(
    c: &Checker,
    raw: &RawCase,
    regions: &[Region],
    nozzles: &[NozzleSpec],
    materials: &[MaterialSpec],
) -> Result<(), CaseError> {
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
    Ok(())
}

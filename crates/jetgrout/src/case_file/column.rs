//! The `[column]` table, and the check that the grouting zone lies within the ground.

use super::CaseError;
use super::checker::Checker;
use super::material::material_index;
use super::raw::RawColumn;
use crate::model::{
    BodySpec, ColumnSpec, MaterialSpec, NozzleSpec, Plane, Region, RegionKind, RegionShape, RodJet,
    StageSpec, rod_jets,
};
use crate::units::Dimension;
use toml::Spanned;

/// The grout fraction from which the mixture is soilcrete, unless the case says otherwise:
/// Table 1 gives 87 L of slurry to a column of about 0.6 m³, a mean grout content of 0.14 at
/// most, so the threshold must lie well below it (docs/verification-jet.md, sensitivity).
pub const DEFAULT_GROUT_FRACTION: f64 = 0.1;

/// The `[column]` table: which materials are ground and grout, the rod, and in 2D the plane.
pub(super) fn read_column(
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
        grout_fraction: match &r.grout_fraction {
            Some(q) => match c.positive("column.grout_fraction", q, Dimension::Dimensionless)? {
                f if f <= 1.0 => f,
                f => {
                    return c.err(
                        "column.grout_fraction",
                        q.span(),
                        format!("is a fraction of the mixture, at most 1; got {f}"),
                    );
                }
            },
            None => DEFAULT_GROUT_FRACTION,
        },
    })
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
pub(super) fn check_grouting_zone(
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

/// Every jet on the rod ([`rod_jets`], as the reduced jets are checked) must be able to cut
/// the ground: its dynamic pressure ½ρu0² (Eq. 1) above the ground's yield value, where the
/// estimate's reach (the distance at which the decaying jet's ½ρu² falls to τy) is zero.
pub(super) fn check_jets_cut(
    c: &Checker,
    col: &ColumnSpec,
    span: std::ops::Range<usize>,
    materials: &[MaterialSpec],
    nozzles: &[NozzleSpec],
    stages: &[StageSpec],
) -> Result<(), CaseError> {
    let mps::Rheology::Bingham {
        yield_stress_pa: tau,
        ..
    } = materials[col.ground].rheology
    else {
        return Ok(());
    };
    for RodJet {
        key,
        material,
        speed_m_per_s: speed,
    } in rod_jets(stages, nozzles, col.body)
    {
        let m = &materials[material];
        let dynamic = 0.5 * m.density_kg_per_m3 * speed * speed;
        if dynamic <= tau {
            return c.err(
                &key,
                span,
                format!(
                    "the {} jet's dynamic pressure ½ρu² = {:.4} kPa ({speed:.3} m/s) is not above the ground's yield value of {:.4} kPa: it cannot cut the ground",
                    m.name,
                    dynamic / 1e3,
                    tau / 1e3
                ),
            );
        }
    }
    Ok(())
}

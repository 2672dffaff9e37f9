//! `[[region]]` tables: boxes, cylinders, balls, tanks and STL meshes of fluid, wall, void or
//! outlet.

use super::CaseError;
use super::checker::Checker;
use super::material::material_index;
use super::process::body_index;
use super::raw::{Q, RawRegion};
use crate::model::{BodySpec, MaterialSpec, Region, RegionKind, RegionShape};
use crate::units::{Dimension, Quantity, to_si};
use mps::mesh::TriangleMesh;
use std::path::Path;
use std::sync::Arc;
use toml::Spanned;

/// Reads every `[[region]]`, with the body a wall or an outlet belongs to.
pub(super) fn read_regions(
    c: &Checker,
    raw: &[Spanned<RawRegion>],
    dimension: usize,
    bodies: &[BodySpec],
    materials: &mut Vec<MaterialSpec>,
) -> Result<Vec<Region>, CaseError> {
    let mut regions = Vec::new();
    for (k, r) in raw.iter().enumerate() {
        let mut region = read_region(c, k, r, dimension, materials)?;

        region.body = body_index(c, bodies, &format!("region[{k}].body"), &r.get_ref().body)?;
        if region.body.is_some() && matches!(region.kind, RegionKind::Fluid | RegionKind::Void) {
            return c.err(
                &format!("region[{k}].body"),
                r.span(),
                "only a wall or an outlet can belong to a body",
            );
        }
        regions.push(region);
    }
    Ok(regions)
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
    // Only a regular file: a device or a pipe (`/dev/zero`) would be read forever.
    if path.exists() && !path.is_file() {
        return c.err(
            &key("file"),
            file.span(),
            format!("{} is not a regular file", path.display()),
        );
    }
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

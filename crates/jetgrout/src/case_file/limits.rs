//! Cases that read well but cannot run as meant, refused when the file is read, each naming
//! its key: a nozzle or a region outside the domain, a jet faster than the blow-up guard's
//! limit, a periodic length the kernel wraps onto itself, a fluid region smaller than a
//! particle, a surface tension the pressure solver does not apply.

use super::CaseError;
use super::checker::Checker;
use super::raw::RawCase;
use crate::model::{Case, RegionKind, RegionShape};
use mps::settings::PressureScheme;
use mps::terms::pressure::PressureGradient;

pub(super) fn check_limits(c: &Checker, raw: &RawCase, case: &Case) -> Result<(), CaseError> {
    let (lo, hi) = (&case.domain_min, &case.domain_max);
    let limit = case.numerics.max_velocity_m_per_s;
    // The case's nozzles, stages and regions are the file's, one for one, in its order.
    for (k, (n, raw_n)) in case.nozzles.iter().zip(&raw.nozzles).enumerate() {
        let r = raw_n.get_ref();
        if let Some(a) = (0..case.dimension)
            .find(|&a| !case.periodic[a] && !(lo[a]..=hi[a]).contains(&n.position_m[a]))
        {
            return c.err(
                &format!("nozzle[{k}].position"),
                r.position.span(),
                format!(
                    "lies outside [domain] along axis {a} ({} m, the domain spans {} to {} m): every particle it emits would leave at once",
                    n.position_m[a], lo[a], hi[a]
                ),
            );
        }
        if n.speed_m_per_s > limit {
            let (key, span) = match (&r.speed, &r.pressure) {
                (Some(s), _) => ("speed", s.span()),
                (_, Some(p)) => ("pressure", p.span()),
                _ => ("speed", raw_n.span()),
            };
            return c.err(
                &format!("nozzle[{k}].{key}"),
                span,
                fast(n.speed_m_per_s, limit),
            );
        }
    }
    for (k, (s, raw_s)) in case.stages.iter().zip(&raw.stages).enumerate() {
        if let Some(spray) = &s.spray
            && spray.speed_m_per_s > limit
        {
            let r = raw_s.get_ref();
            let span = r.pressure.as_ref().map_or(r.duration.span(), |p| p.span());
            return c.err(
                &format!("stage[{k}].pressure"),
                span,
                fast(spray.speed_m_per_s, limit),
            );
        }
    }
    let reach = case
        .numerics
        .re_number_density
        .max(case.numerics.re_laplacian)
        * case.spacing_m;
    if let Some(a) = (0..case.dimension).find(|&a| case.periodic[a] && hi[a] - lo[a] < 2.0 * reach)
    {
        return c.err(
            "domain.periodic",
            raw.domain.min.span(),
            format!(
                "axis {a} is periodic over {} m, less than twice the kernel radius ({reach} m): a particle would meet its own image; widen the domain along it",
                hi[a] - lo[a]
            ),
        );
    }
    // Tank walls as thick as the set-up builds them, and geometry::fill's own test.
    let thickness = mps::geometry::wall_thickness(reach, case.spacing_m);
    for (k, (region, raw_r)) in case.regions.iter().zip(raw.regions.get_ref()).enumerate() {
        if region.kind == RegionKind::Outlet {
            continue;
        }
        let domain = (lo.as_slice(), hi.as_slice());
        if let Some((a, r_lo, r_hi)) =
            region
                .shape
                .outside(case.dimension, domain, thickness, case.spacing_m)
        {
            let walls = if matches!(region.shape, RegionShape::Tank { .. }) {
                format!(", its walls {thickness} m thick included")
            } else {
                String::new()
            };
            return c.err(
                &format!("region[{k}]"),
                raw_r.span(),
                format!(
                    "({}) reaches {} to {} m along axis {a}{walls}, outside [domain] ({} to {} m); widen the domain or move the region",
                    region.shape.describe(),
                    r_lo,
                    r_hi,
                    lo[a],
                    hi[a]
                ),
            );
        }
        if region.kind != RegionKind::Fluid {
            continue;
        }
        if let Some(size) = smallest_extent(&region.shape)
            && size < case.spacing_m
        {
            return c.err(
                &format!("region[{k}]"),
                raw_r.span(),
                format!(
                    "is {size} m across, less than the particle spacing ({} m): it would hold no particle",
                    case.spacing_m
                ),
            );
        }
    }
    Ok(())
}

fn fast(speed: f64, limit: f64) -> String {
    format!(
        "gives a jet of {speed:.1} m/s, faster than [numerics] max_velocity = {limit} m/s, the speed at which a run is stopped as blown up; raise max_velocity above the jet"
    )
}

/// The smallest extent of a fluid shape (None for a tank, which holds no fluid itself).
fn smallest_extent(shape: &RegionShape) -> Option<f64> {
    match shape {
        RegionShape::Box { min, max } => Some(
            min.iter()
                .zip(max)
                .map(|(a, b)| b - a)
                .fold(f64::INFINITY, f64::min),
        ),
        RegionShape::Cylinder {
            radius_m, height_m, ..
        } => Some((2.0 * radius_m).min(*height_m)),
        RegionShape::Ball { radius_m, .. } => Some(2.0 * radius_m),
        _ => None,
    }
}

/// Surface tension set in the case file where the pressure solver does not apply it: with
/// the incremental scheme, or with the minimum-pressure gradient. A library material named
/// by a region carries its own surface tension, which the user did not set, so it is not
/// refused (docs/reliability.md).
pub(super) fn check_surface_tension(
    c: &Checker,
    raw: &RawCase,
    case: &Case,
) -> Result<(), CaseError> {
    let Some((name, q)) = raw.materials.iter().find_map(|(name, m)| {
        let q = m.surface_tension.as_ref()?;
        let set = case
            .materials
            .iter()
            .any(|s| &s.name == name && s.surface_tension_n_per_m > 0.0);
        set.then_some((name, q))
    }) else {
        return Ok(());
    };
    let why = if case.numerics.pressure_scheme == PressureScheme::Incremental {
        "the incremental pressure scheme does not apply it"
    } else if case.numerics.pressure_gradient != PressureGradient::Corrected {
        "the minimum-pressure gradient cannot pull a surface in"
    } else {
        return Ok(());
    };
    c.err(
        &format!("materials.{name}.surface_tension"),
        q.span(),
        format!(
            "is set, but {why}: surface tension needs [numerics] pressure_gradient = \"corrected\" and pressure_scheme = \"projection\" (or leave it out)"
        ),
    )
}

#[cfg(test)]
mod tests {
    use super::super::tests::{GOOD, error_of};

    const NOZZLE: &str =
        "\n[[nozzle]]\nmaterial = \"water\"\ndirection = [1, 0]\ndiameter = \"4 mm\"\n";

    /// Each case that cannot run as meant gets one message naming its key and line.
    #[test]
    fn cases_that_cannot_run_as_meant_are_refused_naming_the_key() {
        let outside = format!("{GOOD}{NOZZLE}position = [2.0, 0.2]\nspeed = \"10 m/s\"\n");
        let e = error_of(&outside);
        assert!(
            e.contains("nozzle[0].position") && e.contains("outside [domain] along axis 0"),
            "{e}"
        );
        let fast = format!("{GOOD}{NOZZLE}position = [0.1, 0.2]\npressure = \"200 MPa\"\n");
        let e = error_of(&fast);
        assert!(
            e.contains("nozzle[0].pressure")
                && e.contains("632.5 m/s")
                && e.contains("max_velocity = 500"),
            "{e}"
        );
        let narrow = GOOD
            .replace(
                "max = [1.1, 0.7]",
                "max = [1.1, 0.7]\nperiodic = [true, false]",
            )
            .replace("min = [-0.1, -0.1]", "min = [1.06, -0.1]")
            .replace(
                "min = [0, 0]\nmax = [1, 0.6]",
                "min = [0.97, 0]\nmax = [1.0, 0.6]",
            )
            .replace(
                "min = [0, 0]\nmax = [\"250 mm\", \"0.5 m\"]",
                "min = [0.98, 0]\nmax = [0.99, 0.5]",
            );
        let e = error_of(&narrow);
        assert!(
            e.contains("domain.periodic") && e.contains("axis 0 is periodic over"),
            "{e}"
        );
        let small = GOOD.replace(
            "max = [\"250 mm\", \"0.5 m\"]",
            "max = [\"5 mm\", \"0.5 m\"]",
        );
        let e = error_of(&small);
        assert!(
            e.contains("region[1]") && e.contains("less than the particle spacing"),
            "{e}"
        );
        let beyond = GOOD.replace("max = [1, 0.6]", "max = [1.2, 0.6]");
        let e = error_of(&beyond);
        assert!(
            e.contains("`region[0]`")
                && e.contains("along axis 0, its walls")
                && e.contains("outside [domain] (-0.1 to 1.1 m)"),
            "{e}"
        );
    }
}

//! The pictures of a jet grouting run an engineer reads: the top view at the depth of the
//! largest diameter with the measured circle and a scale (as the paper's Figure 15; for a 2D
//! section, revolved about the rod axis), a side section through the rod axis, views of the
//! column from four sides (Figure 14) and the diameter against depth.

use crate::model::Plane;
use crate::plots::{self, Layer, Plot, PlotError, Series, Style};
use crate::soilcrete::{self, Column, Tracker};
use mps::{Kind, NO_BODY, Simulation};
use std::f64::consts::{FRAC_PI_2, PI};
use std::path::{Path, PathBuf};

const GROUND: u32 = 0xc8b49a;
const SOILCRETE: u32 = 0xe0701c;
const OTHER_FLUID: u32 = 0x4f8fd0;
const WALL: u32 = 0x555555;

/// Which class a particle is drawn in.
fn class<const D: usize>(sim: &Simulation<D>, flags: &[f64], ground: usize, i: usize) -> usize {
    let p = &sim.particles;
    match (p.kind[i], flags[i] > 0.5) {
        (Kind::Fluid, true) => 1,
        (Kind::Fluid, false) if p.material[i] as usize == ground => 0,
        (Kind::Fluid, false) => 2,
        (Kind::Wall, _) => 3,
        (Kind::Dummy, _) => 4,
    }
}

fn layers(points: [Vec<(f64, f64)>; 4]) -> Vec<Layer> {
    let [ground, soilcrete, other, wall] = points;
    vec![
        Layer {
            label: "ground".into(),
            colour: GROUND,
            points: ground,
        },
        Layer {
            label: "soilcrete".into(),
            colour: SOILCRETE,
            points: soilcrete,
        },
        Layer {
            label: "water, grout, mud".into(),
            colour: OTHER_FLUID,
            points: other,
        },
        Layer {
            label: "rod and walls".into(),
            colour: WALL,
            points: wall,
        },
    ]
}

/// A scale bar of a round length near a fifth of `extent_m`.
fn scale_bar(extent_m: f64) -> f64 {
    let target = extent_m / 5.0;
    let decade = 10f64.powf(target.log10().floor());
    [5.0, 2.0, 1.0]
        .into_iter()
        .map(|m| m * decade)
        .find(|v| *v <= target)
        .unwrap_or(decade)
}

/// Particles whose coordinate `axis` lies within `half` of `at`, projected on `(a, b)`.
fn projected<const D: usize>(
    sim: &Simulation<D>,
    flags: &[f64],
    ground: usize,
    cut: Option<(usize, f64, f64)>,
    (a, b): (usize, usize),
) -> [Vec<(f64, f64)>; 4] {
    let p = &sim.particles;
    let mut out: [Vec<(f64, f64)>; 4] = Default::default();
    for i in 0..p.len() {
        let x = &p.position[i];
        if cut.is_some_and(|(axis, at, half)| (x[axis] - at).abs() > half) {
            continue;
        }
        let c = class(sim, flags, ground, i);
        if c < 4 {
            out[c].push((x[a], x[b]));
        }
    }
    out
}

/// The plan view of a vertical section at height `z_m`, revolved about the rod axis at
/// `axis_x_m`: the particles within half a spacing of `z_m` are swept round the axis, each
/// over the half plane of its own side of the section, with points about `l0` apart along
/// its circle. The section's jets do not turn, so this shows an axisymmetric column built
/// from the section's two radii, not a turning jet's cut. The tank's own walls (wall and
/// dummy particles of no body) are left out: the tank is not round.
fn revolved<const D: usize>(
    sim: &Simulation<D>,
    flags: &[f64],
    ground: usize,
    axis_x_m: f64,
    z_m: f64,
) -> [Vec<(f64, f64)>; 4] {
    let p = &sim.particles;
    let l0 = sim.config.kernel.spacing_m;
    let top = D - 1;
    let mut out: [Vec<(f64, f64)>; 4] = Default::default();
    for i in 0..p.len() {
        let x = &p.position[i];
        if (x[top] - z_m).abs() > 0.5 * l0 || (p.kind[i] != Kind::Fluid && p.body[i] == NO_BODY) {
            continue;
        }
        let c = class(sim, flags, ground, i);
        if c == 4 {
            continue;
        }
        let dx = x[0] - axis_x_m;
        let radius = dx.abs();
        let start = if dx >= 0.0 { -FRAC_PI_2 } else { FRAC_PI_2 };
        let n = ((PI * radius / l0).round() as usize).max(1);
        for k in 0..n {
            let theta = start + PI * (k as f64 + 0.5) / n as f64;
            out[c].push((axis_x_m + radius * theta.cos(), radius * theta.sin()));
        }
    }
    out
}

/// Writes the pictures into `dir`; returns their paths.
pub fn write<const D: usize>(
    dir: &Path,
    sim: &Simulation<D>,
    tracker: &Tracker,
    flags: &[f64],
    column: &Column,
) -> Result<Vec<PathBuf>, PlotError> {
    let spec = tracker.spec();
    let l0 = sim.config.kernel.spacing_m;
    let axis = sim.bodies[spec.body].centre_m;
    let extent = (0..D)
        .map(|a| sim.config.domain.max[a] - sim.config.domain.min[a])
        .fold(0.0, f64::max);
    let bar = scale_bar(extent);
    let largest = soilcrete::largest(&column.slices);
    let circle = |d: f64, what: &str| (axis[0], axis[1], 0.5 * d, format!("{what} {d:.3} m"));
    let mut written = Vec::new();
    let ground = spec.ground;
    let top = D - 1;
    if spec.plane != Plane::Vertical {
        let cut = match (spec.plane, largest) {
            (Plane::Solid, Some(s)) => Some((top, s.z_m, 0.5 * l0)),
            _ => None,
        };
        let depth = match cut {
            Some((_, z, _)) => format!(" at z = {z:.3} m"),
            None => String::new(),
        };
        let path = dir.join("top_view.png");
        plots::write_section_png(
            &format!(
                "Top view{depth}: column diameter {:.3} m",
                column.column_diameter_m
            ),
            ["x [m]", "y [m]"],
            &layers(projected(sim, flags, ground, cut, (0, 1))),
            &[
                circle(column.column_diameter_m, "area-equivalent diameter"),
                circle(column.calliper_diameter_m, "farthest particles (calliper)"),
            ],
            bar,
            &path,
        )?;
        written.push(path);
    }
    if let (Plane::Vertical, Some(s)) = (spec.plane, largest) {
        let path = dir.join("top_view.png");
        let centre = |d: f64, what: &str| (axis[0], 0.0, 0.5 * d, format!("{what} {d:.3} m"));
        plots::write_section_png(
            &format!(
                "Top view at z = {:.3} m, revolved from the section: diameter {:.3} m",
                s.z_m, column.column_diameter_m
            ),
            ["x [m]", "y [m] (revolved)"],
            &layers(revolved(sim, flags, ground, axis[0], s.z_m)),
            &[
                centre(column.column_diameter_m, "width-equivalent diameter"),
                centre(s.calliper_diameter_m, "farthest particles (calliper)"),
            ],
            bar,
            &path,
        )?;
        written.push(path);
    }
    if spec.plane != Plane::Horizontal {
        let cut = (D == 3).then_some((1, axis[1], 0.5 * l0));
        let path = dir.join("side_section.png");
        plots::write_section_png(
            &format!(
                "Section through the rod axis: height {:.3} m",
                column.column_height_m
            ),
            ["x [m]", "z [m]"],
            &layers(projected(sim, flags, ground, cut, (0, top))),
            &[],
            bar,
            &path,
        )?;
        written.push(path);
        let path = dir.join("diameter_depth.png");
        // Drawn downwards, as a borehole log: the level below the original surface.
        let depth = |z: f64| z - spec.surface_m;
        plots::write_png(
            &Plot {
                title: "Column diameter against depth".into(),
                x_label: "diameter [m]".into(),
                y_label: "level relative to the original ground surface [m]".into(),
                series: vec![
                    Series {
                        label: "area-equivalent".into(),
                        points: column
                            .slices
                            .iter()
                            .map(|s| (s.diameter_m, depth(s.z_m)))
                            .collect(),
                        style: Style::Line,
                    },
                    Series {
                        label: "farthest particles (calliper)".into(),
                        points: column
                            .slices
                            .iter()
                            .map(|s| (s.calliper_diameter_m, depth(s.z_m)))
                            .collect(),
                        style: Style::Dashed,
                    },
                ],
                x_range: None,
                y_range: None,
            },
            &path,
        )?;
        written.push(path);
    }
    if D == 3 {
        // The soilcrete seen from four sides: projections on vertical planes.
        for (k, name) in ["000", "090", "180", "270"].iter().enumerate() {
            let angle = k as f64 * std::f64::consts::FRAC_PI_2;
            let (s, c) = angle.sin_cos();
            let p = &sim.particles;
            let pts: Vec<(f64, f64)> = (0..p.len())
                .filter(|&i| flags[i] > 0.5)
                .map(|i| {
                    let x = &p.position[i];
                    let (dx, dy) = (x[0] - axis[0], x[1] - axis[1]);
                    (c * dx + s * dy, x[top])
                })
                .collect();
            if pts.is_empty() {
                continue;
            }
            let path = dir.join(format!("view_{name}.png"));
            plots::write_section_png(
                &format!("Soilcrete seen from {name}°"),
                ["across [m]", "z [m]"],
                &[Layer {
                    label: "soilcrete".into(),
                    colour: SOILCRETE,
                    points: pts,
                }],
                &[],
                bar,
                &path,
            )?;
            written.push(path);
        }
    }
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Case;
    use crate::run::build;

    /// A 3D block of ground holding a slurry cylinder (r = 0.1 m, 0.2 m high) round a rod:
    /// measured and drawn without running.
    #[test]
    fn a_3d_column_is_measured_and_drawn() {
        let text = r#"
dimension = 3
spacing = "20 mm"
end_time = 0.1
[domain]
min = [-0.3, -0.3, -0.1]
max = [0.3, 0.3, 0.5]
[materials.steel]
density = 7850
[materials.slurry]
density = 1500
viscosity = 0.28
[materials.ground]
density = 1600
yield_stress = "30 kPa"
plastic_viscosity = "17000 Pa s"
yield_parameter = 1e-4
[[body]]
name = "rod"
centre = [0, 0, 0.3]
[[region]]
kind = "fluid"
material = "ground"
min = [-0.2, -0.2, 0]
max = [0.2, 0.2, 0.4]
[[region]]
kind = "fluid"
material = "slurry"
shape = "cylinder"
base = [0, 0, 0.1]
radius = 0.1
height = 0.2
[[region]]
kind = "wall"
material = "steel"
shape = "cylinder"
base = [0, 0, 0.1]
radius = 0.02
height = 0.4
body = "rod"
[column]
ground = "ground"
grout = ["slurry"]
body = "rod"
rod_radius = "20 mm"
"#;
        let case = Case::from_toml(text, "column3d.toml").expect("valid case");
        let sim = build::<3>(&case).expect("builds");
        let tracker = Tracker::new(case.column.clone().unwrap(), &sim);
        let field = tracker.field(&sim);
        let flags = &field.soilcrete;
        let column = tracker.measure(&sim, &field);
        assert!((column.column_diameter_m - 0.2).abs() < 0.021, "{column:?}");
        assert!((column.column_height_m - 0.2).abs() < 1e-9, "{column:?}");
        assert_eq!(column.slices.len(), 10);
        assert!((column.depth_of_largest_m - 0.2).abs() <= 0.1 + 1e-9);
        let dir = std::env::temp_dir().join(format!("jetgrout-pictures-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let written = write(&dir, &sim, &tracker, flags, &column).expect("pictures");
        let names: Vec<String> = written
            .iter()
            .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
            .collect();
        assert_eq!(
            names,
            [
                "top_view.png",
                "side_section.png",
                "diameter_depth.png",
                "view_000.png",
                "view_090.png",
                "view_180.png",
                "view_270.png"
            ]
        );
        for p in &written {
            assert!(
                std::fs::metadata(p).unwrap().len() > 2000,
                "{}",
                p.display()
            );
        }
        std::fs::remove_dir_all(&dir).ok();
    }

    /// A 2D section with slurry 0.1 m either side of a rod in ground: its plan view is the
    /// section's rows swept round the axis, each side over its own half plane.
    #[test]
    fn a_vertical_section_is_revolved_into_a_top_view() {
        let text = r#"
dimension = 2
spacing = "20 mm"
end_time = 0.1
[domain]
min = [-0.4, -0.1]
max = [0.4, 0.5]
[materials.steel]
density = 7850
[materials.slurry]
density = 1500
viscosity = 0.28
[materials.ground]
density = 1600
yield_stress = "30 kPa"
plastic_viscosity = "17000 Pa s"
yield_parameter = 1e-4
[[body]]
name = "rod"
centre = [0, 0.3]
[[region]]
kind = "wall"
material = "steel"
min = [-0.4, -0.1]
max = [0.4, 0]
[[region]]
kind = "fluid"
material = "ground"
min = [-0.3, 0]
max = [0.3, 0.4]
[[region]]
kind = "fluid"
material = "slurry"
min = [-0.1, 0.1]
max = [0.1, 0.3]
[[region]]
kind = "wall"
material = "steel"
min = [-0.02, 0.1]
max = [0.02, 0.5]
body = "rod"
[column]
ground = "ground"
grout = ["slurry"]
body = "rod"
rod_radius = "20 mm"
plane = "vertical"
"#;
        let case = Case::from_toml(text, "section.toml").expect("valid case");
        let sim = build::<2>(&case).expect("builds");
        let tracker = Tracker::new(case.column.clone().unwrap(), &sim);
        let field = tracker.field(&sim);
        let flags = &field.soilcrete;
        let z = 0.21;
        let [ground, soilcrete, _, rod] = revolved(&sim, flags, 0, 0.0, z);
        assert!(!soilcrete.is_empty() && !rod.is_empty());
        let l0 = 0.02;
        let p = &sim.particles;
        let row = |i: usize| (p.position[i][1] - z).abs() <= 0.5 * l0;
        // Every particle of the row is swept over half a circle, about l0 between points.
        for (points, class_) in [(&soilcrete, 1), (&ground, 0), (&rod, 3)] {
            let expected: usize = (0..p.len())
                .filter(|&i| row(i) && super::class(&sim, flags, 0, i) == class_)
                .filter(|&i| p.kind[i] == Kind::Fluid || p.body[i] != NO_BODY)
                .map(|i| ((PI * p.position[i][0].abs() / l0).round() as usize).max(1))
                .sum();
            assert_eq!(points.len(), expected);
        }
        // Soilcrete radii are the section's, and both half planes are filled.
        let r_max = soilcrete.iter().map(|q| q.0.hypot(q.1)).fold(0.0, f64::max);
        let section_max = (0..p.len())
            .filter(|&i| row(i) && flags[i] > 0.5)
            .map(|i| p.position[i][0].abs())
            .fold(0.0, f64::max);
        assert!((r_max - section_max).abs() < 1e-12, "{r_max} {section_max}");
        for (sx, sy) in [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)] {
            assert!(soilcrete.iter().any(|q| q.0 * sx > 0.0 && q.1 * sy > 0.0));
        }
        // The tank's floor (no body) is left out, the rod is kept.
        assert!(rod.iter().all(|q| q.0.hypot(q.1) <= 0.02 + 1e-9));
        let column = tracker.measure(&sim, &field);
        let dir = std::env::temp_dir().join(format!("jetgrout-section-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let written = write(&dir, &sim, &tracker, flags, &column).expect("pictures");
        assert!(dir.join("top_view.png").is_file(), "{written:?}");
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn scale_bars_are_round() {
        assert_eq!(scale_bar(1.0), 0.2);
        assert_eq!(scale_bar(2.4), 0.2);
        assert_eq!(scale_bar(3.0), 0.5);
        assert_eq!(scale_bar(0.1), 0.02);
    }
}

//! The case reader against good and bad input: SI values, defaults, and messages that
//! name the key and line.

use crate::model::{Case, Plane, RegionKind, RegionShape};
use mps::Rheology;

pub(super) const GOOD: &str = r#"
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
    assert_eq!(c.time.first_step_s, None);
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
    assert_eq!(c.time.first_step_s, Some(1e-3));
    let e = error_of(&ramp("\"0.1 s\""));
    assert!(
        e.contains("time.first_step") && e.contains("outside the allowed range"),
        "{e}"
    );
}

const BINGHAM: &str = "[materials.soil]\ndensity = 1600\nyield_stress = \"30 kPa\"\nplastic_viscosity = \"17000 Pa s\"\nCY\n[materials.water]";

pub(super) fn with_soil(cy: &str) -> String {
    GOOD.replace("[materials.water]", &BINGHAM.replace("CY", cy))
        .replace(
            "kind = \"fluid\"\nmaterial = \"water\"",
            "kind = \"fluid\"\nmaterial = \"soil\"",
        )
}

/// Surface tension with the minimum-pressure gradient, which cannot pull a surface in, or
/// with the incremental scheme, which does not apply it, is refused, naming the key and its
/// line; with the corrected gradient in the classic projection it is read.
#[test]
fn surface_tension_the_pressure_solver_does_not_apply_is_refused() {
    let text = GOOD.replace(
        "viscosity = \"1 mPa s\"",
        "viscosity = \"1 mPa s\"\nsurface_tension = \"72 mN/m\"",
    );
    let line = text
        .lines()
        .position(|l| l.starts_with("surface_tension"))
        .unwrap()
        + 1;
    let e = error_of(&text);
    assert!(
        e.contains(&format!(
            "case.toml:{line}: `materials.water.surface_tension`"
        )) && e.contains("minimum-pressure gradient"),
        "{e}"
    );
    let corrected = format!("{text}[numerics]\npressure_gradient = \"corrected\"\n");
    let c = Case::from_toml(&corrected, "c.toml").unwrap();
    assert!((c.materials[0].surface_tension_n_per_m - 0.072).abs() < 1e-15);
    let incremental = format!("{corrected}pressure_scheme = \"incremental\"\n");
    assert!(error_of(&incremental).contains("incremental"));
    // The library's water carries a surface tension the user never set: no refusal.
    let library = GOOD.replace(
        "[materials.water]\ndensity = 1000\nviscosity = \"1 mPa s\"\n",
        "",
    );
    let c = Case::from_toml(&library, "c.toml").unwrap();
    assert!(c.materials.iter().any(|m| m.surface_tension_n_per_m > 0.0));
    assert!(c.warnings.is_empty(), "{:?}", c.warnings);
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

pub(super) fn error_of(text: &str) -> String {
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
    let c = Case::from_toml(&format!("{GOOD}{on_rod}{stage}flow = \"80 L/min\"\n"), "c").unwrap();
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
        e.contains("case.toml:6: `numerics.wall_pressure`")
            && e.contains("unknown variant `mirrored`, expected `solved` or `extrapolated`"),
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
    assert_eq!(col.grout_fraction, 0.1);
    assert_eq!(c.regions[1].kind, RegionKind::Void);
    let c = Case::from_toml(
        &grouting(
            BORE_AND_LIFT,
            "plane = \"vertical\"\ngrout_fraction = \"25 %\"",
        ),
        "g",
    )
    .unwrap();
    assert_eq!(c.column.unwrap().grout_fraction, 0.25);
    for bad in ["1.5", "0", "-0.1"] {
        let e = error_of(&grouting(
            BORE_AND_LIFT,
            &format!("plane = \"vertical\"\ngrout_fraction = {bad}"),
        ));
        assert!(e.contains("column.grout_fraction"), "{e}");
    }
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
        e.contains("stage[1]") && e.contains("deeper than the ground") && e.contains("nozzle[0]"),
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
    let weak = BORE_AND_LIFT.replace("pressure = \"18 MPa\"", "pressure = \"20 kPa\"");
    let e = error_of(&grouting(&weak, "plane = \"vertical\""));
    assert!(
        e.contains("stage[1].pressure") && e.contains("cannot cut the ground"),
        "{e}"
    );
    // A nozzle with its own jet (no stage drives its body), too weak for the ground.
    let slab = crate::cases::find("jet-cutting-2d").unwrap();
    assert!(slab.contains("pressure = \"18 MPa\""));
    let e = error_of(&slab.replace("pressure = \"18 MPa\"", "pressure = \"20 kPa\""));
    assert!(
        e.contains("nozzle[0].pressure") && e.contains("cannot cut the ground"),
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
    // A device would be read forever: only a regular file is opened.
    let e = Case::from_toml(&stl_case(&dir, "/dev/zero"), &name)
        .unwrap_err()
        .to_string();
    assert!(e.contains("/dev/zero is not a regular file"), "{e}");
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

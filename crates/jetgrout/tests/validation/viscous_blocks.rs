//! Issue 3, validations 3 and 4: very viscous and rigid materials at rest under gravity, at
//! the large time steps the implicit viscosity allows.
//!
//! - A Newtonian fluid of 1e4 Pa·s and the ground of Table 2 at rest in a tank: stable, with
//!   spurious speeds below a stated creep bound.
//! - A free-standing block of ground 1.0 m high (τy = 30 kPa): keeps its shape, the top
//!   settling less than 1 % of the height in 10 s; with τy = 500 Pa it slumps. The undrained
//!   critical height of a vertical cut, Hc ≈ 3.8 τy/(ρg) (Taylor 1948; 3.83 c/γ for a
//!   vertical cut in φ = 0 soil), is 7.3 m for 30 kPa and 0.12 m for 500 Pa.

use crate::common;

use crate::common::{save, save_csv};
use jetgrout::model::Case;
use jetgrout::plots::{Plot, Series, Style};
use jetgrout::run::build;
use mps::{Kind, Simulation};

/// One run's result: the simulation, how far the top fell (m), the largest speed after the
/// first 0.5 s (m/s), the viscosity iterations of one more step, and the history of
/// (t, top fall, largest speed) at every step.
struct Run {
    sim: Simulation<2>,
    settle_m: f64,
    speed_m_per_s: f64,
    iterations: u64,
    history: Vec<(f64, f64, f64)>,
}

fn top_and_speed(sim: &Simulation<2>) -> (f64, f64) {
    let p = &sim.particles;
    (0..p.len())
        .filter(|&i| p.kind[i] == Kind::Fluid)
        .fold((f64::MIN, 0.0f64), |(top, v), i| {
            (top.max(p.position[i][1]), v.max(p.velocity[i].norm()))
        })
}

fn run(text: &str, name: &str, until_s: f64) -> Run {
    let c = Case::from_toml(text, name).unwrap_or_else(|e| panic!("{e}"));
    let mut sim = build::<2>(&c).unwrap();
    let (top0, _) = top_and_speed(&sim);
    let mut worst_speed: f64 = 0.0;
    let mut history = Vec::new();
    common::run_to(&mut sim, until_s, |s| {
        let (top, v) = top_and_speed(s);
        history.push((s.time_s(), top0 - top, v));
        // Ignore the first 0.5 s, in which gravity is switched on.
        if s.time_s() > 0.5 {
            worst_speed = worst_speed.max(v);
        }
    });
    let report = sim.step(1.0).unwrap();
    let iterations = report.viscosity.map_or(0, |s| s.iterations) as u64;
    let (top, _) = top_and_speed(&sim);
    Run {
        sim,
        settle_m: top0 - top,
        speed_m_per_s: worst_speed,
        iterations,
        history,
    }
}

/// Writes the history of a run as CSV and its largest speed against time (log10) as PNG.
fn save_speed(file: &str, title: &str, label: &str, r: &Run, bound_m_per_s: f64) {
    let speed = r
        .history
        .iter()
        .map(|&(t, _, v)| (t, v.max(1e-12).log10()))
        .collect();
    save(
        &Plot {
            title: title.into(),
            x_label: "t (s)".into(),
            y_label: "log10 of the largest speed (m/s)".into(),
            series: vec![
                Series {
                    label: label.into(),
                    points: speed,
                    style: Style::Line,
                },
                Series {
                    label: "creep bound".into(),
                    points: vec![(0.0, bound_m_per_s.log10()), (10.0, bound_m_per_s.log10())],
                    style: Style::Dashed,
                },
            ],
            x_range: Some((0.0, 10.0)),
            y_range: None,
        },
        &format!("{file}.png"),
    );
    save_history(&format!("{file}.csv"), r);
}

fn save_history(file: &str, r: &Run) {
    let rows: Vec<Vec<f64>> = r.history.iter().map(|&(t, d, v)| vec![t, d, v]).collect();
    save_csv(file, "t_s,top_fall_m,max_speed_m_per_s", &rows);
}

const TANK: &str = r#"
name = "viscous-tank"
dimension = 2
spacing = "25 mm"
end_time = "10 s"
[domain]
min = ["-0.1 m", "-0.1 m"]
max = ["0.6 m", "0.8 m"]
[time]
max_step = "50 ms"
[output]
vtk_every = "1 s"
[materials.wall]
density = 1000
[[region]]
kind = "tank"
material = "wall"
min = [0, 0]
max = ["0.5 m", "0.7 m"]
[[region]]
kind = "fluid"
material = "MATERIAL"
min = [0, 0]
max = ["0.5 m", "0.5 m"]
"#;

/// Runs `material` at rest in the tank for 10 s at steps of up to 50 ms (`numerics` and
/// `time` are added to those sections) and checks it stays put: creep speed below `creep_bound_m_per_s` after the first 0.5 s, the top within 1 % of
/// the height, no particle lost.
fn at_rest(material: &str, creep_bound_m_per_s: f64, numerics: &str, time: &str) {
    let text = TANK
        .replace("[time]", &format!("[numerics]\n{numerics}\n[time]\n{time}"))
        .replace(
            "[materials.wall]",
            "[materials.syrup]\ndensity = 1000\nviscosity = \"1e4 Pa s\"\n[materials.wall]",
        )
        .replace("MATERIAL", material);
    let r = run(&text, material, 10.0);
    save_speed(
        &format!("at-rest-{material}"),
        &format!("{material} at rest in a tank, steps of up to 50 ms"),
        material,
        &r,
        creep_bound_m_per_s,
    );
    let (sim, settle, speed, iterations) = (&r.sim, r.settle_m, r.speed_m_per_s, r.iterations);
    println!(
        "{material} at rest: {} steps in 10 s (mean dt {:.3} s), top settled {:.3e} m, largest speed after 0.5 s {speed:.3e} m/s, viscosity PCG {iterations} iterations",
        sim.steps(),
        10.0 / sim.steps() as f64,
        settle
    );
    assert_eq!(sim.removed(), 0, "{material}");
    assert!(
        speed < creep_bound_m_per_s,
        "{material}: spurious speed {speed:.3e} m/s"
    );
    assert!(
        settle.abs() < 0.01 * 0.5,
        "{material}: top moved {settle:.3e} m"
    );
    assert!(sim.steps() < 1000, "{material}: the time step collapsed");
}

/// The ground of Table 2 (rigid viscosity 8.5e7 Pa·s). Creep bound 1e-4 m/s: 0.2 l0 per
/// 50 ms step would need 0.1 m/s; a rigid material should not move at all.
#[test]
fn ground_stays_at_rest_in_a_tank() {
    at_rest("ground-60kPa", 1e-4, "", "");
}

/// A Newtonian fluid of 1e4 Pa·s with the same bound, run on the creeping-flow scheme of the
/// compression test (incremental pressure, stress-form viscosity, corrected gradient,
/// extrapolated walls) and a start-up ramp from 1 ms. Without the ramp the first 50 ms step
/// meets gravity with no pressure to balance it, and the speed after 0.5 s is 2.9e-3 m/s.
#[test]
fn very_viscous_newtonian_fluid_stays_at_rest_in_a_tank() {
    at_rest(
        "syrup",
        1e-4,
        "scheme = \"creeping-flow\"",
        "first_step = \"1 ms\"",
    );
}

const BLOCK: &str = r#"
name = "ground-block"
dimension = 2
spacing = "25 mm"
end_time = "10 s"
[domain]
min = ["-2.0 m", "-0.1 m"]
max = ["2.5 m", "1.2 m"]
[time]
max_step = "STEP"
[output]
vtk_every = "1 s"
[materials.soil]
density = 1600
yield_stress = "YIELD"
plastic_viscosity = "17000 Pa s"
yield_parameter = 1e-4
[materials.floor]
density = 1600
[[region]]
kind = "wall"
material = "floor"
min = ["-2.0 m", "-0.1 m"]
max = ["2.5 m", 0]
[[region]]
kind = "fluid"
material = "soil"
min = [0, 0]
max = ["0.5 m", "1.0 m"]
"#;

#[test]
fn free_standing_ground_block_keeps_its_shape_and_a_weak_one_slumps() {
    let rho_g = 1600.0 * 9.81;
    let strong_run = run(
        &BLOCK.replace("YIELD", "30 kPa").replace("STEP", "50 ms"),
        "block 30 kPa",
        10.0,
    );
    let (strong, settle, it) = (&strong_run.sim, strong_run.settle_m, strong_run.iterations);
    println!(
        "block τy = 30 kPa (Hc = {:.2} m): top settled {:.3e} m = {:.3}% of 1 m in 10 s, {} steps, viscosity PCG {it}",
        3.8 * 30e3 / rho_g,
        settle,
        100.0 * settle,
        strong.steps()
    );
    assert!(settle < 0.01, "the 30 kPa block settled {settle:.3e} m");
    let weak = run(
        // It flows, so its step is the flow's: 10 ms (at 50 ms single surface particles
        // are thrown off the slumping block).
        &BLOCK.replace("YIELD", "500 Pa").replace("STEP", "10 ms"),
        "block 500 Pa",
        10.0,
    );
    let slump = weak.settle_m;
    let fall = |r: &Run| -> Vec<(f64, f64)> { r.history.iter().map(|&(t, d, _)| (t, d)).collect() };
    save(
        &Plot {
            title: "Free-standing ground block, 1.0 m high: fall of its top".into(),
            x_label: "t (s)".into(),
            y_label: "fall of the top (m)".into(),
            series: vec![
                Series {
                    label: "τy = 30 kPa (Hc = 7.3 m), steps of 50 ms".into(),
                    points: fall(&strong_run),
                    style: Style::Line,
                },
                Series {
                    label: "τy = 500 Pa (Hc = 0.12 m), steps of 10 ms".into(),
                    points: fall(&weak),
                    style: Style::Dashed,
                },
            ],
            x_range: Some((0.0, 10.0)),
            y_range: None,
        },
        "ground-block-top.png",
    );
    save_history("ground-block-30kPa.csv", &strong_run);
    save_history("ground-block-500Pa.csv", &weak);
    println!(
        "block τy = 500 Pa (Hc = {:.2} m): top fell {slump:.3} m in 10 s",
        3.8 * 500.0 / rho_g
    );
    assert!(slump > 0.3, "the 500 Pa block did not slump ({slump:.3} m)");
}

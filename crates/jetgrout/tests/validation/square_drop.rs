//! Issue 3, validation 5: a 2D square drop without gravity relaxes to a circle under
//! surface tension, and the pressure inside matches the Laplace pressure σ/R within 8 %.
//! The pressure of a projection method swings from step to step, so the inside pressure is
//! the mean over the steps of the second half of the run. The bars are the measured error
//! plus its scatter (docs/validation.md, surface tension): the pressure 4.3 % off, with a
//! standard error of 3.3 % for a mean over one second; the outline round to 1.4 % of R; the
//! centre, which symmetry keeps, within 1e-11 m.

use crate::common::{case, run_to, save, save_csv};
use jetgrout::plots::{Plot, Series, Style};
use jetgrout::run::build;
use mps::{Kind, Simulation, Vect};

const SECTORS: usize = 32;

/// Centre of the drop, radius of the circle of equal area, and mean pressure within R/2.
fn drop_state(sim: &Simulation<2>) -> (Vect<2>, f64, f64) {
    let p = &sim.particles;
    let fluid: Vec<usize> = (0..p.len()).filter(|&i| p.kind[i] == Kind::Fluid).collect();
    let n = fluid.len() as f64;
    let centre = fluid.iter().map(|&i| p.position[i]).sum::<Vect<2>>() / n;
    let l0 = sim.config.kernel.spacing_m;
    let radius = (n * l0 * l0 / std::f64::consts::PI).sqrt();
    let inner: Vec<f64> = fluid
        .iter()
        .filter(|&&i| (p.position[i] - centre).norm() < 0.5 * radius)
        .map(|&i| p.pressure[i])
        .collect();
    (
        centre,
        radius,
        inner.iter().sum::<f64>() / inner.len() as f64,
    )
}

#[test]
fn square_drop_relaxes_to_a_circle_at_the_laplace_pressure() {
    let c = case("square-drop");
    let mut sim = build::<2>(&c).unwrap();
    let fluid_points = |s: &Simulation<2>| -> Vec<(f64, f64)> {
        let p = &s.particles;
        (0..p.len())
            .filter(|&i| p.kind[i] == Kind::Fluid)
            .map(|i| (1e3 * p.position[i][0], 1e3 * p.position[i][1]))
            .collect()
    };
    let start = fluid_points(&sim);
    let sigma = c.materials[0].surface_tension_n_per_m;
    let (mut sum, mut steps) = (0.0, 0);
    let mut history = Vec::new();
    run_to(&mut sim, c.end_time_s, |s| {
        let (_, radius, inside) = drop_state(s);
        if s.time_s() > 0.5 * c.end_time_s {
            sum += inside;
            steps += 1;
        }
        if s.steps() % 20 == 0 {
            history.push(vec![s.time_s(), inside, sigma / radius]);
        }
    });
    save_csv(
        "square-drop-pressure.csv",
        "t_s,inside_pa,laplace_pa",
        &history,
    );
    let (centre, radius, _) = drop_state(&sim);
    let circle: Vec<(f64, f64)> = (0..=72)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / 72.0;
            (1e3 * radius * a.cos(), 1e3 * radius * a.sin())
        })
        .collect();
    save(
        &Plot {
            title: "Square drop: particles at t = 0 and t = 2 s".into(),
            x_label: "x (mm)".into(),
            y_label: "y (mm)".into(),
            series: vec![
                Series {
                    label: "t = 0".into(),
                    points: start,
                    style: Style::Markers,
                },
                Series {
                    label: "t = 2 s".into(),
                    points: fluid_points(&sim),
                    style: Style::Markers,
                },
                Series {
                    label: "circle of equal area".into(),
                    points: circle,
                    style: Style::Line,
                },
            ],
            x_range: Some((-40.0, 40.0)),
            y_range: Some((-40.0, 40.0)),
        },
        "square-drop-shape.png",
    );
    save(
        &Plot {
            title: "Square drop: mean pressure inside R/2".into(),
            x_label: "t (s)".into(),
            y_label: "pressure (Pa)".into(),
            series: vec![
                Series {
                    label: "jetgrout (every 20th step)".into(),
                    points: history.iter().map(|r| (r[0], r[1])).collect(),
                    style: Style::Line,
                },
                Series {
                    label: "Laplace pressure σ/R".into(),
                    points: history.iter().map(|r| (r[0], r[2])).collect(),
                    style: Style::Dashed,
                },
            ],
            x_range: Some((0.0, c.end_time_s)),
            y_range: Some((0.0, 60.0)),
        },
        "square-drop-pressure.png",
    );
    let inside = sum / steps as f64;
    let laplace = sigma / radius;
    let error = (inside - laplace).abs() / laplace;
    // The outline: the outermost particle of each of 32 angular sectors.
    let p = &sim.particles;
    let mut outline = [0.0f64; SECTORS];
    for i in (0..p.len()).filter(|&i| p.kind[i] == Kind::Fluid) {
        let r = p.position[i] - centre;
        let angle = r[1].atan2(r[0]) + std::f64::consts::PI;
        let k = ((angle / std::f64::consts::TAU * SECTORS as f64) as usize).min(SECTORS - 1);
        outline[k] = outline[k].max(r.norm());
    }
    let mean_r = outline.iter().sum::<f64>() / SECTORS as f64;
    let spread =
        (outline.iter().map(|r| (r - mean_r).powi(2)).sum::<f64>() / SECTORS as f64).sqrt();
    let l0 = c.spacing_m;
    println!(
        "square drop: R = {radius:.4} m, outline radius {mean_r:.4} ± {spread:.4} m, inside pressure {inside:.2} Pa (mean of {steps} steps) against σ/R = {laplace:.2} Pa ({:.1}% off); centre at ({:.2e}, {:.2e}) m",
        100.0 * error,
        centre[0],
        centre[1]
    );
    assert_eq!(sim.removed(), 0);
    assert!(centre.norm() < 1e-3 * l0, "the drop drifted to {centre:?}");
    assert!(spread < 0.025 * radius, "not round: spread {spread:.4} m");
    assert!(
        error < 0.08,
        "Laplace pressure off by {:.0}%",
        100.0 * error
    );
}

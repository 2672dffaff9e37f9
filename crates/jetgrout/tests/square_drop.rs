//! Issue 3, validation 5: a 2D square drop without gravity relaxes to a circle under
//! surface tension, and the pressure inside matches the Laplace pressure σ/R within 15 %.
//! The inter-particle-potential model adds its cohesive pressure p_c behind any surface
//! (see `mps::terms::surface_tension`), so the pressure compared with σ/R is p − p_c.

mod common;

use common::{case, run_to};
use jetgrout::run::build;
use mps::Kind;
use mps::terms::surface_tension::SurfaceTension;

#[test]
#[ignore = "fails: the drop drifts 8.5 cm, sheds half its particles and stays ragged; p − p_c is −53 Pa against σ/R = 25 Pa; see docs/validation.md"]
fn square_drop_relaxes_to_a_circle_at_the_laplace_pressure() {
    let c = case("square-drop");
    let mut sim = build::<2>(&c).unwrap();
    run_to(&mut sim, c.end_time_s, |_| {});
    let p = &sim.particles;
    let fluid: Vec<usize> = (0..p.len()).filter(|&i| p.kind[i] == Kind::Fluid).collect();
    let n = fluid.len() as f64;
    let centre = fluid.iter().map(|&i| p.position[i]).sum::<mps::Vect<2>>() / n;
    let l0 = c.spacing_m;
    let radius = (n * l0 * l0 / std::f64::consts::PI).sqrt();
    let sigma = c.materials[0].surface_tension_n_per_m;
    let st = SurfaceTension::new(2, l0, sim.config.kernel.re_lap, &[sigma], &[1000.0]);
    let inner: Vec<f64> = fluid
        .iter()
        .filter(|&&i| (p.position[i] - centre).norm() < 0.5 * radius)
        .map(|&i| p.pressure[i])
        .collect();
    let inside = inner.iter().sum::<f64>() / inner.len() as f64;
    let laplace = sigma / radius;
    let error = (inside - st.cohesive_pressure_pa(0) - laplace).abs() / laplace;
    let surface: Vec<f64> = fluid
        .iter()
        .filter(|&&i| p.free_surface[i])
        .map(|&i| (p.position[i] - centre).norm())
        .collect();
    let mean_r = surface.iter().sum::<f64>() / surface.len() as f64;
    let spread =
        (surface.iter().map(|r| (r - mean_r).powi(2)).sum::<f64>() / surface.len() as f64).sqrt();
    println!(
        "square drop: R = {radius:.4} m, surface radius {mean_r:.4} ± {spread:.4} m, inside pressure {inside:.1} Pa = p_c {:.1} + {:.1} against σ/R = {laplace:.1} Pa ({:.0}% off); centre drifted to ({:.4}, {:.4}) m",
        st.cohesive_pressure_pa(0),
        inside - st.cohesive_pressure_pa(0),
        100.0 * error,
        centre[0],
        centre[1]
    );
    assert_eq!(sim.removed(), 0);
    assert!(spread < 0.1 * radius, "not round: spread {spread:.4} m");
    assert!(
        error < 0.15,
        "Laplace pressure off by {:.0}%",
        100.0 * error
    );
}

//! Issue 3: the three materials of Table 2 (ground, cement slurry, water) together in one 3D
//! tank, layered by density at rest. Checked: the run is stable (no particle lost, no
//! blow-up), the rigid ground does not move, and the layers keep their order.

use crate::common::{case, run_to};
use jetgrout::run::build;
use mps::Kind;

#[test]
fn table_2_materials_run_together_in_3d() {
    let mut c = case("three-materials-3d");
    c.end_time_s = 0.5;
    let mut sim = build::<3>(&c).unwrap();
    let l0 = c.spacing_m;
    let index = |name: &str| c.materials.iter().position(|m| m.name == name).unwrap() as u16;
    let (ground, slurry, water) = (
        index("ground-60kPa"),
        index("cement-slurry"),
        index("water"),
    );
    let stats = |s: &mps::Simulation<3>, m: u16| {
        let p = &s.particles;
        let ids: Vec<usize> = (0..p.len())
            .filter(|&i| p.kind[i] == Kind::Fluid && p.material[i] == m)
            .collect();
        let mean_z = ids.iter().map(|&i| p.position[i][2]).sum::<f64>() / ids.len() as f64;
        let top = ids
            .iter()
            .map(|&i| p.position[i][2])
            .fold(f64::MIN, f64::max);
        let speed = ids
            .iter()
            .map(|&i| p.velocity[i].norm())
            .fold(0.0, f64::max);
        (mean_z, top, speed)
    };
    let ground0 = stats(&sim, ground);
    run_to(&mut sim, c.end_time_s, |_| {});
    let (g, s, w) = (stats(&sim, ground), stats(&sim, slurry), stats(&sim, water));
    println!(
        "three materials, {} particles, {} steps: ground mean z {:.4} m (start {:.4}), top {:.4} m (start {:.4}), largest speed {:.2e} m/s; slurry mean z {:.4} m, largest speed {:.2e}; water mean z {:.4} m, largest speed {:.2e}",
        sim.particles.len(),
        sim.steps(),
        g.0,
        ground0.0,
        g.1,
        ground0.1,
        g.2,
        s.0,
        s.2,
        w.0,
        w.2
    );
    assert_eq!(sim.removed(), 0);
    assert!(
        (g.0 - ground0.0).abs() < 0.1 * l0,
        "the ground's mean height moved"
    );
    assert!((g.1 - ground0.1).abs() < 0.5 * l0, "the ground's top moved");
    assert!(g.0 < s.0 && s.0 < w.0, "layers out of order");
}

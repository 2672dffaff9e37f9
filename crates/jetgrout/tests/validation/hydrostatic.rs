//! Validation 2: a hydrostatic water tank in 2D and 3D. After settling, the layer-mean
//! pressure matches ρ g h (h below the free-surface layer, where p = 0 is imposed) within 5%
//! below the first two layers; no particle leaves the tank; the kinetic energy decays.
//!
//! Issue 3, validation 6: water over cement slurry (`two-layers`): the layer-mean pressure
//! matches the layered ρ g h within 5 % below the first two layers, and the layers stay in
//! order.

use crate::common::{case, run_to, save_against_reference, save_csv};
use jetgrout::run::build;
use mps::Kind;

/// Layer means of pressure against depth below the top layer (`top`, the highest fluid
/// particle), each beside `exact(depth)`: rows (depth, mean, exact) and the largest relative
/// error below the first two layers.
fn layer_profile<const D: usize>(
    p: &mps::Particles<D>,
    fluid: &[usize],
    top: f64,
    l0: f64,
    exact: impl Fn(f64) -> f64,
) -> (Vec<Vec<f64>>, f64) {
    let layers = ((top / l0).round() as usize) + 1;
    let mut sums = vec![(0.0, 0usize); layers];
    for &i in fluid {
        let k = ((top - p.position[i][D - 1]) / l0).round().max(0.0) as usize;
        if k < layers {
            sums[k].0 += p.pressure[i];
            sums[k].1 += 1;
        }
    }
    let mut rows = Vec::new();
    let mut worst: f64 = 0.0;
    for (k, (s, n)) in sums.iter().enumerate().filter(|(_, (_, n))| *n > 0) {
        let depth = k as f64 * l0;
        let mean = s / *n as f64;
        let reference = exact(depth);
        if k >= 2 {
            worst = worst.max((mean - reference).abs() / reference);
        }
        rows.push(vec![depth, mean, reference]);
    }
    (rows, worst)
}

fn check<const D: usize>(name: &str, settle_s: f64) {
    let c = case(name);
    let mut sim = build::<D>(&c).unwrap();
    let l0 = c.spacing_m;
    let mut energy = Vec::new();
    run_to(&mut sim, settle_s, |s| {
        energy.push((s.time_s(), s.fluid_energy().0))
    });
    let p = &sim.particles;
    let fluid: Vec<usize> = (0..p.len()).filter(|&i| p.kind[i] == Kind::Fluid).collect();
    let top = fluid
        .iter()
        .map(|&i| p.position[i][D - 1])
        .fold(f64::MIN, f64::max);
    let (rows, worst) = layer_profile(p, &fluid, top, l0, |h| 1000.0 * 9.81 * h);
    let tank = &c.regions[0].shape;
    let jetgrout::model::RegionShape::Tank {
        inner_min,
        inner_max,
        ..
    } = tank
    else {
        panic!("tank first")
    };
    let inside = fluid.iter().all(|&i| {
        (0..D).all(|a| {
            let x = p.position[i][a];
            x > inner_min[a] && (a == D - 1 || x < inner_max[a])
        })
    });
    let peak = energy.iter().map(|e| e.1).fold(0.0, f64::max);
    let last = energy.last().unwrap().1;
    println!(
        "{name}: worst layer error below two layers {:.2}%, kinetic energy peak {peak:.3e} J, final {last:.3e} J, removed {}",
        100.0 * worst,
        sim.removed()
    );
    save_csv(
        &format!("{name}-pressure.csv"),
        "depth_m,pressure_pa,rho_g_h_pa",
        &rows,
    );
    save_against_reference(
        &format!("{name}-pressure.png"),
        format!("{name}: pressure against depth after {settle_s} s"),
        ("depth below free-surface layer (m)", "pressure (Pa)"),
        rows.iter().map(|r| (r[0], r[1])).collect(),
        "ρgh",
        rows.iter().map(|r| (r[0], r[2])).collect(),
    );
    assert!(
        worst < 0.05,
        "{name}: layer pressure off ρgh by {:.2}%",
        100.0 * worst
    );
    assert_eq!(sim.removed(), 0);
    assert!(inside, "{name}: a fluid particle left the tank");
    assert!(
        last < 0.05 * peak,
        "{name}: kinetic energy did not decay ({last:.3e} of peak {peak:.3e})"
    );
}

#[test]
fn hydrostatic_tank_2d() {
    check::<2>("hydrostatic", 1.5);
}

#[test]
fn hydrostatic_tank_3d() {
    check::<3>("hydrostatic-3d", 1.0);
}

/// Water over the cement slurry of Table 2 (`two-layers`), 1.5 s: layer-mean pressure
/// against ρ_w g h in the water and ρ_w g h_w + ρ_s g (h − h_w) below the interface, h below
/// the free-surface layer; h_w is the interface's depth, midway between the lowest water and
/// the highest slurry particle.
#[test]
fn water_over_slurry_follows_the_layered_rho_g_h() {
    let c = case("two-layers");
    let mut sim = build::<2>(&c).unwrap();
    let l0 = c.spacing_m;
    let mut fastest: f64 = 0.0;
    run_to(&mut sim, c.end_time_s, |s| {
        if s.time_s() > 0.5 {
            let q = &s.particles;
            let v = (0..q.len())
                .filter(|&i| q.kind[i] == Kind::Fluid)
                .map(|i| q.velocity[i].norm())
                .fold(0.0, f64::max);
            fastest = fastest.max(v);
        }
    });
    let p = &sim.particles;
    let water = sim
        .materials
        .iter()
        .position(|m| m.name == "water")
        .unwrap() as u16;
    let fluid: Vec<usize> = (0..p.len()).filter(|&i| p.kind[i] == Kind::Fluid).collect();
    let height = |i: &usize| p.position[*i][1];
    let top = fluid.iter().map(height).fold(f64::MIN, f64::max);
    let (lowest_water, highest_slurry) = fluid.iter().fold((f64::MAX, f64::MIN), |(w, s), i| {
        if p.material[*i] == water {
            (w.min(height(i)), s)
        } else {
            (w, s.max(height(i)))
        }
    });
    let interface = top - 0.5 * (lowest_water + highest_slurry);
    let g = 9.81;
    let layered = |h: f64| 1000.0 * g * h.min(interface) + 1500.0 * g * (h - interface).max(0.0);
    let (rows, worst) = layer_profile(p, &fluid, top, l0, layered);
    println!(
        "two-layers: worst layer error below two layers {:.2}%, interface {interface:.4} m below the top layer (lowest water {lowest_water:.4} m, highest slurry {highest_slurry:.4} m), largest speed after 0.5 s {fastest:.2e} m/s, removed {}",
        100.0 * worst,
        sim.removed()
    );
    save_csv(
        "two-layers-pressure.csv",
        "depth_m,pressure_pa,layered_rho_g_h_pa",
        &rows,
    );
    save_against_reference(
        "two-layers-pressure.png",
        format!(
            "water over cement slurry: pressure against depth after {} s",
            c.end_time_s
        ),
        ("depth below free-surface layer (m)", "pressure (Pa)"),
        rows.iter().map(|r| (r[0], r[1])).collect(),
        "layered ρgh",
        rows.iter().map(|r| (r[0], r[2])).collect(),
    );
    assert!(
        worst < 0.05,
        "layer pressure off the layered ρgh by {:.2}%",
        100.0 * worst
    );
    assert_eq!(sim.removed(), 0);
    // The layers stay in order: no water particle below the slurry's top, nor slurry above
    // the water's bottom, by more than half a spacing.
    assert!(
        lowest_water > highest_slurry - 0.5 * l0,
        "{lowest_water} {highest_slurry}"
    );
}

/// Issue 17: still water on the scheme every case with a yield-stress material gets, and so
/// the water of every jet grouting case (`docs/scripts/water-tank-2d.toml`: 0.3 m of water,
/// 15 mm, steps of up to 2 ms, with `scheme = "viscoplastic"`), run for 3 s. Checked: no
/// blow-up, no particle leaves, and the water's top stays within 1.5 l0 of where it started
/// (on `free-surface` the same tank keeps every particle and its top rises 13 mm).
#[test]
#[ignore = "fails: on the viscoplastic scheme the still tank blows up at 0.47 s, where the same keys with the classic projection hold it (docs/validation.md, water at rest on the viscoplastic scheme); 3 s"]
fn still_water_stays_at_rest_on_the_viscoplastic_scheme() {
    let text = include_str!("../../../../docs/scripts/water-tank-2d.toml");
    let c = jetgrout::model::Case::from_toml(
        &format!("{text}\n[numerics]\nscheme = \"viscoplastic\"\n"),
        "water-tank-2d",
    )
    .unwrap();
    assert_eq!(c.scheme, mps::Scheme::Viscoplastic);
    let mut sim = build::<2>(&c).unwrap();
    let top = |s: &mps::Simulation<2>| {
        let p = &s.particles;
        (0..p.len())
            .filter(|&i| p.kind[i] == Kind::Fluid)
            .map(|i| p.position[i][1])
            .fold(f64::MIN, f64::max)
    };
    let start = top(&sim);
    run_to(&mut sim, c.end_time_s, |s| {
        assert_eq!(
            s.removed(),
            0,
            "water left the tank by t = {:.3} s",
            s.time_s()
        );
    });
    let rise = top(&sim) - start;
    println!(
        "still water on viscoplastic: top rose {rise:.4} m in {} steps",
        sim.steps()
    );
    assert!(rise.abs() < 1.5 * c.spacing_m, "the top moved {rise:.4} m");
}

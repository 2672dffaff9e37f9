//! `jetgrout bench`: particle-steps per second, PPE and implicit-viscosity iterations of the
//! 2D dam break at 10, 5 and 2.5 mm, the 3D dam break at 12.5 mm, the 3D tank with the
//! Table 2 materials (the rigid ground, 8.5e7 Pa·s), the default jet grouting case and the
//! compression test, on all cores. Fixed end times keep each run to seconds; `--json`
//! prints one object a case, with the keys of `summary.json`; `--multigrid` preconditions
//! the PPE of the case runs and the compression test's viscosity solve by multigrid.

use jetgrout::run::{self as runner, RunOptions};
use jetgrout::uct;
use mps::solve::Preconditioner;
use serde::Serialize;
use std::time::Instant;

/// (embedded case, spacing in m, simulated seconds).
const RUNS: &[(&str, f64, f64)] = &[
    ("dam-break", 0.01, 0.05),
    ("dam-break", 0.005, 0.02),
    ("dam-break", 0.0025, 0.005),
    ("dam-break-3d", 0.0125, 0.02),
    ("three-materials-3d", 0.015, 0.05),
    ("jet-grouting", 0.025, 0.01),
];

/// The compression test's strain in the benchmark: its first 1 % (20 steps), the least its
/// settings accept.
const UCT_STRAIN: f64 = 0.01;

/// One benchmark row.
#[derive(Serialize)]
struct Row {
    case: String,
    spacing_m: f64,
    particles: usize,
    steps: u64,
    particle_steps_per_s: f64,
    mean_cg_iterations: f64,
    max_cg_iterations: usize,
    mean_viscosity_iterations: f64,
    max_viscosity_iterations: usize,
    simulated_s_per_wall_s: f64,
}

pub fn run(quick: bool, json: bool, multigrid: bool) -> Result<(), String> {
    let dir = std::env::temp_dir().join(format!("jetgrout-bench-{}", std::process::id()));
    let mut rows = Vec::new();
    if !json {
        println!("threads: {}", rayon::current_num_threads());
        println!(
            "{:18} {:>10} {:>10} {:>7} {:>14} {:>8} {:>7} {:>10} {:>10}",
            "case",
            "spacing_m",
            "particles",
            "steps",
            "particle-st/s",
            "CG mean",
            "CG max",
            "visc mean",
            "sim s/s"
        );
    }
    let mut print = |r: Row| {
        if !json {
            println!(
                "{:18} {:>10} {:>10} {:>7} {:>14.3e} {:>8.1} {:>7} {:>10.1} {:>10.2e}",
                r.case,
                r.spacing_m,
                r.particles,
                r.steps,
                r.particle_steps_per_s,
                r.mean_cg_iterations,
                r.max_cg_iterations,
                r.mean_viscosity_iterations,
                r.simulated_s_per_wall_s
            );
        }
        rows.push(r);
    };
    for &(name, spacing, end) in RUNS.iter().filter(|r| !quick || r.1 >= 0.01) {
        let (mut case, _) = crate::embedded(name)?;
        case.spacing_m = spacing;
        case.numerics.ppe_preconditioner = Preconditioner::multigrid_if(multigrid);
        case.end_time_s = if quick { end / 10.0 } else { end };
        case.vtk_every_s = Some(case.end_time_s * 2.0);
        let opts = RunOptions {
            out_dir: dir.join(format!("{name}-{spacing}")),
            // The benchmark's own temporary folder.
            overwrite: true,
            ..RunOptions::default()
        };
        let s = runner::run(&case, &opts, &mut |_| {}).map_err(|e| e.to_string())?;
        print(Row {
            case: name.into(),
            spacing_m: spacing,
            particles: s.particles,
            steps: s.steps,
            particle_steps_per_s: s.particle_steps_per_s,
            mean_cg_iterations: s.mean_cg_iterations,
            max_cg_iterations: s.max_cg_iterations,
            mean_viscosity_iterations: s.mean_viscosity_iterations,
            max_viscosity_iterations: s.max_viscosity_iterations,
            simulated_s_per_wall_s: s.simulated_time_s / s.wall_time_s,
        });
    }
    let settings = uct::UctSettings {
        max_strain: UCT_STRAIN,
        viscosity_preconditioner: Preconditioner::multigrid_if(multigrid),
        ramp_strain: 0.0,
        ..uct::UctSettings::default()
    };
    let soil = uct::guideline_soil(60e3).map_err(|e| e.to_string())?;
    let start = Instant::now();
    let r = uct::run(&soil, &settings, |_, _| {}).map_err(|e| e.to_string())?;
    let wall = start.elapsed().as_secs_f64();
    print(Row {
        case: "uct-60kPa".into(),
        spacing_m: settings.spacing_m,
        particles: r.particles,
        steps: r.steps,
        particle_steps_per_s: (r.particles as f64 * r.steps as f64) / wall,
        mean_cg_iterations: r.mean_pressure_iterations,
        max_cg_iterations: r.max_pressure_iterations,
        mean_viscosity_iterations: r.mean_viscosity_iterations,
        max_viscosity_iterations: r.max_viscosity_iterations,
        simulated_s_per_wall_s: settings.max_strain / settings.strain_rate_per_s / wall,
    });
    std::fs::remove_dir_all(&dir).ok();
    if json {
        let text = serde_json::to_string_pretty(&rows).map_err(|e| e.to_string())?;
        println!("{text}");
    }
    Ok(())
}

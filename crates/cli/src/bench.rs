//! `jetgrout bench`: particle-steps per second, PPE and implicit-viscosity iterations of the
//! dam-break cases at several resolutions and of the 3D tank with the Table 2 materials (the
//! rigid ground, 8.5e7 Pa·s), on all cores. Fixed end times keep each run to seconds.

use jetgrout::cases;
use jetgrout::model::Case;
use jetgrout::run::{self as runner, RunOptions};

/// (embedded case, spacing in m, simulated seconds).
const RUNS: &[(&str, f64, f64)] = &[
    ("dam-break", 0.006, 0.05),
    ("dam-break", 0.0018, 0.005),
    ("dam-break-3d", 0.0125, 0.02),
    ("dam-break-3d", 0.0075, 0.005),
    ("three-materials-3d", 0.015, 0.05),
];

pub fn run(quick: bool) -> Result<(), String> {
    println!("threads: {}", rayon::current_num_threads());
    println!(
        "{:18} {:>10} {:>10} {:>7} {:>14} {:>8} {:>7} {:>10}",
        "case",
        "spacing_m",
        "particles",
        "steps",
        "particle-st/s",
        "CG mean",
        "CG max",
        "visc mean"
    );
    let dir = std::env::temp_dir().join(format!("jetgrout-bench-{}", std::process::id()));
    for &(name, spacing, end) in RUNS.iter().filter(|r| !quick || r.1 >= 0.006) {
        let text = cases::find(name).ok_or_else(|| format!("no embedded case {name}"))?;
        let mut case = Case::from_toml(text, name).map_err(|e| e.to_string())?;
        case.spacing_m = spacing;
        case.end_time_s = if quick { end / 10.0 } else { end };
        case.vtk_every_s = Some(case.end_time_s * 2.0);
        let opts = RunOptions {
            out_dir: dir.join(format!("{name}-{spacing}")),
            csv_every_s: None,
            // The benchmark's own temporary folder.
            overwrite: true,
            stop: None,
        };
        let s = runner::run(&case, &opts, &mut |_| {}).map_err(|e| e.to_string())?;
        println!(
            "{:18} {:>10} {:>10} {:>7} {:>14.3e} {:>8.1} {:>7} {:>10.1}",
            name,
            spacing,
            s.particles,
            s.steps,
            s.particle_steps_per_s,
            s.mean_cg_iterations,
            s.max_cg_iterations,
            s.mean_viscosity_iterations
        );
    }
    std::fs::remove_dir_all(&dir).ok();
    Ok(())
}

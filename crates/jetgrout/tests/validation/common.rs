//! Helpers shared by the validation tests: embedded cases, running to a time, figure output.

#![allow(dead_code)] // each subject uses a subset

use jetgrout::cases;
use jetgrout::model::Case;
use jetgrout::plots::{Plot, Series, Style, write_png};
use jetgrout::run::RunOptions;
use mps::Simulation;
use std::path::PathBuf;

pub fn case(name: &str) -> Case {
    Case::from_toml(cases::find(name).expect("embedded case"), name).expect("valid case")
}

/// The test's own output folder `name` under the target directory.
pub fn scratch(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name)
}

/// Options of a run into [`scratch`]`(name)`, which is the test's own and rewritten each run.
pub fn scratch_options(name: &str) -> RunOptions {
    RunOptions {
        out_dir: scratch(name),
        overwrite: true,
        ..Default::default()
    }
}

/// Steps until `t_end`, calling `each` after every step.
pub fn run_to<const D: usize>(
    sim: &mut Simulation<D>,
    t_end: f64,
    mut each: impl FnMut(&Simulation<D>),
) {
    while sim.time_s() < t_end - 1e-12 {
        sim.step_towards(t_end).unwrap_or_else(|e| panic!("{e}"));
        each(sim);
    }
}

/// Where figures go: docs/figures when JETGROUT_UPDATE_DOCS=1, else target/validation.
pub fn figure_dir() -> PathBuf {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let dir = if std::env::var("JETGROUT_UPDATE_DOCS").as_deref() == Ok("1") {
        root.join("docs/figures")
    } else {
        root.join("target/validation")
    };
    std::fs::create_dir_all(&dir).expect("figure directory");
    dir
}

pub fn save(plot: &Plot, file: &str) {
    let path = figure_dir().join(file);
    write_png(plot, &path).unwrap_or_else(|e| panic!("{e}"));
}

/// Fluid layers of a channel whose walls are at y = 0 and y = `layers` l0: for each layer
/// with particles, its centre y and the means of `values` over its particles.
pub fn channel_layers<const K: usize>(
    sim: &Simulation<2>,
    layers: usize,
    values: impl Fn(usize) -> [f64; K],
) -> Vec<(f64, [f64; K])> {
    let p = &sim.particles;
    let l0 = sim.config.kernel.spacing_m;
    let mut sums = vec![([0.0; K], 0usize); layers];
    for i in (0..p.len()).filter(|&i| p.kind[i] == mps::Kind::Fluid) {
        let k = ((p.position[i][1] / l0).floor().max(0.0) as usize).min(layers - 1);
        for (s, v) in sums[k].0.iter_mut().zip(values(i)) {
            *s += v;
        }
        sums[k].1 += 1;
    }
    sums.iter()
        .enumerate()
        .filter(|(_, s)| s.1 > 0)
        .map(|(k, (s, n))| ((k as f64 + 0.5) * l0, s.map(|v| v / *n as f64)))
        .collect()
}

/// Saves the usual validation figure: layer means of the simulation as markers against a
/// reference curve.
pub fn save_against_reference(
    file: &str,
    title: String,
    axes: (&str, &str),
    measured: Vec<(f64, f64)>,
    reference_label: &str,
    reference: Vec<(f64, f64)>,
) {
    save(
        &Plot {
            title,
            x_label: axes.0.into(),
            y_label: axes.1.into(),
            series: vec![
                Series {
                    label: "MPS, layer mean".into(),
                    points: measured,
                    style: Style::Markers,
                },
                Series {
                    label: reference_label.into(),
                    points: reference,
                    style: Style::Line,
                },
            ],
            x_range: None,
            y_range: None,
        },
        file,
    );
}

/// Writes rows of numbers as CSV beside the figures.
pub fn save_csv(file: &str, header: &str, rows: &[Vec<f64>]) {
    let mut text = format!("{header}\n");
    for r in rows {
        text += &r
            .iter()
            .map(|v| format!("{v}"))
            .collect::<Vec<_>>()
            .join(",");
        text.push('\n');
    }
    std::fs::write(figure_dir().join(file), text).expect("csv");
}

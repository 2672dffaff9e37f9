//! Helpers shared by the validation tests: embedded cases, running to a time, figure output.

#![allow(dead_code)] // each test file uses a subset

use jetgrout::case::Case;
use jetgrout::cases;
use jetgrout::plots::{Plot, write_png};
use mps::Simulation;
use std::path::PathBuf;

pub fn case(name: &str) -> Case {
    Case::from_toml(cases::find(name).expect("embedded case"), name).expect("valid case")
}

/// Steps until `t_end`, calling `each` after every step.
pub fn run_to<const D: usize>(
    sim: &mut Simulation<D>,
    t_end: f64,
    mut each: impl FnMut(&Simulation<D>),
) {
    while sim.time_s() < t_end - 1e-12 {
        let remaining = t_end - sim.time_s();
        sim.step(remaining).unwrap_or_else(|e| panic!("{e}"));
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

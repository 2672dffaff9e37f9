//! jetgrout — the domain crate: the case model (`model`) and its reader from case files with
//! units (`case_file`), the embedded cases, runs with their outputs, and plots. The MPS engine
//! itself lives in the `mps` crate.

pub mod case_file;
pub mod cases;
pub mod fit;
pub mod guideline;
pub mod html;
pub mod library;
pub mod model;
pub mod pictures;
pub mod plots;
pub mod reduction;
pub mod run;
pub mod soil_report;
pub mod soilcrete;
pub mod spray;
pub mod uct;
pub mod units;

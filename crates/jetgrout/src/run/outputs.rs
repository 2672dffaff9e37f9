//! The files a run writes while it runs: VTU frames with their PVD series, CSV frames.

use super::RunError;
use super::folder::Folder;
use super::tally::Cursors;
use crate::soilcrete::{self, Tracker};
use mps::Simulation;
use mps::io::{Field, Frame, csv, vtu};
use std::path::Path;

pub(super) struct Outputs {
    pub(super) folder: Folder,
    pub(super) cursors: Cursors,
}

/// The header of `frames/times.csv`, and its line for CSV frame `k` at time `t_s`.
const TIMES_HEADER: &str = "frame,time_s\n";

fn times_line(k: usize, t_s: f64) -> String {
    format!("{k},{t_s}\n")
}

pub(super) fn io_err(path: &Path) -> impl Fn(std::io::Error) -> RunError + '_ {
    move |e| RunError::Output {
        path: path.display().to_string(),
        reason: e.to_string(),
    }
}

impl Outputs {
    pub(super) fn new(mut folder: Folder, csv: bool) -> Result<Self, RunError> {
        let dir = folder.dir().to_path_buf();
        for sub in [dir.join("vtk")]
            .iter()
            .chain(csv.then(|| dir.join("frames")).iter())
        {
            std::fs::create_dir_all(sub).map_err(io_err(sub))?;
        }
        if csv {
            let t = folder.file("frames/times.csv")?;
            std::fs::write(&t, TIMES_HEADER).map_err(io_err(&t))?;
        }
        Ok(Self {
            folder,
            cursors: Cursors::default(),
        })
    }

    /// The outputs of a resumed run, where `cursors` left them: the PVD series and the CSV
    /// frame times are written again from them, dropping any frame the run wrote after its
    /// checkpoint (the resumed run writes those frames again).
    pub(super) fn resume(mut folder: Folder, cursors: Cursors) -> Result<Self, RunError> {
        if !cursors.vtk.is_empty() {
            let pvd = folder.file("vtk/particles.pvd")?;
            vtu::write_pvd(&pvd, &cursors.vtk).map_err(io_err(&pvd))?;
        }
        let times = folder.dir().join("frames/times.csv");
        if times.is_file() {
            let mut text = String::from(TIMES_HEADER);
            for (k, t) in cursors.csv.iter().enumerate() {
                text += &times_line(k, *t);
            }
            std::fs::write(&times, text).map_err(io_err(&times))?;
        }
        Ok(Self { folder, cursors })
    }

    pub(super) fn vtk<const D: usize>(
        &mut self,
        sim: &Simulation<D>,
        tracker: Option<&Tracker>,
    ) -> Result<(), RunError> {
        let name = format!("frame_{:05}.vtu", self.cursors.vtk.len());
        let path = self.folder.file(&format!("vtk/{name}"))?;
        let field = tracker.map(|t| t.field(sim));
        vtu::write(&path, &frame(sim, &soilcrete_fields(field.as_ref()))).map_err(io_err(&path))?;
        self.cursors.vtk.push((sim.time_s(), name));
        // Rewritten after every frame, so that a run that stops early leaves a valid series.
        let pvd = self.folder.file("vtk/particles.pvd")?;
        vtu::write_pvd(&pvd, &self.cursors.vtk).map_err(io_err(&pvd))
    }

    pub(super) fn csv<const D: usize>(&mut self, sim: &Simulation<D>) -> Result<(), RunError> {
        let path = self
            .folder
            .file(&format!("frames/frame_{:05}.csv", self.cursors.csv.len()))?;
        csv::write(&path, &frame(sim, &[])).map_err(io_err(&path))?;
        let times = self.folder.file("frames/times.csv")?;
        let line = times_line(self.cursors.csv.len(), sim.time_s());
        use std::io::Write;
        std::fs::OpenOptions::new()
            .append(true)
            .open(&times)
            .and_then(|mut f| f.write_all(line.as_bytes()))
            .map_err(io_err(&times))?;
        self.cursors.csv.push(sim.time_s());
        Ok(())
    }
}

pub(super) fn frame<'a, const D: usize>(
    sim: &'a Simulation<D>,
    extra: &'a [Field<'a>],
) -> Frame<'a, D> {
    Frame {
        particles: &sim.particles,
        materials: &sim.materials,
        extra,
    }
}

pub(super) fn soilcrete_fields(field: Option<&soilcrete::Field>) -> Vec<Field<'_>> {
    field
        .into_iter()
        .flat_map(|f| {
            [
                Field {
                    name: "grout_fraction",
                    values: &f.grout_fraction,
                },
                Field {
                    name: "soilcrete",
                    values: &f.soilcrete,
                },
            ]
        })
        .collect()
}

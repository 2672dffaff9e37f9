//! Checkpoint and restart (docs/reliability.md): a run stopped and resumed finishes bit for
//! bit as it would have in one go.

use crate::common::case;
use jetgrout::model::Case;
use jetgrout::run::{CHECKPOINT, MANIFEST, RunOptions, run};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

/// The embedded `jet-grouting` case cut to 30 ms, with all three stages in it: the rod
/// bores for 12 ms with its water jets, lifts for 12 ms with slurry jets (at 0.5 m/s, so
/// that its nozzles stay in the ground) and rests for 6 ms, by when the slurry has made
/// soilcrete; VTU frames every 3 ms, CSV every 5 ms. At the case's Courant number of 0.05
/// the 12 ms of lifting leave no slurry in the ground, and the test needs soilcrete for its
/// pictures, so it runs at 0.1.
fn short_process() -> Case {
    let mut c = case("jet-grouting");
    c.time.courant = 0.1;
    c.end_time_s = 0.03;
    c.vtk_every_s = Some(0.003);
    c.csv_every_s = Some(0.005);
    c.stages[0].duration_s = 0.012;
    c.stages[1].duration_s = 0.012;
    c.stages[1].vertical_speed_m_per_s = 0.5;
    c.stages[2].duration_s = 0.006;
    c
}

fn folder(name: &str) -> PathBuf {
    crate::common::scratch(&format!("restart-{name}"))
}

fn options(out: &Path, resume: bool, stop: Option<Arc<AtomicBool>>) -> RunOptions {
    RunOptions {
        out_dir: out.to_path_buf(),
        // The folder under the target directory is the test's own, rewritten each run.
        overwrite: !resume,
        stop,
        resume,
        ..Default::default()
    }
}

/// Runs (or resumes, `resume`) `c` into `out`, stopping it once it has taken `stop_at`
/// steps, if given; returns its status.
fn run_until(c: &Case, out: &Path, resume: bool, stop_at: Option<u64>) -> String {
    let stop = Arc::new(AtomicBool::new(false));
    let flag = stop.clone();
    let opts = options(out, resume, Some(stop));
    let s = run(c, &opts, &mut |p| {
        if stop_at.is_some_and(|k| p.step >= k) {
            flag.store(true, Ordering::Relaxed);
        }
    })
    .unwrap_or_else(|e| panic!("{e}"));
    s.status
}

/// Every file of `dir` (relative paths), but the checkpoint, the summary and the report
/// (whose wall times differ) and the manifest (whose order differs).
fn outputs(dir: &Path) -> Vec<PathBuf> {
    let mut files = Vec::new();
    for sub in ["", "vtk", "frames"] {
        for e in std::fs::read_dir(dir.join(sub)).unwrap() {
            let path = e.unwrap().path();
            let name = path.file_name().unwrap().to_str().unwrap().to_string();
            if path.is_file()
                && ![CHECKPOINT, "summary.json", "report.html", MANIFEST].contains(&name.as_str())
            {
                files.push(Path::new(sub).join(name));
            }
        }
    }
    files.sort();
    files
}

/// The short process (a moving rod, two nozzles, three stages, a soilcrete column) stopped
/// in the boring stage and again in the lifting stage, and resumed each time, writes the
/// same files as the same run in one go, byte for byte: `final.csv`, `column.csv` (with
/// soilcrete in it), every VTU and CSV frame, the PVD series, the frame times, the step
/// history and the pictures; and its manifest lists the same files.
#[test]
fn a_stopped_and_resumed_run_finishes_bit_identical() {
    let c = short_process();
    let (whole, parts) = (folder("whole"), folder("parts"));
    assert_eq!(run_until(&c, &whole, false, None), "completed");
    assert_eq!(run_until(&c, &parts, false, Some(300)), "interrupted");
    assert_eq!(run_until(&c, &parts, true, Some(900)), "interrupted");
    assert_eq!(run_until(&c, &parts, true, None), "completed");
    let files = outputs(&whole);
    assert_eq!(files, outputs(&parts));
    for needed in [
        "final.csv",
        "column.csv",
        "steps.csv",
        "top_view.png",
        "vtk/frame_00010.vtu",
        "frames/times.csv",
    ] {
        assert!(files.contains(&PathBuf::from(needed)), "{needed} missing");
    }
    let column = std::fs::read_to_string(whole.join("column.csv")).unwrap();
    assert!(column.lines().count() > 1, "no soilcrete: {column}");
    for f in &files {
        let (a, b) = (std::fs::read(whole.join(f)), std::fs::read(parts.join(f)));
        assert!(a.unwrap() == b.unwrap(), "{} differs", f.display());
    }
    let listed = |dir: &Path| {
        let text = std::fs::read_to_string(dir.join(MANIFEST)).unwrap();
        let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
        lines.sort();
        lines
    };
    assert_eq!(listed(&whole), listed(&parts));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(parts.join("summary.json")).unwrap())
            .unwrap();
    let resumed: Vec<u64> = serde_json::from_value(summary["resumed_at_steps"].clone()).unwrap();
    assert_eq!(resumed, [300, 900]);
}

/// A checkpoint is refused by another case, and by the same case with another setting,
/// each with a message that says so; a folder without one says what writes one.
#[test]
fn a_checkpoint_of_another_run_is_refused() {
    let c = short_process();
    let out = folder("other");
    assert_eq!(run_until(&c, &out, false, Some(5)), "interrupted");
    let resume = |c: &Case| {
        run(c, &options(&out, true, None), &mut |_| {})
            .expect_err("refused")
            .to_string()
    };
    let mut other = case("dam-break");
    other.end_time_s = 0.01;
    let e = resume(&other);
    assert!(
        e.contains("a checkpoint of the case \"jet-grouting\", not of \"dam-break\""),
        "{e}"
    );
    let mut changed = c.clone();
    changed.stages[1].vertical_speed_m_per_s = 0.4;
    let e = resume(&changed);
    assert!(e.contains("with other settings"), "{e}");
    std::fs::remove_file(out.join(CHECKPOINT)).unwrap();
    let e = resume(&c);
    assert!(e.contains("a run writes its checkpoint"), "{e}");
}

//! The output folder a run owns: it refuses a folder that holds another run's outputs unless
//! told to overwrite, and lists every file it writes in a manifest, so that `--overwrite`
//! removes exactly those files and never one the user put there.

use super::RunError;
use std::collections::HashSet;
use std::io::Write;
use std::path::{Component, Path, PathBuf};

/// The manifest: one path a line, relative to the folder, each added before its file is
/// first written (the pictures, which the plotting writes, just after), so that a run
/// stopped at any point leaves a complete list.
pub const MANIFEST: &str = "jetgrout-outputs.txt";

/// Outputs a run writes, by which a folder with no manifest (from a version before the
/// manifest) is recognised as another run's.
const KNOWN_OUTPUTS: [&str; 4] = [
    "summary.json",
    "final.csv",
    "column.csv",
    "vtk/particles.pvd",
];

/// A run's output folder and the files recorded in its manifest.
pub(super) struct Folder {
    dir: PathBuf,
    recorded: HashSet<String>,
}

impl Folder {
    /// Takes `dir` for a run. A folder with a manifest holds an earlier run's outputs: with
    /// `overwrite` the files it lists are removed first (and the folders they leave empty),
    /// without it the run is refused. A folder with a run's outputs but no manifest is
    /// refused without `overwrite`, and with it written over, removing nothing.
    pub(super) fn take(dir: &Path, overwrite: bool) -> Result<Self, RunError> {
        check(dir, overwrite)?;
        let manifest = dir.join(MANIFEST);
        if manifest.is_file() {
            remove_listed(dir, &manifest)?;
        }
        std::fs::create_dir_all(dir).map_err(super::outputs::io_err(dir))?;
        let header = "# Files written by the jetgrout run in this folder; `--overwrite` removes exactly these.\n";
        std::fs::write(&manifest, header).map_err(super::outputs::io_err(&manifest))?;
        Ok(Self {
            dir: dir.to_path_buf(),
            recorded: HashSet::new(),
        })
    }

    /// Takes `dir` back to resume the run whose outputs it holds: the files its manifest
    /// lists stay, and stay listed once.
    pub(super) fn resume(dir: &Path) -> Result<Self, RunError> {
        let manifest = dir.join(MANIFEST);
        let text = std::fs::read_to_string(&manifest).map_err(|e| {
            RunError::Setup(format!(
                "cannot resume from {}: it holds no run's outputs ({}: {e})",
                dir.display(),
                manifest.display()
            ))
        })?;
        let recorded = text
            .lines()
            .filter(|l| !l.starts_with('#') && !l.is_empty())
            .map(str::to_string)
            .collect();
        Ok(Self {
            dir: dir.to_path_buf(),
            recorded,
        })
    }

    pub(super) fn dir(&self) -> &Path {
        &self.dir
    }

    /// The path of `relative` in the folder, listed in the manifest (once) before it is
    /// returned for writing.
    pub(super) fn file(&mut self, relative: &str) -> Result<PathBuf, RunError> {
        if self.recorded.insert(relative.to_string()) {
            let manifest = self.dir.join(MANIFEST);
            std::fs::OpenOptions::new()
                .append(true)
                .open(&manifest)
                .and_then(|mut f| writeln!(f, "{relative}"))
                .map_err(super::outputs::io_err(&manifest))?;
        }
        Ok(self.dir.join(relative))
    }
}

/// Whether a run may take `dir` (see [`Folder::take`]), without touching it: for a caller
/// that checks before it starts.
pub fn check(dir: &Path, overwrite: bool) -> Result<(), RunError> {
    if overwrite {
        Ok(())
    } else if dir.join(MANIFEST).is_file() {
        Err(in_use(
            dir,
            "the outputs of an earlier run (see its jetgrout-outputs.txt)",
        ))
    } else if let Some(f) = KNOWN_OUTPUTS.iter().find(|f| dir.join(f).is_file()) {
        Err(in_use(dir, &format!("another run's {f}")))
    } else {
        Ok(())
    }
}

fn in_use(dir: &Path, what: &str) -> RunError {
    RunError::FolderInUse(format!(
        "the output folder {} holds {what}; pass --overwrite to replace that run's files (nothing else in the folder is touched; for the default case: jetgrout run --overwrite), or choose another --out",
        dir.display()
    ))
}

/// Removes the files the manifest lists (plain relative paths only), then the folders they
/// leave empty, then the manifest.
fn remove_listed(dir: &Path, manifest: &Path) -> Result<(), RunError> {
    let text = std::fs::read_to_string(manifest).map_err(super::outputs::io_err(manifest))?;
    let mut parents = Vec::new();
    for line in text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.is_empty())
    {
        let rel = Path::new(line);
        if !rel.components().all(|c| matches!(c, Component::Normal(_))) {
            continue;
        }
        let path = dir.join(rel);
        if path.is_file() {
            std::fs::remove_file(&path).map_err(super::outputs::io_err(&path))?;
        }
        parents.extend(rel.parent().filter(|p| !p.as_os_str().is_empty()));
    }
    parents.sort_by_key(|p| std::cmp::Reverse(p.components().count()));
    for p in parents {
        // Only empty folders go; one that holds the user's files stays.
        std::fs::remove_dir(dir.join(p)).ok();
    }
    std::fs::remove_file(manifest).map_err(super::outputs::io_err(manifest))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fresh(name: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("jetgrout-folder-{}-{name}", std::process::id()));
        std::fs::remove_dir_all(&dir).ok();
        dir
    }

    /// A second run into the folder is refused; with overwrite it removes the first run's
    /// files and the folder they emptied, and keeps the user's file and folder.
    #[test]
    fn overwrite_removes_only_the_files_of_the_manifest() {
        let dir = fresh("manifest");
        let mut first = Folder::take(&dir, false).unwrap();
        for f in [
            "summary.json",
            "vtk/frame_00000.vtu",
            "frames/frame_00000.csv",
        ] {
            let path = first.file(f).unwrap();
            std::fs::create_dir_all(path.parent().unwrap()).unwrap();
            std::fs::write(path, "run").unwrap();
        }
        std::fs::write(dir.join("notes.txt"), "mine").unwrap();
        std::fs::write(dir.join("frames/mine.csv"), "mine").unwrap();
        let refused = Folder::take(&dir, false).err().unwrap().to_string();
        assert!(refused.contains("--overwrite"), "{refused}");
        assert!(dir.join("summary.json").is_file());
        Folder::take(&dir, true).unwrap();
        assert!(!dir.join("summary.json").exists());
        assert!(!dir.join("vtk").exists());
        assert!(dir.join("notes.txt").is_file());
        assert!(dir.join("frames/mine.csv").is_file());
        let listed = std::fs::read_to_string(dir.join(MANIFEST)).unwrap();
        assert_eq!(listed.lines().filter(|l| !l.starts_with('#')).count(), 0);
        std::fs::remove_dir_all(&dir).ok();
    }

    /// A folder taken back to resume keeps its files and lists each of them once.
    #[test]
    fn a_resumed_folder_keeps_its_files_listed_once() {
        let dir = fresh("resume");
        assert!(Folder::resume(&dir).is_err());
        let mut first = Folder::take(&dir, false).unwrap();
        std::fs::write(first.file("final.csv").unwrap(), "run").unwrap();
        let mut again = Folder::resume(&dir).unwrap();
        again.file("final.csv").unwrap();
        again.file("summary.json").unwrap();
        assert!(dir.join("final.csv").is_file());
        let listed = std::fs::read_to_string(dir.join(MANIFEST)).unwrap();
        let files: Vec<&str> = listed.lines().filter(|l| !l.starts_with('#')).collect();
        assert_eq!(files, ["final.csv", "summary.json"]);
        std::fs::remove_dir_all(&dir).ok();
    }

    /// A folder with a run's outputs but no manifest is refused, and with overwrite written
    /// over without removing anything; a manifest line that leaves the folder is ignored.
    #[test]
    fn outputs_without_a_manifest_are_refused_and_paths_out_are_ignored() {
        let dir = fresh("old");
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("final.csv"), "old").unwrap();
        assert!(Folder::take(&dir, false).is_err());
        Folder::take(&dir, true).unwrap();
        assert!(dir.join("final.csv").is_file());
        let outside = fresh("outside");
        std::fs::create_dir_all(&outside).unwrap();
        std::fs::write(outside.join("keep.txt"), "mine").unwrap();
        let escape = format!(
            "../{}/keep.txt\n",
            outside.file_name().unwrap().to_str().unwrap()
        );
        std::fs::write(dir.join(MANIFEST), escape).unwrap();
        Folder::take(&dir, true).unwrap();
        assert!(outside.join("keep.txt").is_file());
        std::fs::remove_dir_all(&dir).ok();
        std::fs::remove_dir_all(&outside).ok();
    }
}

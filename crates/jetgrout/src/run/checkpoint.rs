//! Checkpoints: the whole state of a run in one file of its output folder, so that
//! `jetgrout run --resume` continues it bit for bit. The file is a magic string, a
//! [`Header`] (format, version, the case) and the [`Checkpoint`] itself, each postcard-encoded
//! (postcard: a compact serde format with a stable wire specification, made for this; f64s
//! are stored as their 8 bytes, so nothing is rounded). It is written to a temporary file and
//! renamed, so a run stopped while it writes keeps the previous checkpoint whole.

use super::RunError;
use super::folder::Folder;
use super::tally::{Cursors, Tally};
use crate::model::Case;
use mps::State;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The checkpoint's file name in the output folder.
pub const CHECKPOINT: &str = "checkpoint.bin";
const MAGIC: &[u8; 8] = b"JGCKPT\r\n";
/// The layout of [`Checkpoint`]; raised whenever it changes.
const FORMAT: u32 = 2;

/// What identifies the run a checkpoint belongs to.
#[derive(Debug, PartialEq, Serialize, Deserialize)]
struct Header {
    format: u32,
    version: String,
    case_name: String,
    /// The case as the run read it (every value printed exactly), with the output
    /// intervals: a resumed run must be the same run.
    fingerprint: String,
}

impl Header {
    fn new(case: &Case, csv_every_s: Option<f64>, vtk_every_s: f64) -> Self {
        Header {
            format: FORMAT,
            version: env!("CARGO_PKG_VERSION").to_string(),
            case_name: case.name.clone(),
            fingerprint: format!("{case:?} csv {csv_every_s:?} vtk {vtk_every_s:?}"),
        }
    }
}

/// The state of a run between two steps.
#[derive(Serialize, Deserialize)]
pub(super) struct Checkpoint<const D: usize> {
    pub(super) state: State<D>,
    pub(super) tally: Tally,
    pub(super) cursors: Cursors,
}

/// The run a checkpoint is written for and read back into.
pub(super) struct Identity(Header);

impl Identity {
    pub(super) fn new(case: &Case, csv_every_s: Option<f64>, vtk_every_s: f64) -> Self {
        Identity(Header::new(case, csv_every_s, vtk_every_s))
    }
}

fn encode_err(e: postcard::Error) -> RunError {
    RunError::Output {
        path: CHECKPOINT.into(),
        reason: e.to_string(),
    }
}

/// Writes `checkpoint` into the folder (through a temporary file, then renamed).
pub(super) fn write<const D: usize>(
    folder: &mut Folder,
    id: &Identity,
    checkpoint: &Checkpoint<D>,
) -> Result<(), RunError> {
    let mut bytes = MAGIC.to_vec();
    bytes = postcard::to_extend(&id.0, bytes).map_err(encode_err)?;
    bytes = postcard::to_extend(checkpoint, bytes).map_err(encode_err)?;
    let tmp = folder.file(&format!("{CHECKPOINT}.tmp"))?;
    let path = folder.file(CHECKPOINT)?;
    std::fs::write(&tmp, bytes).map_err(super::outputs::io_err(&tmp))?;
    std::fs::rename(&tmp, &path).map_err(super::outputs::io_err(&path))
}

/// Reads the checkpoint of `dir`, refusing one of another format, version or run.
pub(super) fn read<const D: usize>(dir: &Path, id: &Identity) -> Result<Checkpoint<D>, RunError> {
    let path = dir.join(CHECKPOINT);
    let refuse =
        |why: String| RunError::Setup(format!("cannot resume from {}: {why}", path.display()));
    let bytes = std::fs::read(&path).map_err(|e| {
        refuse(format!(
            "{e} (a run writes its checkpoint every --checkpoint-every of wall time, when it is stopped, and at its end)"
        ))
    })?;
    let body = bytes
        .strip_prefix(MAGIC.as_slice())
        .ok_or_else(|| refuse("not a jetgrout checkpoint".into()))?;
    let (header, body): (Header, &[u8]) = postcard::take_from_bytes(body)
        .map_err(|e| refuse(format!("its header cannot be read ({e})")))?;
    let ours = &id.0;
    if header.format != ours.format || header.version != ours.version {
        return Err(refuse(format!(
            "it was written by jetgrout {} (checkpoint format {}), and this is jetgrout {} (format {}); run the case again with --overwrite",
            header.version, header.format, ours.version, ours.format
        )));
    }
    if header.case_name != ours.case_name {
        return Err(refuse(format!(
            "it is a checkpoint of the case \"{}\", not of \"{}\"; resume with the case that wrote it",
            header.case_name, ours.case_name
        )));
    }
    if header.fingerprint != ours.fingerprint {
        return Err(refuse(format!(
            "it is a checkpoint of the case \"{}\" with other settings (the case file, a file it reads, or --csv-every changed since); resume with the case and flags that wrote it",
            header.case_name
        )));
    }
    let (checkpoint, rest): (Checkpoint<D>, &[u8]) =
        postcard::take_from_bytes(body).map_err(|e| refuse(format!("it is damaged ({e})")))?;
    if !rest.is_empty() {
        return Err(refuse(format!(
            "it is damaged ({} bytes past its end)",
            rest.len()
        )));
    }
    Ok(checkpoint)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dam_break() -> Case {
        let text = crate::cases::find("dam-break").unwrap();
        Case::from_toml(text, "dam-break").unwrap()
    }

    /// A checkpoint written by another version, one that is not a checkpoint and one cut
    /// short are each refused with a message that says which.
    #[test]
    fn checkpoints_of_another_version_or_damaged_are_refused() {
        let dir = std::env::temp_dir().join(format!("jetgrout-checkpoint-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let case = dam_break();
        let id = Identity::new(&case, None, 0.05);
        let path = dir.join(CHECKPOINT);
        let refusal = |bytes: &[u8]| {
            std::fs::write(&path, bytes).unwrap();
            read::<2>(&dir, &id)
                .err()
                .map(|e| e.to_string())
                .unwrap_or_default()
        };
        let mut older = Header::new(&case, None, 0.05);
        older.version = "0.0.9".into();
        let bytes = postcard::to_extend(&older, MAGIC.to_vec()).unwrap();
        let e = refusal(&bytes);
        let expected = format!(
            "written by jetgrout 0.0.9 (checkpoint format {FORMAT}), and this is jetgrout {}",
            env!("CARGO_PKG_VERSION")
        );
        assert!(e.contains(&expected), "{e}");
        assert!(refusal(b"PK\x03\x04 a zip file").contains("not a jetgrout checkpoint"));
        let ours = postcard::to_extend(&id.0, MAGIC.to_vec()).unwrap();
        let e = refusal(&ours);
        assert!(e.contains("it is damaged"), "{e}");
        std::fs::remove_dir_all(&dir).ok();
    }
}

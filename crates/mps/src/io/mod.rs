//! Output: VTU frames with a PVD time series for ParaView, and CSV particle tables.
//!
//! The VTU writer is hand-written: the available crate (vtkio) writes inline base64 only and
//! is slow for large frames; appended raw binary is what ParaView reads fastest.

pub mod csv;
pub mod vtu;

use crate::material::Material;
use crate::particles::Particles;

/// An extra per-particle column (for example a soilcrete flag) added by the caller.
pub struct Field<'a> {
    pub name: &'a str,
    pub values: &'a [f64],
}

/// What a frame writer needs: the particles, the material names and extra columns.
pub struct Frame<'a, const D: usize> {
    pub particles: &'a Particles<D>,
    pub materials: &'a [Material],
    pub extra: &'a [Field<'a>],
}

//! CSV particle tables with the fixed leading header `x,y,z,vx,vy,vz,pressure,material`
//! (z and vz are 0 in 2D; material is the material's name), then `kind`, `id` and any extra
//! fields.

use super::Frame;
use crate::particles::Kind;
use crate::vector::to3;
use std::io::{BufWriter, Write};
use std::path::Path;

/// The leading columns every particle CSV starts with.
pub const HEADER: &str = "x,y,z,vx,vy,vz,pressure,material";

pub fn kind_name(k: Kind) -> &'static str {
    match k {
        Kind::Fluid => "fluid",
        Kind::Wall => "wall",
        Kind::Dummy => "dummy",
    }
}

/// Writes one frame as CSV.
pub fn write<const D: usize>(path: &Path, frame: &Frame<D>) -> std::io::Result<()> {
    let mut w = BufWriter::new(std::fs::File::create(path)?);
    write!(w, "{HEADER},kind,id")?;
    for f in frame.extra {
        write!(w, ",{}", f.name)?;
    }
    writeln!(w)?;
    let p = frame.particles;
    for i in 0..p.len() {
        let x = to3(&p.position[i]);
        let u = to3(&p.velocity[i]);
        let name = &frame.materials[p.material[i] as usize].name;
        write!(
            w,
            "{},{},{},{},{},{},{},{},{},{}",
            x[0],
            x[1],
            x[2],
            u[0],
            u[1],
            u[2],
            p.pressure[i],
            name,
            kind_name(p.kind[i]),
            p.id[i]
        )?;
        for f in frame.extra {
            write!(w, ",{}", f.values[i])?;
        }
        writeln!(w)?;
    }
    w.flush()
}

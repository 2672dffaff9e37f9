//! VTK XML unstructured grid (`.vtu`) with appended raw binary data, one vertex cell per
//! particle, and the `.pvd` collection that makes a time series of them.

use super::Frame;
use crate::vector::to3;
use std::io::{BufWriter, Write};
use std::path::Path;

enum Data {
    F64(Vec<f64>, usize),
    I64(Vec<i64>),
    I32(Vec<i32>),
    U8(Vec<u8>),
}

impl Data {
    fn header(&self, name: &str, offset: usize) -> String {
        let (ty, comps) = match self {
            Data::F64(_, c) => ("Float64", *c),
            Data::I64(_) => ("Int64", 1),
            Data::I32(_) => ("Int32", 1),
            Data::U8(_) => ("UInt8", 1),
        };
        format!(
            "<DataArray type=\"{ty}\" Name=\"{name}\" NumberOfComponents=\"{comps}\" format=\"appended\" offset=\"{offset}\"/>"
        )
    }

    fn bytes(&self) -> Vec<u8> {
        match self {
            Data::F64(v, _) => v.iter().flat_map(|x| x.to_le_bytes()).collect(),
            Data::I64(v) => v.iter().flat_map(|x| x.to_le_bytes()).collect(),
            Data::I32(v) => v.iter().flat_map(|x| x.to_le_bytes()).collect(),
            Data::U8(v) => v.clone(),
        }
    }
}

/// Writes one frame. Point data: velocity, pressure, material (index), number_density,
/// free_surface, kind (0 fluid, 1 wall, 2 dummy), id, then the frame's extra fields.
pub fn write<const D: usize>(path: &Path, frame: &Frame<D>) -> std::io::Result<()> {
    let p = frame.particles;
    let n = p.len();
    let points = Data::F64(p.position.iter().flat_map(to3).collect(), 3);
    let mut point_data: Vec<(String, Data)> = vec![
        (
            "velocity".into(),
            Data::F64(p.velocity.iter().flat_map(to3).collect(), 3),
        ),
        ("pressure".into(), Data::F64(p.pressure.clone(), 1)),
        (
            "material".into(),
            Data::I32(p.material.iter().map(|&m| m as i32).collect()),
        ),
        (
            "number_density".into(),
            Data::F64(p.number_density.clone(), 1),
        ),
        (
            "free_surface".into(),
            Data::U8(p.free_surface.iter().map(|&s| s as u8).collect()),
        ),
        (
            "kind".into(),
            Data::U8(p.kind.iter().map(|&k| k as u8).collect()),
        ),
        (
            "id".into(),
            Data::I64(p.id.iter().map(|&i| i as i64).collect()),
        ),
    ];
    for f in frame.extra {
        point_data.push((f.name.to_string(), Data::F64(f.values.to_vec(), 1)));
    }
    let cells = [
        ("connectivity", Data::I64((0..n as i64).collect())),
        ("offsets", Data::I64((1..=n as i64).collect())),
        ("types", Data::U8(vec![1; n])),
    ];

    let mut blobs: Vec<Vec<u8>> = Vec::new();
    let mut offset = 0usize;
    let mut header = |name: &str, d: &Data, blobs: &mut Vec<Vec<u8>>| {
        let h = d.header(name, offset);
        let b = d.bytes();
        offset += 8 + b.len();
        blobs.push(b);
        h
    };
    let mut xml = String::new();
    xml.push_str("<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n<UnstructuredGrid>\n");
    xml.push_str(&format!(
        "<Piece NumberOfPoints=\"{n}\" NumberOfCells=\"{n}\">\n<PointData>\n"
    ));
    for (name, d) in &point_data {
        xml.push_str(&header(name, d, &mut blobs));
        xml.push('\n');
    }
    xml.push_str("</PointData>\n<Points>\n");
    xml.push_str(&header("Points", &points, &mut blobs));
    xml.push_str("\n</Points>\n<Cells>\n");
    for (name, d) in &cells {
        xml.push_str(&header(name, d, &mut blobs));
        xml.push('\n');
    }
    xml.push_str("</Cells>\n</Piece>\n</UnstructuredGrid>\n<AppendedData encoding=\"raw\">\n_");
    let mut w = BufWriter::new(std::fs::File::create(path)?);
    w.write_all(xml.as_bytes())?;
    for b in &blobs {
        w.write_all(&(b.len() as u64).to_le_bytes())?;
        w.write_all(b)?;
    }
    w.write_all(b"\n</AppendedData>\n</VTKFile>\n")?;
    w.flush()
}

/// Writes the `.pvd` collection listing `(time, file name relative to the pvd)`.
pub fn write_pvd(path: &Path, frames: &[(f64, String)]) -> std::io::Result<()> {
    let mut w = BufWriter::new(std::fs::File::create(path)?);
    writeln!(w, "<?xml version=\"1.0\"?>")?;
    writeln!(
        w,
        "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">"
    )?;
    writeln!(w, "<Collection>")?;
    for (t, file) in frames {
        writeln!(
            w,
            "<DataSet timestep=\"{t}\" group=\"\" part=\"0\" file=\"{file}\"/>"
        )?;
    }
    writeln!(w, "</Collection>\n</VTKFile>")?;
    w.flush()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::Material;
    use crate::particles::{Kind, Particles};
    use crate::vector::Vect;

    #[test]
    fn vtu_declares_consistent_offsets() {
        let mut p = Particles::<2>::default();
        p.push(Kind::Fluid, 0, Vect::<2>::new(0.1, 0.2));
        p.push(Kind::Wall, 0, Vect::<2>::new(0.3, 0.4));
        let mats = vec![Material::newtonian("water", 1000.0, 1e-3)];
        let dir = std::env::temp_dir().join(format!("mps-vtu-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("f.vtu");
        write(
            &path,
            &Frame {
                particles: &p,
                materials: &mats,
                extra: &[],
            },
        )
        .unwrap();
        let bytes = std::fs::read(&path).unwrap();
        let text = String::from_utf8_lossy(&bytes);
        assert!(text.contains("NumberOfPoints=\"2\""));
        // Total appended size: header sizes plus data sizes match the file length.
        let start = text.find("\n_").unwrap() + 2;
        let end = bytes.len() - "\n</AppendedData>\n</VTKFile>\n".len();
        let mut at = start;
        let mut arrays = 0;
        while at < end {
            let len = u64::from_le_bytes(bytes[at..at + 8].try_into().unwrap()) as usize;
            at += 8 + len;
            arrays += 1;
        }
        assert_eq!(at, end);
        assert_eq!(arrays, 7 + 1 + 3);
    }
}

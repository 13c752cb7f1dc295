//! Snapshots: VTK unstructured grids of vertex cells (`.vtu`, XML, which ParaView opens), a
//! `.pvd` collection for the time series, and CSV.
//!
//! Point data: `rho`, `P`, `u` (specific internal energy), `v` (velocity, 3 components), `h`,
//! `m` (Float32 in an `f32` run, Float64 in an `f64` run) and `tag` (UInt32). Points have three
//! coordinates; the axes a run does not have are zero. ρ, P and h are those of the last density
//! evaluation (for the I02 step, at the start of the last step).

use std::fmt::Write as _;
use std::path::Path;

use gsph::{Particles, Real};
use vtkio::model::{
    Attribute, Attributes, ByteOrder, CellType, Cells, DataSet, IOBuffer, UnstructuredGridPiece,
    Version, VertexNumbers, Vtk,
};

use crate::Error;
use crate::checkpoint::write_atomic;
use crate::error::io;

/// The values of `values` in the precision of `T` (exact).
fn buffer<T: Real>(values: impl Iterator<Item = T>) -> IOBuffer {
    if T::NAME == "f32" {
        IOBuffer::F32(values.map(|x| x.to_f64() as f32).collect())
    } else {
        IOBuffer::F64(values.map(|x| x.to_f64()).collect())
    }
}

/// Three components per particle from a `D`-vector, zero-padded.
fn padded<T: Real, const D: usize>(v: &[gsph::nalgebra::SVector<T, D>]) -> IOBuffer {
    buffer(
        v.iter()
            .flat_map(|x| (0..3).map(move |a| if a < D { x[a] } else { T::zero() })),
    )
}

/// The VTK model of a snapshot of `particles`.
pub fn vtk<T: Real, const D: usize>(particles: &Particles<T, D>, title: &str) -> Vtk {
    let n = particles.len() as u64;
    let p = particles;
    let scalar = |name: &str, values: &[T]| {
        Attribute::scalars(name, 1).with_data(buffer(values.iter().copied()))
    };
    Vtk {
        version: Version::new((1, 0)),
        byte_order: ByteOrder::LittleEndian,
        title: title.to_string(),
        file_path: None,
        data: DataSet::inline(UnstructuredGridPiece {
            points: padded(&p.x),
            cells: Cells {
                cell_verts: VertexNumbers::XML {
                    connectivity: (0..n).collect(),
                    offsets: (1..=n).collect(),
                },
                types: vec![CellType::Vertex; p.len()],
            },
            data: Attributes {
                point: vec![
                    scalar("rho", &p.rho),
                    scalar("P", &p.p),
                    scalar("u", &p.u),
                    Attribute::vectors("v").with_data(padded(&p.v)),
                    scalar("h", &p.h),
                    scalar("m", &p.m),
                    Attribute::scalars("tag", 1).with_data(IOBuffer::U32(p.tag.clone())),
                ],
                cell: vec![],
            },
        }),
    }
}

/// Writes the `.vtu` snapshot of `particles` to `path`.
pub fn write_vtu<T: Real, const D: usize>(
    path: &Path,
    particles: &Particles<T, D>,
    title: &str,
) -> Result<(), Error> {
    vtk(particles, title).export(path).map_err(|e| Error::Vtk {
        path: path.to_path_buf(),
        message: format!("{e:?}"),
    })
}

/// The CSV header of a `D`-dimensional snapshot: positions, velocities, then ρ, P, u, h, m, tag.
pub fn csv_header(dim: usize) -> String {
    let axes = ["x", "y", "z"];
    let mut cols: Vec<String> = axes[..dim].iter().map(|a| a.to_string()).collect();
    cols.extend(axes[..dim].iter().map(|a| format!("v{a}")));
    cols.extend(["rho", "P", "u", "h", "m", "tag"].map(String::from));
    cols.join(",")
}

/// Writes `particles` as CSV (one row per particle, [`csv_header`]); numbers are written in
/// their shortest exact form, so reading them back gives the same values.
pub fn write_csv<T: Real, const D: usize>(
    path: &Path,
    particles: &Particles<T, D>,
) -> Result<(), Error> {
    let p = particles;
    let mut s = csv_header(D);
    s.push('\n');
    for i in 0..p.len() {
        for a in 0..D {
            let _ = write!(s, "{},", p.x[i][a]);
        }
        for a in 0..D {
            let _ = write!(s, "{},", p.v[i][a]);
        }
        let _ = writeln!(
            s,
            "{},{},{},{},{},{}",
            p.rho[i], p.p[i], p.u[i], p.h[i], p.m[i], p.tag[i]
        );
    }
    std::fs::write(path, s).map_err(io(path))
}

/// Writes the `.pvd` collection of the snapshots `(time, file name)` to `path`, atomically.
pub fn write_pvd(path: &Path, entries: &[(f64, String)]) -> Result<(), Error> {
    let mut s = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" \
         byte_order=\"LittleEndian\">\n  <Collection>\n",
    );
    for (t, file) in entries {
        let _ = writeln!(
            s,
            "    <DataSet timestep=\"{t:e}\" group=\"\" part=\"0\" file=\"{file}\"/>"
        );
    }
    s.push_str("  </Collection>\n</VTKFile>\n");
    write_atomic(path, s.as_bytes()).map_err(io(path))
}

/// The file stem of snapshot `k`: `snap_00042`.
pub fn stem(k: usize) -> String {
    format!("snap_{k:05}")
}

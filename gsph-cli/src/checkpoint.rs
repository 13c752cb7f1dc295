//! Checkpoint files: the complete state of a run, written atomically and checked on reading.
//!
//! # Format (version [`FORMAT_VERSION`], little-endian)
//!
//! ```text
//! magic    8 bytes  "GSPHCKPT"
//! version  u32
//! length   u64      bytes of the body
//! body:
//!   precision str, dim u32, scheme str (canonical spec), params str (TOML of the run)
//!   snapshots: count u64, then each snapshot's time f64
//!   reference totals at t = 0: mass f64, momentum D × f64, energy f64
//!   n u64, time f64, step u64, evaluated u8, has cell order u8 [, cell order n × u32]
//!   x n×D, v n×D, m n, u n, h n, ρ n, P n, c n (f64), tag n × u32, a n×D, du/dt n (f64)
//! crc32    u32      CRC-32 (IEEE) of every byte before it
//! ```
//!
//! `str` is a u32 byte count and UTF-8 bytes. Values of an `f32` run are stored as the `f64` of
//! the same value, which converts back exactly. A file is accepted only whole: the magic, the
//! version, the length and the checksum are checked before anything else is read
//! ([`CheckpointError`]), then the precision, the dimension and the scheme against the run that
//! reads it.

use std::fmt;
use std::fs::File;
use std::io::Write;
use std::path::Path;

use gsph::nalgebra::SVector;
use gsph::{Derivatives, Particles, Real, State};

/// The version of the format written and the only one read.
pub const FORMAT_VERSION: u32 = 1;

const MAGIC: &[u8; 8] = b"GSPHCKPT";
/// Magic, version and length.
const HEAD: usize = 8 + 4 + 8;

/// Why a checkpoint was refused.
#[derive(Clone, Debug, PartialEq)]
pub enum CheckpointError {
    /// The file does not start with the checkpoint magic.
    NotACheckpoint,
    /// A format version this build does not read.
    Version { found: u32, supported: u32 },
    /// The file is shorter than its header says (or than a header).
    Truncated { expected: u64, found: u64 },
    /// The file is longer than its header says.
    TrailingBytes { expected: u64, found: u64 },
    /// The stored CRC-32 does not match the contents: the file is corrupt.
    Checksum { stored: u32, computed: u32 },
    /// The checkpoint is of another precision, dimension or scheme than the run reading it.
    Incompatible {
        what: &'static str,
        checkpoint: String,
        expected: String,
    },
    /// The contents pass the checksum but do not describe a state (e.g. invalid UTF-8).
    Malformed(&'static str),
}

impl fmt::Display for CheckpointError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CheckpointError::NotACheckpoint => f.write_str("not a gsph checkpoint (bad magic)"),
            CheckpointError::Version { found, supported } => write!(
                f,
                "format version {found}, but this build reads version {supported}"
            ),
            CheckpointError::Truncated { expected, found } => write!(
                f,
                "truncated: {found} bytes, the header promises {expected}"
            ),
            CheckpointError::TrailingBytes { expected, found } => write!(
                f,
                "{found} bytes, the header promises {expected}: trailing bytes"
            ),
            CheckpointError::Checksum { stored, computed } => write!(
                f,
                "corrupt: CRC-32 {computed:08x} of the contents, {stored:08x} stored"
            ),
            CheckpointError::Incompatible {
                what,
                checkpoint,
                expected,
            } => write!(
                f,
                "the checkpoint's {what} is {checkpoint}, this run's is {expected}"
            ),
            CheckpointError::Malformed(what) => write!(f, "malformed contents: {what}"),
        }
    }
}

impl std::error::Error for CheckpointError {}

/// The totals at t = 0 that the diagnostics' drifts are measured from.
#[derive(Clone, Debug, PartialEq)]
pub struct Reference {
    pub mass: f64,
    pub momentum: Vec<f64>,
    pub energy: f64,
}

/// What a checkpoint holds besides the simulation state: how the run was set up and how far its
/// output has got.
#[derive(Clone, Debug, PartialEq)]
pub struct RunRecord {
    /// The canonical scheme spec ([`gsph::ForceScheme::name`]).
    pub scheme: String,
    /// The run's `params.toml`.
    pub params: String,
    /// Times of the snapshots written so far (snapshot k at `snapshots[k]`).
    pub snapshots: Vec<f64>,
    pub reference: Reference,
}

/// A whole checkpoint.
#[derive(Clone, Debug, PartialEq)]
pub struct Checkpoint<T: Real, const D: usize> {
    pub record: RunRecord,
    pub state: State<T, D>,
}

/// What identifies a checkpoint's run, read before the state (to choose the types to read it
/// with).
#[derive(Clone, Debug, PartialEq)]
pub struct Header {
    pub precision: String,
    pub dim: usize,
    pub scheme: String,
    pub params: String,
}

struct Writer(Vec<u8>);

impl Writer {
    fn u8(&mut self, v: u8) {
        self.0.push(v);
    }
    fn u32(&mut self, v: u32) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn u64(&mut self, v: u64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn f64(&mut self, v: f64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn str(&mut self, s: &str) {
        self.u32(s.len() as u32);
        self.0.extend_from_slice(s.as_bytes());
    }
    fn reals<T: Real>(&mut self, v: &[T]) {
        for x in v {
            self.f64(x.to_f64());
        }
    }
    fn vectors<T: Real, const D: usize>(&mut self, v: &[SVector<T, D>]) {
        for x in v {
            for c in x.iter() {
                self.f64(c.to_f64());
            }
        }
    }
}

struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

const SHORT: CheckpointError = CheckpointError::Malformed("the body ends early");

impl<'a> Reader<'a> {
    fn take(&mut self, k: usize) -> Result<&'a [u8], CheckpointError> {
        let end = self.at.checked_add(k).ok_or(SHORT)?;
        let s = self.bytes.get(self.at..end).ok_or(SHORT)?;
        self.at = end;
        Ok(s)
    }
    fn array<const K: usize>(&mut self) -> Result<[u8; K], CheckpointError> {
        let mut a = [0; K];
        a.copy_from_slice(self.take(K)?);
        Ok(a)
    }
    fn u8(&mut self) -> Result<u8, CheckpointError> {
        Ok(self.take(1)?[0])
    }
    fn u32(&mut self) -> Result<u32, CheckpointError> {
        Ok(u32::from_le_bytes(self.array()?))
    }
    fn u64(&mut self) -> Result<u64, CheckpointError> {
        Ok(u64::from_le_bytes(self.array()?))
    }
    fn f64(&mut self) -> Result<f64, CheckpointError> {
        Ok(f64::from_le_bytes(self.array()?))
    }
    fn flag(&mut self) -> Result<bool, CheckpointError> {
        match self.u8()? {
            0 => Ok(false),
            1 => Ok(true),
            _ => Err(CheckpointError::Malformed("a flag is neither 0 nor 1")),
        }
    }
    fn str(&mut self) -> Result<String, CheckpointError> {
        let k = self.u32()? as usize;
        String::from_utf8(self.take(k)?.to_vec())
            .map_err(|_| CheckpointError::Malformed("a text field is not UTF-8"))
    }
    /// A count of `width`-byte items that must fit in the rest of the body.
    fn count(&mut self, width: usize) -> Result<usize, CheckpointError> {
        let k = usize::try_from(self.u64()?).map_err(|_| SHORT)?;
        if k.checked_mul(width)
            .is_none_or(|b| b > self.bytes.len() - self.at)
        {
            return Err(SHORT);
        }
        Ok(k)
    }
    fn reals<T: Real>(&mut self, n: usize) -> Result<Vec<T>, CheckpointError> {
        (0..n).map(|_| Ok(T::c(self.f64()?))).collect()
    }
    fn vectors<T: Real, const D: usize>(
        &mut self,
        n: usize,
    ) -> Result<Vec<SVector<T, D>>, CheckpointError> {
        let mut out = Vec::with_capacity(n);
        for _ in 0..n {
            let mut v = SVector::<T, D>::zeros();
            for c in v.iter_mut() {
                *c = T::c(self.f64()?);
            }
            out.push(v);
        }
        Ok(out)
    }
}

/// The bytes of a checkpoint file.
pub fn encode<T: Real, const D: usize>(ck: &Checkpoint<T, D>) -> Vec<u8> {
    let mut w = Writer(Vec::new());
    w.str(T::NAME);
    w.u32(D as u32);
    w.str(&ck.record.scheme);
    w.str(&ck.record.params);
    w.u64(ck.record.snapshots.len() as u64);
    for &t in &ck.record.snapshots {
        w.f64(t);
    }
    let r = &ck.record.reference;
    w.f64(r.mass);
    for a in 0..D {
        w.f64(r.momentum.get(a).copied().unwrap_or(0.0));
    }
    w.f64(r.energy);
    let s = &ck.state;
    let p = &s.particles;
    w.u64(p.len() as u64);
    w.f64(s.time);
    w.u64(s.step);
    w.u8(s.evaluated as u8);
    w.u8(s.cell_order.is_some() as u8);
    if let Some(order) = &s.cell_order {
        for &k in order {
            w.u32(k);
        }
    }
    w.vectors(&p.x);
    w.vectors(&p.v);
    for q in [&p.m, &p.u, &p.h, &p.rho, &p.p, &p.c] {
        w.reals(q);
    }
    for &t in &p.tag {
        w.u32(t);
    }
    w.vectors(&s.derivatives.a);
    w.reals(&s.derivatives.du);

    let body = w.0;
    let mut out = Vec::with_capacity(HEAD + body.len() + 4);
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(&(body.len() as u64).to_le_bytes());
    out.extend_from_slice(&body);
    let crc = crc32fast::hash(&out);
    out.extend_from_slice(&crc.to_le_bytes());
    out
}

/// Checks magic, version, length and checksum; returns the body.
fn verified(bytes: &[u8]) -> Result<&[u8], CheckpointError> {
    let found = bytes.len() as u64;
    let prefix = bytes.len().min(MAGIC.len());
    if bytes[..prefix] != MAGIC[..prefix] {
        return Err(CheckpointError::NotACheckpoint);
    }
    if bytes.len() < HEAD + 4 {
        return Err(CheckpointError::Truncated {
            expected: (HEAD + 4) as u64,
            found,
        });
    }
    let version = u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]);
    if version != FORMAT_VERSION {
        return Err(CheckpointError::Version {
            found: version,
            supported: FORMAT_VERSION,
        });
    }
    let mut len = [0; 8];
    len.copy_from_slice(&bytes[12..20]);
    let expected = u64::from_le_bytes(len).saturating_add((HEAD + 4) as u64);
    if found < expected {
        return Err(CheckpointError::Truncated { expected, found });
    }
    if found > expected {
        return Err(CheckpointError::TrailingBytes { expected, found });
    }
    let (contents, tail) = bytes.split_at(bytes.len() - 4);
    let stored = u32::from_le_bytes([tail[0], tail[1], tail[2], tail[3]]);
    let computed = crc32fast::hash(contents);
    if stored != computed {
        return Err(CheckpointError::Checksum { stored, computed });
    }
    Ok(&contents[HEAD..])
}

fn header(r: &mut Reader<'_>) -> Result<Header, CheckpointError> {
    Ok(Header {
        precision: r.str()?,
        dim: r.u32()? as usize,
        scheme: r.str()?,
        params: r.str()?,
    })
}

/// The header of a whole, uncorrupted checkpoint (see [`decode`] for the checks).
pub fn peek(bytes: &[u8]) -> Result<Header, CheckpointError> {
    header(&mut Reader {
        bytes: verified(bytes)?,
        at: 0,
    })
}

/// Reads a checkpoint for a run of precision `T`, dimension `D` and scheme `scheme` (its
/// canonical spec): refused with a [`CheckpointError`] if the magic, the version, the length
/// or the CRC-32 is wrong, or if the precision, the dimension or the scheme differ. The state
/// is then checked by [`gsph::Simulation::resume`].
pub fn decode<T: Real, const D: usize>(
    bytes: &[u8],
    scheme: &str,
) -> Result<Checkpoint<T, D>, CheckpointError> {
    let mut r = Reader {
        bytes: verified(bytes)?,
        at: 0,
    };
    let h = header(&mut r)?;
    let incompatible = |what, checkpoint: String, expected: String| {
        Err(CheckpointError::Incompatible {
            what,
            checkpoint,
            expected,
        })
    };
    if h.precision != T::NAME {
        return incompatible("precision", h.precision, T::NAME.to_string());
    }
    if h.dim != D {
        return incompatible("dimension", h.dim.to_string(), D.to_string());
    }
    if h.scheme != scheme {
        return incompatible("scheme", h.scheme, scheme.to_string());
    }
    let k = r.count(8)?;
    let snapshots = (0..k).map(|_| r.f64()).collect::<Result<Vec<_>, _>>()?;
    let mass = r.f64()?;
    let momentum = (0..D).map(|_| r.f64()).collect::<Result<Vec<_>, _>>()?;
    let energy = r.f64()?;
    let n = r.count(8)?;
    let time = r.f64()?;
    let step = r.u64()?;
    let evaluated = r.flag()?;
    let cell_order = if r.flag()? {
        Some((0..n).map(|_| r.u32()).collect::<Result<Vec<_>, _>>()?)
    } else {
        None
    };
    let x = r.vectors(n)?;
    let v = r.vectors(n)?;
    let m = r.reals(n)?;
    let u = r.reals(n)?;
    let hs = r.reals(n)?;
    let rho = r.reals(n)?;
    let p = r.reals(n)?;
    let c = r.reals(n)?;
    let tag = (0..n).map(|_| r.u32()).collect::<Result<Vec<_>, _>>()?;
    let a = r.vectors(n)?;
    let du = r.reals(n)?;
    if r.at != r.bytes.len() {
        return Err(CheckpointError::Malformed("bytes left after the state"));
    }
    Ok(Checkpoint {
        record: RunRecord {
            scheme: h.scheme,
            params: h.params,
            snapshots,
            reference: Reference {
                mass,
                momentum,
                energy,
            },
        },
        state: State {
            particles: Particles {
                x,
                v,
                m,
                u,
                h: hs,
                rho,
                p,
                c,
                tag,
            },
            derivatives: Derivatives { a, du },
            time,
            step,
            evaluated,
            cell_order,
        },
    })
}

/// Writes `bytes` to `path` so that a crash leaves either the old file or the new one whole:
/// write `path.tmp`, flush it to disk, rename it over `path`, then flush the folder.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".tmp");
    let tmp = std::path::PathBuf::from(tmp);
    {
        let mut f = File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
    }
    std::fs::rename(&tmp, path)?;
    if let Some(dir) = path.parent()
        && let Ok(d) = File::open(if dir.as_os_str().is_empty() {
            Path::new(".")
        } else {
            dir
        })
    {
        // A folder that cannot be flushed (some file systems) still holds the renamed file.
        let _ = d.sync_all();
    }
    Ok(())
}

//! The diagnostics time series: a CSV row per `diagnostics_every` steps with the conserved
//! totals, their drift from t = 0, and the scene's own metric.
//!
//! Columns: `step, t, dt, mass, p_x[, p_y[, p_z]], energy, mass_drift, momentum_drift,
//! energy_drift` and the metric (`l1_rho` for shock tubes, `mode_amplitude` for the shear layer,
//! the KHI scenes and the damping test, `max_speed` for the density steps, `cloud_fraction` for the
//! blob), where mass_drift = (M − M₀)/M₀, momentum_drift = |P − P₀| (P₀ is often
//! zero) and energy_drift = (E − E₀)/|E₀|, E kinetic plus thermal. The metric reads x, v and
//! the ρ, h of the last density evaluation (for the I02 step, at the start of the last step).

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};

use gsph::diagnostics::totals;
use gsph::scene::ShockTube;
use gsph::scene::blob::Blob;
use gsph::{Particles, Real};

use crate::Error;
use crate::checkpoint::Reference;
use crate::error::io;

/// The scene's own measure of the run.
#[derive(Clone, Debug, PartialEq)]
pub enum Metric {
    /// L1(ρ) against the exact solution of the tube (valid until a wave reaches an end).
    L1Rho(ShockTube),
    /// McNally et al. (2012) mode amplitude of v_y at wavenumber `k` about the interfaces at
    /// `interfaces` (y values): with d_i = h_i² exp(−k |y_i − y_I|) for the nearest interface
    /// y_I, A = 2 √((Σ v_y d sin kx / Σ d)² + (Σ v_y d cos kx / Σ d)²).
    ModeAmplitude { k: f64, interfaces: Vec<f64> },
    /// The largest speed max |v_i|, zero in the exact solution of a scene at rest in pressure
    /// equilibrium (the density steps).
    MaxSpeed,
    /// The cloud fraction of Agertz et al. (2007) ([`Blob::cloud_fraction`]).
    CloudFraction(Blob),
}

impl Metric {
    /// The column name.
    pub fn name(&self) -> &'static str {
        match self {
            Metric::L1Rho(_) => "l1_rho",
            Metric::ModeAmplitude { .. } => "mode_amplitude",
            Metric::MaxSpeed => "max_speed",
            Metric::CloudFraction(_) => "cloud_fraction",
        }
    }

    /// The metric of `p` at time `t`.
    pub fn value<T: Real, const D: usize>(&self, p: &Particles<T, D>, t: f64) -> f64 {
        match self {
            Metric::L1Rho(tube) => tube.l1_errors(p, t).rho,
            Metric::CloudFraction(blob) => blob.cloud_fraction(p),
            Metric::ModeAmplitude { k, interfaces } => {
                if D < 2 {
                    return f64::NAN;
                }
                let (mut s, mut c, mut d) = (0.0, 0.0, 0.0);
                for i in 0..p.len() {
                    let (x, y) = (p.x[i][0].to_f64(), p.x[i][1].to_f64());
                    let dist = interfaces
                        .iter()
                        .map(|yi| (y - yi).abs())
                        .fold(f64::INFINITY, f64::min);
                    let h = p.h[i].to_f64();
                    let w = h * h * (-k * dist).exp();
                    let vy = p.v[i][1].to_f64();
                    s += vy * w * (k * x).sin();
                    c += vy * w * (k * x).cos();
                    d += w;
                }
                2.0 * ((s / d).powi(2) + (c / d).powi(2)).sqrt()
            }
            Metric::MaxSpeed => {
                p.v.iter()
                    .map(|v| v.map(|c| c.to_f64()).norm())
                    .fold(0.0, f64::max)
            }
        }
    }
}

/// The totals a drift is measured from: those of `p`.
pub fn reference<T: Real, const D: usize>(p: &Particles<T, D>) -> Reference {
    let t = totals(p);
    Reference {
        mass: t.mass,
        momentum: t.momentum.iter().copied().collect(),
        energy: t.energy(),
    }
}

/// The diagnostics file of a run.
pub struct Diagnostics {
    path: PathBuf,
    file: std::io::BufWriter<std::fs::File>,
    reference: Reference,
    metric: Metric,
}

fn header(dim: usize, metric: &Metric) -> String {
    let mut h = String::from("step,t,dt,mass");
    for a in ["x", "y", "z"].iter().take(dim) {
        let _ = write!(h, ",p_{a}");
    }
    let _ = write!(
        h,
        ",energy,mass_drift,momentum_drift,energy_drift,{}",
        metric.name()
    );
    h
}

impl Diagnostics {
    /// A new file at `path` with the header of a `dim`-dimensional run.
    pub fn create(
        path: &Path,
        dim: usize,
        reference: Reference,
        metric: Metric,
    ) -> Result<Self, Error> {
        let mut file = std::fs::File::create(path)
            .map(std::io::BufWriter::new)
            .map_err(io(path))?;
        writeln!(file, "{}", header(dim, &metric)).map_err(io(path))?;
        Ok(Self {
            path: path.to_path_buf(),
            file,
            reference,
            metric,
        })
    }

    /// The file at `path` of a run resumed after step `step`: the rows of later steps (written
    /// after the checkpoint) are dropped, then rows are appended. A missing file is created.
    pub fn resume(
        path: &Path,
        dim: usize,
        step: u64,
        reference: Reference,
        metric: Metric,
    ) -> Result<Self, Error> {
        let text = match std::fs::read_to_string(path) {
            Ok(t) => t,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                return Self::create(path, dim, reference, metric);
            }
            Err(e) => return Err(io(path)(e)),
        };
        let mut kept = String::new();
        for (k, line) in text.lines().enumerate() {
            let keep = k == 0
                || line
                    .split(',')
                    .next()
                    .and_then(|s| s.parse::<u64>().ok())
                    .is_some_and(|s| s <= step);
            if keep {
                kept.push_str(line);
                kept.push('\n');
            }
        }
        std::fs::write(path, kept).map_err(io(path))?;
        let file = std::fs::OpenOptions::new()
            .append(true)
            .open(path)
            .map(std::io::BufWriter::new)
            .map_err(io(path))?;
        Ok(Self {
            path: path.to_path_buf(),
            file,
            reference,
            metric,
        })
    }

    /// Appends the row of `p` after step `step` at time `t` with step `dt`.
    pub fn row<T: Real, const D: usize>(
        &mut self,
        p: &Particles<T, D>,
        step: u64,
        t: f64,
        dt: f64,
    ) -> Result<(), Error> {
        let tot = totals(p);
        let r = &self.reference;
        let mut line = format!("{step},{t},{dt},{}", tot.mass);
        let mut dp2 = 0.0;
        for a in 0..D {
            let _ = write!(line, ",{}", tot.momentum[a]);
            dp2 += (tot.momentum[a] - r.momentum.get(a).copied().unwrap_or(0.0)).powi(2);
        }
        let e = tot.energy();
        let _ = write!(
            line,
            ",{e},{},{},{},{}",
            (tot.mass - r.mass) / r.mass,
            dp2.sqrt(),
            (e - r.energy) / r.energy.abs(),
            self.metric.value(p, t)
        );
        writeln!(self.file, "{line}").map_err(io(&self.path))
    }

    /// Writes buffered rows to the file.
    pub fn flush(&mut self) -> Result<(), Error> {
        self.file.flush().map_err(io(&self.path))
    }
}

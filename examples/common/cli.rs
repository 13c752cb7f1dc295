//! The command-line options shared by the examples (clap), and a thread pool to run them on.
#![allow(dead_code)]

use clap::Args;
pub use gsph::select::Precision;
use gsph::select::SchemeSpec;

/// The options every example takes.
#[derive(Debug, Args)]
pub struct Common {
    /// Scheme spec (gsph::select), e.g. sph, sph/eta=1.2/gradh=off, cw03/exact,
    /// gsph1/hllc/cubic, gsph2/exact/linear/vanleer; solvers exact|vanleer|hllc|acoustic|adaptive,
    /// interpolants linear|cubic|point, limiters minmod|mc|vanleer|unlimited, kernels
    /// m4|wendland-c2|wendland-c4|gaussian.
    #[arg(long, value_name = "SPEC", default_value = "gsph2/exact/linear/minmod")]
    pub scheme: SchemeSpec,

    /// Floating-point type: f32 or f64.
    #[arg(long, default_value = "f64")]
    pub precision: Precision,

    /// Rayon threads, 0 for all cores.
    #[arg(long, value_name = "K", default_value_t = 0)]
    pub threads: usize,

    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
}

/// Runs `f` on a rayon pool of `threads` threads (0: rayon's default).
pub fn with_threads<R: Send>(threads: usize, f: impl FnOnce() -> R + Send) -> Result<R, String> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| e.to_string())?;
    Ok(pool.install(f))
}

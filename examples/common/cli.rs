//! A tiny command-line parser shared by the examples (`--key value` and `--flag`).
#![allow(dead_code)]

use std::collections::HashMap;
use std::str::FromStr;

pub struct Args {
    values: HashMap<String, String>,
    flags: Vec<String>,
}

impl Args {
    /// Parses `std::env::args`, accepting only the listed options (`valued` take a value).
    pub fn parse(valued: &[&str], flags: &[&str]) -> Result<Self, String> {
        let mut values = HashMap::new();
        let mut seen = Vec::new();
        let mut it = std::env::args().skip(1);
        while let Some(a) = it.next() {
            let key = a
                .strip_prefix("--")
                .ok_or_else(|| format!("unexpected argument '{a}'"))?;
            if valued.contains(&key) {
                let v = it.next().ok_or_else(|| format!("--{key} needs a value"))?;
                values.insert(key.to_string(), v);
            } else if flags.contains(&key) {
                seen.push(key.to_string());
            } else {
                return Err(format!("unknown option --{key} (see --help)"));
            }
        }
        Ok(Self {
            values,
            flags: seen,
        })
    }

    pub fn flag(&self, key: &str) -> bool {
        self.flags.iter().any(|f| f == key)
    }

    /// The value of `--key`, parsed, or `default`.
    pub fn get<V: FromStr>(&self, key: &str, default: V) -> Result<V, String>
    where
        V::Err: std::fmt::Display,
    {
        match self.values.get(key) {
            None => Ok(default),
            Some(s) => s
                .parse()
                .map_err(|e| format!("bad value '{s}' for --{key}: {e}")),
        }
    }

    pub fn opt(&self, key: &str) -> Option<&str> {
        self.values.get(key).map(String::as_str)
    }

    /// The scheme of `--scheme <spec>` (a [`gsph::select::SchemeSpec`] name), or the default
    /// `gsph2/exact/linear/minmod`.
    pub fn scheme(&self) -> Result<gsph::select::SchemeSpec, String> {
        self.get("scheme", gsph::select::SchemeSpec::default())
    }
}

/// The `--help` lines of `--scheme`.
pub const SCHEME_HELP: &str =
    "  --scheme <spec>                   scheme name (default gsph2 = gsph2/exact/linear/minmod):
                                    sph[/kernel=K][/eta=E][/gradh=on|off][/balsara=on|off]
                                    cw03[/SOLVER][/kernel=K][/eta=E]
                                    gsph1[/SOLVER[/INTERP]][/eta=E][/sigma=1|sqrt2]
                                    gsph2[/SOLVER[/INTERP[/LIMITER]]][/eta=E][/sigma=1|sqrt2]
                                    SOLVER exact|vanleer|hllc|acoustic, INTERP linear|cubic|point,
                                    LIMITER minmod|mc|vanleer|unlimited,
                                    K m4|wendland-c2|wendland-c4|gaussian (default m4)";

/// Runs `f` on a rayon pool of `threads` threads (0: rayon's default).
pub fn with_threads<R: Send>(threads: usize, f: impl FnOnce() -> R + Send) -> Result<R, String> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| e.to_string())?;
    Ok(pool.install(f))
}

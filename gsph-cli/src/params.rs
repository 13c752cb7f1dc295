//! Run parameters: the keys of a parameter file and of the command line, their defaults and
//! their checks.
//!
//! [`Params`] is the file form (every key optional, unknown keys refused); the command line
//! gives the same keys, and a key given on the command line overrides the file's
//! ([`Params::over`]). [`Params::resolve`] fills in the defaults of the scene and checks every
//! value, giving a [`Resolved`] set whose [`Resolved::to_params`] is written as `params.toml`:
//! a parameter file that repeats the run exactly.

use std::fmt;
use std::path::{Path, PathBuf};

use clap::ValueEnum;
use gsph::RunConfig;
use gsph::riemann::State;
use gsph::scene::blob::Blob;
use gsph::scene::khi::Khi;
use gsph::scene::{Damping, DensityStep, ShockTube};
pub use gsph::select::Precision;
use gsph::select::SchemeSpec;
use serde::{Deserialize, Serialize};

/// A scene of [`gsph::scene`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, ValueEnum)]
pub enum SceneName {
    /// Sod's shock tube (Toro's test 1).
    #[serde(rename = "sod")]
    #[value(name = "sod")]
    Sod,
    /// Toro (2009) Table 4.1 test 1 (Sod).
    #[serde(rename = "toro1")]
    #[value(name = "toro1")]
    Toro1,
    /// Toro test 2, the 123 problem (open ends by default).
    #[serde(rename = "toro2")]
    #[value(name = "toro2")]
    Toro2,
    /// Toro test 3, left half of the Woodward-Colella blast wave.
    #[serde(rename = "toro3")]
    #[value(name = "toro3")]
    Toro3,
    /// Toro test 4, right half of the blast wave.
    #[serde(rename = "toro4")]
    #[value(name = "toro4")]
    Toro4,
    /// Toro test 5, collision of the shocks of tests 3 and 4 (open ends by default).
    #[serde(rename = "toro5")]
    #[value(name = "toro5")]
    Toro5,
    /// A shock tube between the states `left` and `right` (rho,u,P) with `gamma`.
    #[serde(rename = "tube")]
    #[value(name = "tube")]
    Tube,
    /// McNally et al. (2012) smooth shear layer (2-D, periodic unit box).
    #[serde(rename = "shear")]
    #[value(name = "shear")]
    Shear,
    /// Cha, Inutsuka & Nayakshin (2010) §4.1 KHI, density 1:2.
    #[serde(rename = "khi-1to2")]
    #[value(name = "khi-1to2")]
    Khi1to2,
    /// Their §4.2 KHI, density 1:10.
    #[serde(rename = "khi-1to10")]
    #[value(name = "khi-1to10")]
    Khi1to10,
    /// Their §4.3 KHI, 1:2 on a lattice rotated by 45°.
    #[serde(rename = "khi-diagonal")]
    #[value(name = "khi-diagonal")]
    KhiDiagonal,
    /// Their Fig. 1 density step 1:2 in pressure equilibrium (1-D or 2-D, periodic).
    #[serde(rename = "step-1to2")]
    #[value(name = "step-1to2")]
    Step1to2,
    /// Their Fig. 1 density step 1:10.
    #[serde(rename = "step-1to10")]
    #[value(name = "step-1to10")]
    Step1to10,
    /// Their §3.2 (Fig. 2) perturbation damping test: a displaced interface between layers 1:2.
    #[serde(rename = "damping")]
    #[value(name = "damping")]
    Damping,
    /// Their §4.4 (Fig. 7) blob test: a blob of density 10 in a Mach 5 wind, made of a glass.
    #[serde(rename = "blob")]
    #[value(name = "blob")]
    Blob,
}

impl SceneName {
    /// The name in a parameter file and on the command line.
    pub fn as_str(&self) -> &'static str {
        match self {
            SceneName::Sod => "sod",
            SceneName::Toro1 => "toro1",
            SceneName::Toro2 => "toro2",
            SceneName::Toro3 => "toro3",
            SceneName::Toro4 => "toro4",
            SceneName::Toro5 => "toro5",
            SceneName::Tube => "tube",
            SceneName::Shear => "shear",
            SceneName::Khi1to2 => "khi-1to2",
            SceneName::Khi1to10 => "khi-1to10",
            SceneName::KhiDiagonal => "khi-diagonal",
            SceneName::Step1to2 => "step-1to2",
            SceneName::Step1to10 => "step-1to10",
            SceneName::Damping => "damping",
            SceneName::Blob => "blob",
        }
    }

    /// Toro's test number of the shock-tube scenes named after it (Sod is test 1).
    pub fn toro(&self) -> Option<usize> {
        match self {
            SceneName::Sod | SceneName::Toro1 => Some(1),
            SceneName::Toro2 => Some(2),
            SceneName::Toro3 => Some(3),
            SceneName::Toro4 => Some(4),
            SceneName::Toro5 => Some(5),
            _ => None,
        }
    }

    /// Whether the scene is a shock tube (1-D, 2-D or 3-D).
    pub fn is_tube(&self) -> bool {
        self.toro().is_some() || *self == SceneName::Tube
    }

    /// The density ratio of the density-step scenes.
    pub fn step_ratio(&self) -> Option<f64> {
        match self {
            SceneName::Step1to2 => Some(2.0),
            SceneName::Step1to10 => Some(10.0),
            _ => None,
        }
    }

    /// The KHI set-up of the KHI scenes.
    pub fn khi(&self) -> Option<Khi> {
        match self {
            SceneName::Khi1to2 => Some(Khi::cin10_1to2()),
            SceneName::Khi1to10 => Some(Khi::cin10_1to10()),
            SceneName::KhiDiagonal => Some(Khi::cin10_diagonal()),
            _ => None,
        }
    }
}

impl fmt::Display for SceneName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Serde for an optional library value through its `Display` and `FromStr` (the spellings of
/// [`gsph::select`]).
mod as_text {
    use std::fmt::Display;
    use std::str::FromStr;

    use serde::{Deserialize, Deserializer, Serializer, de};

    pub fn serialize<S: Serializer, T: Display>(v: &Option<T>, s: S) -> Result<S::Ok, S::Error> {
        match v {
            Some(v) => s.collect_str(v),
            None => s.serialize_none(),
        }
    }

    pub fn deserialize<'de, D, T>(d: D) -> Result<Option<T>, D::Error>
    where
        D: Deserializer<'de>,
        T: FromStr<Err: Display>,
    {
        let text = String::deserialize(d)?;
        text.parse().map(Some).map_err(de::Error::custom)
    }
}

/// Boundary at the ends of a shock tube.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum Ends {
    /// Reflecting walls.
    Mirror,
    /// Particles may leave.
    Open,
}

/// The keys of a parameter file (TOML) and of the command line, every one optional. Unknown
/// keys are an error.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub scene: Option<SceneName>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub scheme: Option<String>,
    #[serde(default, with = "as_text", skip_serializing_if = "Option::is_none")]
    pub precision: Option<Precision>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dim: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub n: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub nx: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub chi: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub left: Option<[f64; 3]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub right: Option<[f64; 3]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gamma: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ends: Option<Ends>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub t_end: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_steps: Option<u64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub snapshot_every: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub diagnostics_every: Option<u64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub checkpoint_every_steps: Option<u64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub checkpoint_every_seconds: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub out: Option<PathBuf>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub threads: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub quiet: Option<bool>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub force_factor: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dt_max: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dt_min: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sort_every: Option<u64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub skin: Option<f64>,
}

/// A parameter that is missing, out of range or not meant for the scene; `key` names it.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamError {
    pub key: &'static str,
    pub message: String,
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "parameter `{}`: {}", self.key, self.message)
    }
}

impl std::error::Error for ParamError {}

fn err<T>(key: &'static str, message: impl Into<String>) -> Result<T, ParamError> {
    Err(ParamError {
        key,
        message: message.into(),
    })
}

/// The keys a restart may change: they do not enter the state of the run.
pub const RESTART_KEYS: &[&str] = &[
    "t_end",
    "max_steps",
    "threads",
    "quiet",
    "checkpoint_every_steps",
    "checkpoint_every_seconds",
];

/// The resolution of a scene: particles of a shock tube, or lattice columns of a 2-D scene.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Resolution {
    /// About this many particles in the tube (`n`).
    Particles(usize),
    /// Lattice columns (`nx`): the shear layer's nx × nx, the KHI and damping upper layer's
    /// columns, the density step's light columns per unit length.
    Columns(usize),
}

/// Checked parameters with every default filled in.
#[derive(Clone, Debug, PartialEq)]
pub struct Resolved {
    pub scene: SceneName,
    pub scheme: SchemeSpec,
    pub precision: Precision,
    pub dim: usize,
    pub resolution: Resolution,
    /// The damping scene's density ratio of the lower layer to the upper (`None` for the other
    /// scenes).
    pub chi: Option<usize>,
    /// The shock tube of a tube scene.
    pub tube: Option<ShockTube>,
    pub t_end: f64,
    /// Stop (with a checkpoint) when the step count reaches this.
    pub max_steps: Option<u64>,
    pub snapshot_every: f64,
    pub diagnostics_every: u64,
    /// 0: no checkpoints by step count.
    pub checkpoint_every_steps: u64,
    /// 0: no checkpoints by wall clock.
    pub checkpoint_every_seconds: f64,
    pub out: PathBuf,
    /// 0: rayon's default (all cores).
    pub threads: usize,
    pub quiet: bool,
    pub config: RunConfig,
}

macro_rules! over {
    ($a:expr, $b:expr, [$($f:ident),+ $(,)?]) => {
        Params { $($f: $a.$f.or($b.$f)),+ }
    };
}

impl Params {
    /// These parameters over `base`: every key set here wins.
    pub fn over(self, base: Params) -> Params {
        over!(
            self,
            base,
            [
                scene,
                scheme,
                precision,
                dim,
                n,
                nx,
                chi,
                left,
                right,
                gamma,
                ends,
                t_end,
                max_steps,
                snapshot_every,
                diagnostics_every,
                checkpoint_every_steps,
                checkpoint_every_seconds,
                out,
                threads,
                quiet,
                force_factor,
                dt_max,
                dt_min,
                sort_every,
                skin,
            ]
        )
    }

    /// Parses a parameter file; an unknown key, a value of the wrong type and a syntax error are
    /// errors naming the key or the line.
    pub fn from_toml(text: &str) -> Result<Params, String> {
        toml::from_str(text).map_err(|e| e.to_string())
    }

    /// Reads the parameter file at `path`.
    pub fn read(path: &Path) -> Result<Params, crate::Error> {
        let text = std::fs::read_to_string(path).map_err(|source| crate::Error::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Params::from_toml(&text).map_err(|message| crate::Error::Config {
            path: path.to_path_buf(),
            message,
        })
    }

    /// Fills in the defaults of the scene and checks every value (a [`ParamError`] naming the
    /// key): a scene and a scheme that parses ([`SchemeSpec`]); `dim` 1, 2 or 3 for shock tubes
    /// (default 1), 1 or 2 for the density steps (default 1), 2 for the other scenes; `n` ≥ 18
    /// only for shock tubes (default 400), `nx` ≥ 4 only for the shear layer (default 64), the
    /// KHI scenes (default 64), the density steps (light columns per unit length, default 41)
    /// and the damping test (upper-layer columns, default 40); `chi` ≥ 1 only for the damping
    /// test (the lower layer's density over the upper's, default 2); `left`,
    /// `right` (ρ, u, P) and `gamma` (default 1.4) only for `tube`, which needs both states;
    /// `ends` only for shock tubes (default open for Toro's tests 2 and 5, mirror otherwise);
    /// `t_end`, `snapshot_every` finite and positive; `diagnostics_every` and `max_steps` ≥ 1;
    /// `checkpoint_every_steps` and `checkpoint_every_seconds` ≥ 0 (0: off);
    /// `force_factor`, `dt_max`, `dt_min` as [`RunConfig::validate`].
    pub fn resolve(&self) -> Result<Resolved, ParamError> {
        let Some(scene) = self.scene else {
            return err(
                "scene",
                "no scene: name one on the command line or set `scene` in the parameter file",
            );
        };
        let scheme: SchemeSpec = match &self.scheme {
            None => SchemeSpec::default(),
            Some(s) => s.parse().map_err(|e: gsph::select::SpecError| ParamError {
                key: "scheme",
                message: format!("'{s}': {e}"),
            })?,
        };
        let tube_scene = scene.is_tube();
        let step_scene = scene.step_ratio().is_some();
        let dim = self
            .dim
            .unwrap_or(if tube_scene || step_scene { 1 } else { 2 });
        if tube_scene && !(1..=3).contains(&dim) {
            return err(
                "dim",
                format!("{dim}: a shock tube is run in 1, 2 or 3 dimensions"),
            );
        }
        if step_scene && !(1..=2).contains(&dim) {
            return err(
                "dim",
                format!("{dim}: the density step is run in 1 or 2 dimensions"),
            );
        }
        if !tube_scene && !step_scene && dim != 2 {
            return err("dim", format!("{dim}: the {scene} scene is 2-D"));
        }
        let not_for = |key: &'static str, what: &str| -> Result<(), ParamError> {
            err(key, format!("{what}, not to the {scene} scene"))
        };
        let resolution = if tube_scene || scene == SceneName::Blob {
            if self.nx.is_some() {
                not_for(
                    "nx",
                    "applies to the shear, KHI, step and damping scenes (lattice columns)",
                )?;
            }
            let (default, least, what) = if tube_scene {
                (400, 18, "a shock tube needs")
            } else {
                (256, 64, "the blob's glass tile needs")
            };
            let n = self.n.unwrap_or(default);
            if n < least {
                return err("n", format!("{n}: {what} at least {least} particles"));
            }
            Resolution::Particles(n)
        } else {
            if self.n.is_some() {
                not_for(
                    "n",
                    "applies to shock tubes (particle count) and the blob (particles of its glass tile); use nx",
                )?;
            }
            let nx = self.nx.unwrap_or(match scene {
                SceneName::Damping => 40,
                _ if step_scene => 41,
                _ => 64,
            });
            if nx < 4 {
                return err("nx", format!("{nx}: at least 4 lattice columns"));
            }
            Resolution::Columns(nx)
        };
        let chi = if scene == SceneName::Damping {
            let chi = self.chi.unwrap_or(Damping::cin10().chi);
            if chi == 0 {
                return err(
                    "chi",
                    "0: the lower layer is chi times denser than the upper; at least 1",
                );
            }
            Some(chi)
        } else {
            if self.chi.is_some() {
                not_for("chi", "applies to the damping scene (its density ratio)")?;
            }
            None
        };
        let tube = if tube_scene {
            if scene != SceneName::Tube {
                for (key, set) in [
                    ("left", self.left.is_some()),
                    ("right", self.right.is_some()),
                    ("gamma", self.gamma.is_some()),
                ] {
                    if set {
                        not_for(
                            key,
                            "applies to the tube scene (Toro's tests have their states)",
                        )?;
                    }
                }
            }
            let tube = match scene.toro() {
                Some(k) => ShockTube::toro(k).map_err(|e| ParamError {
                    key: "scene",
                    message: e.to_string(),
                })?,
                None => {
                    let state = |key: &'static str, v: Option<[f64; 3]>| match v {
                        Some([rho, u, p]) => Ok(State { rho, u, p }),
                        None => err(key, "the tube scene needs both states, as [rho, u, P]"),
                    };
                    let left = state("left", self.left)?;
                    let right = state("right", self.right)?;
                    let gamma = self.gamma.unwrap_or(1.4);
                    if !(gamma.is_finite() && gamma > 1.0) {
                        return err("gamma", format!("{gamma}: must be finite and above 1"));
                    }
                    ShockTube::new(left, right, gamma).map_err(|e| ParamError {
                        key: "left",
                        message: format!("the states left | right: {e}"),
                    })?
                }
            };
            let ends = self.ends.unwrap_or(match scene {
                SceneName::Toro2 | SceneName::Toro5 => Ends::Open,
                _ => Ends::Mirror,
            });
            let boundary = match ends {
                Ends::Mirror => gsph::Boundary::Mirror,
                Ends::Open => gsph::Boundary::Open,
            };
            Some(tube.with_ends(boundary).map_err(|e| ParamError {
                key: "ends",
                message: e.to_string(),
            })?)
        } else {
            for (key, set) in [
                ("left", self.left.is_some()),
                ("right", self.right.is_some()),
                ("gamma", self.gamma.is_some()),
                ("ends", self.ends.is_some()),
            ] {
                if set {
                    not_for(key, "applies to shock tubes")?;
                }
            }
            None
        };
        let t_end = self
            .t_end
            .unwrap_or_else(|| default_t_end(scene, resolution));
        positive("t_end", t_end)?;
        let snapshot_every = self.snapshot_every.unwrap_or(t_end / 10.0);
        positive("snapshot_every", snapshot_every)?;
        let diagnostics_every = self.diagnostics_every.unwrap_or(1);
        if diagnostics_every == 0 {
            return err(
                "diagnostics_every",
                "0: must be at least 1 (a row every k steps)",
            );
        }
        if self.max_steps == Some(0) {
            return err("max_steps", "0: must be at least 1");
        }
        let checkpoint_every_seconds = self.checkpoint_every_seconds.unwrap_or(600.0);
        if !(checkpoint_every_seconds.is_finite() && checkpoint_every_seconds >= 0.0) {
            return err(
                "checkpoint_every_seconds",
                format!("{checkpoint_every_seconds}: must be finite and non-negative (0: off)"),
            );
        }
        let defaults = RunConfig::default();
        let config = RunConfig {
            force_factor: self.force_factor.unwrap_or(defaults.force_factor),
            dt_max: self.dt_max.unwrap_or(defaults.dt_max),
            dt_min: self.dt_min.unwrap_or(defaults.dt_min),
            sort_every: self.sort_every.unwrap_or(defaults.sort_every),
            skin: self.skin.unwrap_or(defaults.skin),
        };
        config.validate().map_err(|e| match e {
            gsph::Error::InvalidParameter {
                name,
                value,
                reason,
            } => ParamError {
                key: name,
                message: format!("{value}: {reason}"),
            },
            other => ParamError {
                key: "force_factor",
                message: other.to_string(),
            },
        })?;
        Ok(Resolved {
            scene,
            scheme,
            precision: self.precision.unwrap_or(Precision::F64),
            dim,
            resolution,
            chi,
            tube,
            t_end,
            max_steps: self.max_steps,
            snapshot_every,
            diagnostics_every,
            checkpoint_every_steps: self.checkpoint_every_steps.unwrap_or(0),
            checkpoint_every_seconds,
            out: self
                .out
                .clone()
                .unwrap_or_else(|| PathBuf::from("runs").join(scene.as_str())),
            threads: self.threads.unwrap_or(0),
            quiet: self.quiet.unwrap_or(false),
            config,
        })
    }
}

/// A parameter value as it reads in a message: the value, or `unset`.
fn show<T: fmt::Debug>(v: &Option<T>) -> String {
    v.as_ref()
        .map_or_else(|| "unset".to_string(), |x| format!("{x:?}"))
}

#[allow(
    clippy::neg_cmp_op_on_partial_ord,
    reason = "`!(a > b)` is true for NaN, which must fail the check"
)]
fn positive(key: &'static str, value: f64) -> Result<(), ParamError> {
    if !(value.is_finite() && value > 0.0) {
        return err(key, format!("{value}: must be finite and positive"));
    }
    Ok(())
}

/// End times: Toro's (2009, Table 4.1) for his tests, 0.2 for Sod and other tubes, one time unit
/// for the shear layer, 2 τ_KH for the KHI scenes, the sound crossing time of the light slab
/// ([`DensityStep::crossing_time`]) for the density steps, 4 t_sc (their Fig. 2) for the
/// damping test, 8 τ_cc = 2.5 τ_KH,blob (their Fig. 7) for the blob.
fn default_t_end(scene: SceneName, resolution: Resolution) -> f64 {
    if let (Some(ratio), Resolution::Columns(nx)) = (scene.step_ratio(), resolution) {
        return DensityStep::cin10(ratio, nx).crossing_time();
    }
    match scene {
        SceneName::Damping => 4.0 * Damping::T_SC,
        SceneName::Blob => 8.0 * Blob::cin10().tau_cc(),
        SceneName::Sod | SceneName::Tube => 0.2,
        SceneName::Toro1 => 0.25,
        SceneName::Toro2 => 0.15,
        SceneName::Toro3 => 0.012,
        SceneName::Toro4 | SceneName::Toro5 => 0.035,
        SceneName::Shear => 1.0,
        _ => scene.khi().map_or(1.0, |k| 2.0 * k.tau_kh()),
    }
}

impl Resolved {
    /// The parameter file of this run: every key the scene takes, with its value.
    pub fn to_params(&self) -> Params {
        let (n, nx) = match self.resolution {
            Resolution::Particles(n) => (Some(n), None),
            Resolution::Columns(nx) => (None, Some(nx)),
        };
        let st = |s: State<f64>| [s.rho, s.u, s.p];
        let custom = self.scene == SceneName::Tube;
        Params {
            scene: Some(self.scene),
            scheme: Some(self.scheme.to_string()),
            precision: Some(self.precision),
            dim: Some(self.dim),
            n,
            nx,
            chi: self.chi,
            left: self.tube.filter(|_| custom).map(|t| st(t.left())),
            right: self.tube.filter(|_| custom).map(|t| st(t.right())),
            gamma: self.tube.filter(|_| custom).map(|t| t.gamma()),
            ends: self.tube.map(|t| match t.ends() {
                gsph::Boundary::Open => Ends::Open,
                _ => Ends::Mirror,
            }),
            t_end: Some(self.t_end),
            max_steps: self.max_steps,
            snapshot_every: Some(self.snapshot_every),
            diagnostics_every: Some(self.diagnostics_every),
            checkpoint_every_steps: Some(self.checkpoint_every_steps),
            checkpoint_every_seconds: Some(self.checkpoint_every_seconds),
            out: Some(self.out.clone()),
            threads: Some(self.threads),
            quiet: Some(self.quiet),
            force_factor: Some(self.config.force_factor),
            dt_max: Some(self.config.dt_max),
            dt_min: Some(self.config.dt_min),
            sort_every: Some(self.config.sort_every),
            skin: Some(self.config.skin),
        }
    }

    /// `params.toml`: [`Resolved::to_params`] as TOML.
    pub fn to_toml(&self) -> Result<String, crate::Error> {
        toml::to_string(&self.to_params()).map_err(|e| crate::Error::Config {
            path: PathBuf::from("params.toml"),
            message: e.to_string(),
        })
    }

    /// The first key, other than [`RESTART_KEYS`] and `out`, whose value differs from `other`'s.
    pub fn differs_from(&self, other: &Resolved) -> Option<(&'static str, String, String)> {
        let (a, b) = (self.to_params(), other.to_params());
        macro_rules! cmp {
            ($($f:ident),+) => {
                $(if a.$f != b.$f {
                    return Some((stringify!($f), show(&b.$f), show(&a.$f)));
                })+
            };
        }
        cmp!(
            scene,
            scheme,
            precision,
            dim,
            n,
            nx,
            chi,
            left,
            right,
            gamma,
            ends,
            snapshot_every,
            diagnostics_every,
            force_factor,
            dt_max,
            dt_min,
            sort_every,
            skin
        );
        None
    }
}

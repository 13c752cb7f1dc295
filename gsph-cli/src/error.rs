//! The errors of the run command.

use std::fmt;
use std::path::PathBuf;

use crate::checkpoint::CheckpointError;
use crate::params::ParamError;

/// Why a run could not start, continue or finish.
#[derive(Debug)]
pub enum Error {
    /// A parameter is missing, out of range or not meant for the scene.
    Param(ParamError),
    /// A parameter file does not parse (unknown key, wrong type, syntax); `message` names the key
    /// or line.
    Config { path: PathBuf, message: String },
    /// A restart names a parameter whose value differs from the checkpoint's.
    RestartMismatch {
        key: &'static str,
        checkpoint: String,
        given: String,
    },
    /// Reading or writing a file failed.
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    /// A checkpoint is unreadable, corrupt or of another run.
    Checkpoint {
        path: PathBuf,
        source: CheckpointError,
    },
    /// Writing a VTK file failed.
    Vtk { path: PathBuf, message: String },
    /// The scene or the simulation could not be set up.
    Setup(gsph::Error),
    /// The thread pool could not be built.
    Threads(String),
    /// A step failed (an unphysical state); the last good state was written to `snapshot` and
    /// `checkpoint`.
    Step {
        error: gsph::Error,
        step: u64,
        time: f64,
        snapshot: PathBuf,
        checkpoint: PathBuf,
    },
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Param(e) => write!(f, "{e}"),
            Error::Config { path, message } => {
                write!(f, "parameter file {}: {message}", path.display())
            }
            Error::RestartMismatch {
                key,
                checkpoint,
                given,
            } => write!(
                f,
                "parameter `{key}`: the checkpoint's run has {checkpoint}, not {given} (a restart \
                 may change only {})",
                crate::params::RESTART_KEYS.join(", ")
            ),
            Error::Io { path, source } => write!(f, "{}: {source}", path.display()),
            Error::Checkpoint { path, source } => {
                write!(f, "checkpoint {}: {source}", path.display())
            }
            Error::Vtk { path, message } => write!(f, "{}: {message}", path.display()),
            Error::Setup(e) => write!(f, "setting up the run: {e}"),
            Error::Threads(e) => write!(f, "thread pool: {e}"),
            Error::Step {
                error,
                step,
                time,
                snapshot,
                checkpoint,
            } => write!(
                f,
                "{error}; the last good state (step {step}, t = {time}) is in {} and {}",
                snapshot.display(),
                checkpoint.display()
            ),
        }
    }
}

impl std::error::Error for Error {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Error::Param(e) => Some(e),
            Error::Io { source, .. } => Some(source),
            Error::Checkpoint { source, .. } => Some(source),
            Error::Setup(e) | Error::Step { error: e, .. } => Some(e),
            _ => None,
        }
    }
}

impl From<ParamError> for Error {
    fn from(e: ParamError) -> Self {
        Error::Param(e)
    }
}

/// `map_err` helper: an I/O error at `path`.
pub(crate) fn io(path: &std::path::Path) -> impl FnOnce(std::io::Error) -> Error + '_ {
    move |source| Error::Io {
        path: path.to_path_buf(),
        source,
    }
}

//! The one error type of the paper checks.

use std::fmt;
use std::path::{Path, PathBuf};

/// Any failure of a check, of its outputs or of the command line.
#[derive(Debug)]
pub enum Error {
    /// The library refused a set-up or a run failed.
    Gsph(gsph::Error),
    /// A scheme name that is neither a [`gsph::select::SchemeSpec`] nor a variant of
    /// [`crate::variants`].
    Scheme(String),
    /// Reading or writing `path`.
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    /// Rendering a figure (layout, range, font or backend error).
    Plot(String),
    /// A bad command line or a bad argument of a check (resolution, dimension, end time).
    Usage(String),
    /// An eigenvalue solver did not converge.
    Eigen(faer::linalg::evd::EvdError),
    /// A panic inside a run, caught so that a long run matrix records it as a failed run.
    Panic(String),
}

/// `Result` with [`Error`].
pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    /// An I/O error at `path`.
    pub fn io(path: &Path, source: std::io::Error) -> Self {
        Error::Io {
            path: path.to_path_buf(),
            source,
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Gsph(e) => write!(f, "{e}"),
            Error::Scheme(s) => write!(f, "scheme: {s}"),
            Error::Io { path, source } => write!(f, "{}: {source}", path.display()),
            Error::Plot(s) => write!(f, "plot error: {s}"),
            Error::Usage(s) => write!(f, "{s}"),
            Error::Eigen(e) => write!(f, "eigenvalue solver: {e:?}"),
            Error::Panic(s) => write!(f, "panic: {s}"),
        }
    }
}

impl std::error::Error for Error {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Error::Gsph(e) => Some(e),
            Error::Io { source, .. } => Some(source),
            _ => None,
        }
    }
}

impl From<gsph::Error> for Error {
    fn from(e: gsph::Error) -> Self {
        Error::Gsph(e)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_name_their_cause() {
        let e = Error::io(
            Path::new("/x/y.csv"),
            std::io::Error::new(std::io::ErrorKind::NotFound, "gone"),
        );
        assert_eq!(e.to_string(), "/x/y.csv: gone");
        assert!(std::error::Error::source(&e).is_some());
        assert_eq!(Error::Plot("bad".into()).to_string(), "plot error: bad");
        assert_eq!(
            Error::Usage("--nx needs a value".into()).to_string(),
            "--nx needs a value"
        );
        assert_eq!(Error::Panic("index 3".into()).to_string(), "panic: index 3");
    }
}

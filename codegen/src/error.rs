//! The crate's one error type.

use std::path::PathBuf;

/// Everything that can go wrong while loading, deriving, verifying or emitting a model.
///
/// Messages are lowercase without a trailing period and name the file, the
/// element and the problem.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A file could not be read.
    #[error("{path}: cannot read file: {reason}")]
    Io {
        /// The file.
        path: PathBuf,
        /// What the operating system said.
        reason: String,
    },
    /// A description is invalid; `element` names the offending link, joint or key.
    #[error("{path}: {element}: {problem}")]
    Invalid {
        /// The file holding the problem.
        path: PathBuf,
        /// The element, e.g. `joint 'wheel_r_joint'` or `base.link`.
        element: String,
        /// What is wrong with it.
        problem: String,
    },
}

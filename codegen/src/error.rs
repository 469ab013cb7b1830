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
    /// An expression uses a symbol that has no value or binding.
    #[error("expression: symbol '{name}' is unbound")]
    UnboundSymbol {
        /// The symbol's name.
        name: String,
    },
    /// Module generation failed for a robot; `element` names the function or item.
    #[error("{path}: {element}: {problem}")]
    Generate {
        /// The robot's description file.
        path: PathBuf,
        /// The generated function or item, e.g. `fn coriolis_matrix`.
        element: String,
        /// What is wrong with it.
        problem: String,
    },
    /// A derived model violates a structural property; `entry` names the matrix entry.
    #[error("{path}: property '{property}' fails at entry {entry}: {detail}")]
    PropertyFailed {
        /// The robot's description file.
        path: PathBuf,
        /// The property, e.g. `Mdot - 2C skew`.
        property: String,
        /// The offending entry, e.g. `(theta, joint1)`.
        entry: String,
        /// Numbers: the residual, the tolerance and the state.
        detail: String,
    },
    /// Rust emission failed; `reason` names the function and the problem.
    #[error("emit: {reason}")]
    Emit {
        /// The function and what went wrong.
        reason: String,
    },
}

impl Error {
    /// Shorthand for [`Error::Invalid`].
    pub(crate) fn invalid(
        path: impl Into<PathBuf>,
        element: impl Into<String>,
        problem: impl Into<String>,
    ) -> Self {
        Self::Invalid {
            path: path.into(),
            element: element.into(),
            problem: problem.into(),
        }
    }
}

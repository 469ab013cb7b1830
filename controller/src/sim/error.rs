//! The simulator's one error type.

use std::path::PathBuf;

/// Everything that can go wrong while loading a scenario, simulating it or writing its results.
///
/// Messages are lowercase without a trailing period and name the file, the element and the problem.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A file could not be read or written.
    #[error("{path}: {reason}")]
    Io {
        /// The file or directory.
        path: PathBuf,
        /// What the operating system said.
        reason: String,
    },
    /// A scenario file is invalid; `element` names the offending key.
    #[error("{path}: {element}: {problem}")]
    Scenario {
        /// The scenario file.
        path: PathBuf,
        /// The key, e.g. `friction.a0` or `runs[1]`.
        element: String,
        /// What is wrong with it.
        problem: String,
    },
    /// The plant cannot be integrated (singular mass matrix, non-finite state).
    #[error("plant at t = {time} s: {problem}")]
    Plant {
        /// Simulation time of the failure, s.
        time: f64,
        /// What went wrong.
        problem: String,
    },
    /// The model and the simulator disagree on dimensions.
    #[error("model {model}: {problem}")]
    Dimensions {
        /// The model's name.
        model: &'static str,
        /// Which dimensions disagree.
        problem: String,
    },
    /// The firmware of a processor-in-the-loop run failed or stopped answering.
    #[error("firmware at step {step}: {problem}")]
    Firmware {
        /// Control step (0 before the first).
        step: u64,
        /// What happened, with the firmware's own messages.
        problem: String,
    },
    /// A log (CSV) is invalid at a line and column (both from 1).
    #[error("{path}:{line}:{column}: {problem}")]
    Log {
        /// The log file.
        path: PathBuf,
        /// Line, from 1 (the header is line 1).
        line: usize,
        /// Column (field), from 1.
        column: usize,
        /// What is wrong.
        problem: String,
    },
    /// An identification could not be carried out on a log.
    #[error("{path}: identification: {problem}")]
    Identify {
        /// The log file.
        path: PathBuf,
        /// What went wrong.
        problem: String,
    },
    /// A plot could not be drawn.
    #[error("{path}: cannot draw plot: {reason}")]
    Plot {
        /// The PNG file.
        path: PathBuf,
        /// What plotters said.
        reason: String,
    },
}

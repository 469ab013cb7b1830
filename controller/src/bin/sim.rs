//! `sim`: runs scenario files, or a robot's default scenario, in the closed-loop simulator on any robot
//! of `model::ROBOTS`, and writes plots, a CSV log and metrics.
//!
//! Usually started by `cargo xtask sim [scenario ...] [--robot NAME] [--controller ...]`; the command
//! line is [`controller::sim::app::Args`].

use controller::sim::Error;
use std::process::ExitCode;

fn main() -> ExitCode {
    controller::sim::app::main(&model::ROBOTS, &|s, path, variants, progress| {
        model::dispatch!(s.robot.as_str(), m => controller::sim_run!(m, s, path, variants, progress),
        _ => Err(Error::Scenario {
            path: path.to_path_buf(),
            element: "robot".into(),
            problem: format!(
                "no generated robot '{}' in this simulator (known: {})",
                s.robot,
                model::ROBOTS.join(", ")
            ),
        }))
    })
}

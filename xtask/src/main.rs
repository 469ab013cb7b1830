//! Project automation: `cargo xtask codegen [--check]`, `eval`, `sim`, `identify`, `bench`, `pil`.

mod bench;
mod codegen;
mod eval;
mod identify;
mod pil;
mod sim;
mod workspace;

use clap::{Parser, Subcommand};

#[derive(Parser, Debug)]
#[command(
    name = "cargo xtask",
    about = "Project automation for the wheeled-mobile-manipulator toolkit"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Regenerate (or with --check, verify) the generated model crate.
    Codegen(codegen::Args),
    /// Evaluate a generated model at one state and print JSON.
    Eval(eval::Args),
    /// Run the paper's scenarios in the simulator, with plots and metrics.
    Sim(sim::Args),
    /// Fit a robot's base inertial parameters to an identification log.
    Identify(identify::Args),
    /// Benchmarks: derivation, emission and evaluation costs.
    Bench(bench::Args),
    /// Processor-in-the-loop: the firmware under QEMU against the simulator.
    Pil(pil::Args),
}

fn main() -> std::process::ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Codegen(a) => codegen::run(a),
        Command::Eval(a) => eval::run(a),
        Command::Sim(a) => sim::run(a),
        Command::Identify(a) => identify::run(a),
        Command::Bench(a) => bench::run(a),
        Command::Pil(a) => pil::run(a),
    };
    match result {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            std::process::ExitCode::FAILURE
        }
    }
}

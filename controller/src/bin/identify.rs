//! `identify`: fits a robot's base inertial parameters (and joint friction) to an identification log
//! and writes them as a parameter file the scenarios accept; the method is `controller::sim::identify`.
//!
//! Usually started by `cargo xtask identify --robot NAME --log PATH.csv [--json] [--out FILE.yaml]
//! [--friction]`. Prints a summary (or with `--json` exactly one JSON object); errors name the file,
//! line and column and exit non-zero, and the parameter file is written only when the fit succeeded,
//! atomically.

use clap::Parser;
use controller::sim::Error;
use controller::sim::identify::log::{IdentLog, plant_truth};
use controller::sim::identify::numeric::{Accessors, NumericModel};
use controller::sim::identify::report::Report;
use controller::sim::identify::{Options, identify};
use controller::sim::models::NominalParamsFile;
use controller::sim::output::write_atomic;
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::process::ExitCode;

/// Command-line arguments.
#[derive(Parser, Debug)]
#[command(
    name = "identify",
    about = "Fit base inertial parameters to an identification log"
)]
struct Args {
    /// Robot module (`model::ROBOTS`, generated with symbolic parameters).
    #[arg(long)]
    robot: String,
    /// The identification log (`identification_<run>.csv`); `plant_params.yaml` and
    /// `plant_friction.yaml` beside it, when present, are the truth.
    #[arg(long)]
    log: PathBuf,
    /// Print one JSON object instead of the summary.
    #[arg(long)]
    json: bool,
    /// Write the fitted parameters here (a parameter file for `nominal_params_file:`).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Fit each joint's Coulomb and viscous friction (on whenever the log's plant has friction).
    #[arg(long)]
    friction: bool,
    /// Cut-off of the zero-phase low-pass, Hz.
    #[arg(long, default_value_t = Options::default().cutoff)]
    cutoff: f64,
    /// Keep every N-th sample after filtering.
    #[arg(long, default_value_t = Options::default().decimate)]
    decimate: usize,
    /// Seconds dropped at each end of the log.
    #[arg(long, default_value_t = Options::default().trim)]
    trim: f64,
    /// The last fraction of the log kept for validation.
    #[arg(long, default_value_t = Options::default().validation_fraction)]
    validation_fraction: f64,
    /// A parameter file for the nominal model, the fit's starting point (default: `nominal_params.yaml`
    /// beside the log when there is one, else the description).
    #[arg(long)]
    nominal: Option<PathBuf>,
    /// Fit with the regressor found numerically from the dynamics alone, even when the robot's
    /// module has a generated one (a cross-check).
    #[arg(long)]
    numeric_regressor: bool,
}

/// Evaluates `$body` with `$m` naming the module of robot `$name` when that module has a generated
/// regressor (every robot generated with `parameters: symbolic`; list a new one here), else
/// `$otherwise`.
macro_rules! with_generated_regressor {
    ($name:expr, $m:ident => $body:expr, _ => $otherwise:expr) => {
        match $name {
            "paper" => {
                use model::paper as $m;
                $body
            }
            "arm7_sym" => {
                use model::arm7_sym as $m;
                $body
            }
            "offset_base" => {
                use model::offset_base as $m;
                $body
            }
            _ => $otherwise,
        }
    };
}

/// The description's parameters by name, with a nominal file's on top.
fn nominal_map(
    names: &[&str],
    get: &dyn Fn(&str) -> Option<f64>,
    file: Option<&NominalParamsFile>,
) -> BTreeMap<String, f64> {
    let mut nominal: BTreeMap<String, f64> = names
        .iter()
        .filter_map(|n| get(n).map(|v| (n.to_string(), v)))
        .collect();
    if let Some(f) = file {
        nominal.extend(f.params.clone());
    }
    nominal
}

fn run(args: &Args) -> Result<Report, Error> {
    let truth = plant_truth(&args.log)?;
    let opts = Options {
        cutoff: args.cutoff,
        decimate: args.decimate,
        trim: args.trim,
        validation_fraction: args.validation_fraction,
        friction: args.friction || truth.as_ref().is_some_and(|t| t.friction.is_some()),
        ..Options::default()
    };
    // The fit starts from --nominal, else the simulator's record of the controller's nominal model
    // beside the log, else the description.
    let beside = args
        .log
        .parent()
        .map(|d| d.join("nominal_params.yaml"))
        .filter(|p| p.is_file());
    let nominal_file = args
        .nominal
        .clone()
        .or(beside)
        .map(|p| NominalParamsFile::load(&p))
        .transpose()?;
    let unknown = || Error::Identify {
        path: args.log.clone(),
        problem: format!(
            "no generated robot '{}' (known: {})",
            args.robot,
            model::ROBOTS.join(", ")
        ),
    };
    if !args.numeric_regressor {
        let generated = with_generated_regressor!(args.robot.as_str(), m => {
            let base = m::Params::<f64>::default();
            let nominal = nominal_map(&m::Params::<f64>::NAMES, &|n| base.get(n), nominal_file.as_ref());
            let robot = controller::identification_model!(m, &args.robot, nominal);
            let log = IdentLog::load(&args.log, m::NQ, m::NU)?;
            let model = m::Model::new(base);
            Some(identify::<_, { m::NQ }, { m::NV }, { m::NU }, { m::NC }>(
                &model, &robot, &log, truth.as_ref(), &opts,
            ))
        }, _ => None);
        if let Some(r) = generated {
            return r;
        }
    }
    model::dispatch!(args.robot.as_str(), m => {
        let acc = Accessors {
            names: &m::Params::<f64>::NAMES,
            field: m::Params::<f64>::get_mut,
            make: m::Model::new,
        };
        if acc.names.is_empty() {
            return Err(Error::Identify {
                path: args.log.clone(),
                problem: format!(
                    "robot '{}' is generated with numeric parameters: there is nothing to identify \
                     (generate it with `parameters: symbolic`)",
                    args.robot
                ),
            });
        }
        let base = m::Params::<f64>::default();
        let nominal = nominal_map(acc.names, &|n| base.get(n), nominal_file.as_ref());
        let numeric = NumericModel::<_, _, { m::NQ }, { m::NV }>::new::<{ m::NU }, { m::NC }>(acc, base, 40);
        let robot = numeric.robot_model::<{ m::NU }, { m::NC }>(&args.robot, nominal);
        let log = IdentLog::load(&args.log, m::NQ, m::NU)?;
        let model = m::Model::new(base);
        identify::<_, { m::NQ }, { m::NV }, { m::NU }, { m::NC }>(&model, &robot, &log, truth.as_ref(), &opts)
    }, _ => Err(unknown()))
}

fn main() -> ExitCode {
    let args = Args::parse();
    match run(&args) {
        Ok(report) => {
            if let Some(out) = &args.out
                && let Err(e) = write_atomic(out, &report.params_yaml())
            {
                eprintln!("error: {e}");
                return ExitCode::FAILURE;
            }
            if args.json {
                print!("{}", report.json());
            } else {
                print!("{}", report.text());
                if let Some(out) = &args.out {
                    println!("parameters written to {}", out.display());
                }
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

//! The simulator's command line, shared by the `sim` binary (every robot of `model::ROBOTS`) and the
//! harness `cargo xtask sim --robot PATH` builds for a robot kept outside the repository.
//!
//! Each scenario is a name (looked up as `<scenarios>/<name>.yaml`) or a path, results go to
//! `<out>/<scenario>/`; `--robot NAME` runs the robot's default scenario
//! ([`super::scenario::DEFAULT_SCENARIO`]) into `<out>/<robot>/`. Paths not given are found from the
//! workspace root, looked up at run time from the current directory upwards (never from where the
//! binary was built, which may be another clone sharing the target directory).

use super::error::Error;
use super::output::{self, MetricsFile};
use super::plot;
use super::run::RunResult;
use super::scenario::Scenario;
use clap::Parser;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

/// Command-line arguments of the simulator.
#[derive(Parser, Debug)]
#[command(name = "sim", about = "Run scenarios in the closed-loop simulator")]
pub struct Args {
    /// Scenario names (files in --scenarios-dir) or paths; all scenarios when neither a scenario nor
    /// --robot is given.
    pub scenarios: Vec<String>,
    /// Run the default scenario of this robot (a generated module name); repeat for several.
    #[arg(long = "robot")]
    pub robots: Vec<String>,
    /// Controller variants to run instead of each scenario's list (feedback, nn, computed_torque,
    /// computed_torque_nn); repeat or separate by commas.
    #[arg(long = "controller", value_delimiter = ',')]
    pub controllers: Vec<String>,
    /// Folder holding the scenario files (default: `scenarios/` of the workspace root).
    #[arg(long)]
    pub scenarios_dir: Option<PathBuf>,
    /// Output folder; each scenario writes into `<out>/<scenario>/` (default: `target/sim/` of the
    /// workspace root).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Skip the PNG plots (metrics and CSV only).
    #[arg(long)]
    pub no_plots: bool,
    /// A parameter file (as `cargo xtask identify --out` writes it) for the controller's nominal model
    /// of every scenario run, in place of the scenario's `nominal_params_file`.
    #[arg(long, value_name = "FILE")]
    pub nominal_params: Option<PathBuf>,
}

/// Runs one scenario on the robot it names; `progress` gets the run label and its fraction done.
pub type Runner<'a> = &'a dyn Fn(
    &Scenario,
    &Path,
    Option<&[String]>,
    super::run::Progress<'_>,
) -> Result<Vec<RunResult>, Error>;

/// The workspace root: the nearest directory at or above the current one holding a `Cargo.toml` with a
/// `[workspace]` table.
pub fn workspace_root() -> Result<PathBuf, Error> {
    let cwd = std::env::current_dir().map_err(|e| Error::Io {
        path: PathBuf::from("."),
        reason: e.to_string(),
    })?;
    cwd.ancestors()
        .find(|d| {
            std::fs::read_to_string(d.join("Cargo.toml"))
                .is_ok_and(|t| t.lines().any(|l| l.trim() == "[workspace]"))
        })
        .map(Path::to_path_buf)
        .ok_or(Error::Io {
            path: cwd,
            reason: "is not inside a Cargo workspace (give --scenarios-dir and --out)".into(),
        })
}

/// A path given on the command line, or `default` under the workspace root.
fn or_root(given: &Option<PathBuf>, default: &[&str]) -> Result<PathBuf, Error> {
    match given {
        Some(p) => Ok(p.clone()),
        None => Ok(default
            .iter()
            .fold(workspace_root()?, |p, part| p.join(part))),
    }
}

/// Whether a scenario argument is a file path rather than a name in the scenario folder.
fn is_path(s: &str) -> bool {
    let p = Path::new(s);
    p.extension().is_some_and(|x| x == "yaml") || p.components().count() > 1
}

fn scenario_files(args: &Args) -> Result<Vec<PathBuf>, Error> {
    if args.scenarios.is_empty() && !args.robots.is_empty() {
        return Ok(Vec::new());
    }
    // The scenario folder is looked up only when a scenario is named or all are run.
    let dir = if args.scenarios.iter().all(|s| is_path(s)) && !args.scenarios.is_empty() {
        PathBuf::new()
    } else {
        or_root(&args.scenarios_dir, &["scenarios"])?
    };
    let dir = dir.as_path();
    if args.scenarios.is_empty() {
        let entries = std::fs::read_dir(dir).map_err(|e| Error::Io {
            path: dir.to_path_buf(),
            reason: e.to_string(),
        })?;
        let mut files: Vec<PathBuf> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "yaml"))
            .collect();
        files.sort();
        if files.is_empty() {
            return Err(Error::Io {
                path: dir.to_path_buf(),
                reason: "holds no .yaml scenario".into(),
            });
        }
        return Ok(files);
    }
    Ok(args
        .scenarios
        .iter()
        .map(|s| {
            if is_path(s) {
                PathBuf::from(s)
            } else {
                dir.join(format!("{s}.yaml"))
            }
        })
        .collect())
}

fn progress_bar(label: &str) -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::new(1000);
    let style = indicatif::ProgressStyle::with_template("{prefix:>28} [{bar:30}] {msg}")
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar());
    bar.set_style(style);
    bar.set_prefix(label.to_string());
    bar
}

/// Runs one scenario and writes `<out>/<stem>/` (log.csv, metrics.json, plots); returns table lines.
fn run_one(
    scenario: &Scenario,
    path: &Path,
    stem: &str,
    args: &Args,
    out: &Path,
    runner: Runner<'_>,
) -> Result<Vec<String>, Error> {
    let variants = (!args.controllers.is_empty()).then_some(args.controllers.as_slice());
    let bar = progress_bar(stem);
    let start = Instant::now();
    let mut on_progress = |name: &str, f: f64| {
        bar.set_message(name.to_string());
        bar.set_position((f * 1000.0) as u64);
    };
    let runs = runner(scenario, path, variants, &mut on_progress)?;
    // The scenario's wall time, all its runs together (they run on parallel threads).
    let wall_ms = start.elapsed().as_secs_f64() * 1e3;
    bar.finish_and_clear();
    let dir = out.join(stem);
    output::write(&dir.join("log.csv"), &output::csv(&runs))?;
    if scenario.identification_log {
        output::write_identification(&dir, scenario, &runs)?;
    }
    let file = MetricsFile {
        scenario: stem,
        robot: &scenario.robot,
        description: &scenario.description,
        duration: scenario.duration,
        plant_rate: scenario.plant_rate,
        controller_rate: scenario.controller_rate,
        runs: runs.iter().map(output::RunMetrics::from).collect(),
    };
    output::write(&dir.join("metrics.json"), &output::metrics_json(&file))?;
    if !args.no_plots {
        plot::draw_all(&dir, stem, &runs)?;
    }
    Ok(runs
        .iter()
        .map(|r| output::table_line(stem, &r.metrics, wall_ms, scenario.duration))
        .collect())
}

/// The scenario with `--nominal-params`, when given, as its `nominal_params_file`. A relative path
/// on the command line is the caller's, relative to the working directory (a scenario's own
/// `nominal_params_file` is relative to the scenario file), so it is made absolute here.
fn with_nominal(mut s: Scenario, args: &Args) -> Scenario {
    if let Some(p) = &args.nominal_params {
        let abs = if p.is_relative() {
            std::env::current_dir().map_or_else(|_| p.clone(), |d| d.join(p))
        } else {
            p.clone()
        };
        s.nominal_params_file = Some(abs);
    }
    s
}

/// Parses the command line and runs every scenario and robot it names through `runner`; `robots`
/// lists the robot names `runner` knows (for the error on an unknown `--robot`).
pub fn main(robots: &[&str], runner: Runner<'_>) -> ExitCode {
    let args = Args::parse();
    match run(&args, robots, runner) {
        Ok(ok) if ok => ExitCode::SUCCESS,
        Ok(_) => ExitCode::FAILURE,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

/// [`main`] on parsed arguments; Ok(false) when some scenario failed (each error is printed).
pub fn run(args: &Args, robots: &[&str], runner: Runner<'_>) -> Result<bool, Error> {
    let out = or_root(&args.out, &["target", "sim"])?;
    let files = scenario_files(args)?;
    let mut lines = Vec::new();
    let mut failed = false;
    let mut report = |r: Result<Vec<String>, Error>| match r {
        Ok(l) => lines.extend(l),
        Err(e) => {
            eprintln!("error: {e}");
            failed = true;
        }
    };
    for f in &files {
        let stem = f
            .file_stem()
            .map_or_else(|| "scenario".into(), |s| s.to_string_lossy().into_owned());
        report(
            Scenario::load(f)
                .map(|s| with_nominal(s, args))
                .and_then(|s| run_one(&s, f, &stem, args, &out, runner)),
        );
    }
    for name in &args.robots {
        if !robots.contains(&name.as_str()) {
            report(Err(Error::Scenario {
                path: PathBuf::from("command line"),
                element: "--robot".into(),
                problem: format!(
                    "no generated robot '{name}' in this simulator (known: {})",
                    robots.join(", ")
                ),
            }));
            continue;
        }
        let path = PathBuf::from(format!("<default scenario of {name}>"));
        report(
            Scenario::default_for(name)
                .map(|s| with_nominal(s, args))
                .and_then(|s| run_one(&s, &path, name, args, &out, runner)),
        );
    }
    println!("{}", output::table_header());
    for l in &lines {
        println!("{l}");
    }
    println!("results in {}", out.display());
    Ok(!failed)
}

/// Calls `$f`, [`super::run::run_scenario`] or [`super::run::run_scenario_with`], for the generated
/// robot module `$m` (a path to it) with the remaining arguments: the module's dimensions and the
/// networks sized as [`crate::controller_type!`] sizes them are its generic arguments.
#[macro_export]
macro_rules! run_robot {
    ($f:ident, $($m:ident)::+, $($arg:expr),+ $(,)?) => {
        $crate::sim::run::$f::<
            _,
            { $($m)::+::NQ },
            { $($m)::+::NV },
            { $($m)::+::NU },
            { $($m)::+::NC },
            { $($m)::+::NA },
            { $crate::nn::input_capacity($($m)::+::NA) },
            { $crate::nn::hidden_units($($m)::+::NA) },
        >($($arg),+)
    };
}

/// Runs scenario `$s` (file `$path`) on the generated robot module `$m` (an identifier naming the
/// module): its models by [`crate::sim_models`], then [`super::run::run_scenario`] with the module's
/// dimensions and the networks sized as [`crate::controller_type!`] sizes them.
#[macro_export]
macro_rules! sim_run {
    ($m:ident, $s:expr, $path:expr, $variants:expr, $progress:expr) => {
        $crate::sim_models!($m, $s, $path).and_then(|(nominal, plant)| {
            // A payload fault adds its mass to the plant's parameter of that name.
            let payload = |list: &[(&str, f64)]| {
                let mut p = *plant.params();
                for (name, mass) in list {
                    *p.get_mut(name)? += *mass;
                }
                Some($m::Model::new(p))
            };
            $crate::run_robot!(
                run_scenario_with,
                $m,
                $s,
                &nominal,
                &plant,
                &payload,
                $variants,
                $progress
            )
            .map(|mut runs| {
                // The plant's and the controller's parameters, for the identification log's side
                // files.
                let named = |p: &$m::Params<f64>| -> Vec<(String, f64)> {
                    $m::Params::<f64>::NAMES
                        .iter()
                        .filter_map(|n| p.get(n).map(|v| (n.to_string(), v)))
                        .collect()
                };
                let (truth, nominal_params) = (named(plant.params()), named(nominal.params()));
                for r in &mut runs {
                    r.plant_params = truth.clone();
                    r.nominal_params = nominal_params.clone();
                }
                runs
            })
        })
    };
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `--nominal-params` is the caller's path: a relative one is taken from the working directory,
    /// not from the scenario file's folder (where a scenario's own `nominal_params_file` is).
    #[test]
    fn a_relative_nominal_params_path_is_the_callers() {
        let s = Scenario::default_for("paper").unwrap();
        let args = Args::parse_from(["sim", "--nominal-params", "target/identify/paper.yaml"]);
        let p = with_nominal(s.clone(), &args).nominal_params_file.unwrap();
        assert!(p.is_absolute(), "{}", p.display());
        assert_eq!(
            p,
            std::env::current_dir()
                .unwrap()
                .join("target/identify/paper.yaml")
        );
        let args = Args::parse_from(["sim", "--nominal-params", "/abs/fit.yaml"]);
        assert_eq!(
            with_nominal(s, &args).nominal_params_file.unwrap(),
            PathBuf::from("/abs/fit.yaml")
        );
    }
}

//! `sim`: runs scenario files in the closed-loop simulator and writes plots, a CSV log and metrics.
//!
//! Usually started by `cargo xtask sim [scenario ...] [--controller ...]`. Each scenario is a name
//! (looked up as `<scenarios>/<name>.yaml`) or a path; results go to `<out>/<scenario>/`.

use clap::Parser;
use controller::sim::output::{self, MetricsFile};
use controller::sim::scenario::Scenario;
use controller::sim::{Error, paper_params, plot, run};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

#[derive(Parser, Debug)]
#[command(
    name = "sim",
    about = "Run the paper's scenarios in the closed-loop simulator"
)]
struct Args {
    /// Scenario names (files in --scenarios) or paths; all scenarios when none is given.
    scenarios: Vec<String>,
    /// Controller variants to run instead of each scenario's list (feedback, nn, computed_torque,
    /// computed_torque_nn); repeat or separate by commas.
    #[arg(long = "controller", value_delimiter = ',')]
    controllers: Vec<String>,
    /// Folder holding the scenario files.
    #[arg(long, default_value_os_t = workspace().join("scenarios"))]
    scenarios_dir: PathBuf,
    /// Output folder; each scenario writes into <out>/<scenario>/.
    #[arg(long, default_value_os_t = workspace().join("target").join("sim"))]
    out: PathBuf,
    /// Skip the PNG plots (metrics and CSV only).
    #[arg(long)]
    no_plots: bool,
}

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map_or_else(|| PathBuf::from("."), Path::to_path_buf)
}

fn scenario_files(args: &Args) -> Result<Vec<PathBuf>, Error> {
    if args.scenarios.is_empty() {
        let dir = &args.scenarios_dir;
        let entries = std::fs::read_dir(dir).map_err(|e| Error::Io {
            path: dir.clone(),
            reason: e.to_string(),
        })?;
        let mut files: Vec<PathBuf> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "yaml"))
            .collect();
        files.sort();
        if files.is_empty() {
            return Err(Error::Io {
                path: dir.clone(),
                reason: "holds no .yaml scenario".into(),
            });
        }
        return Ok(files);
    }
    Ok(args
        .scenarios
        .iter()
        .map(|s| {
            let p = PathBuf::from(s);
            if p.extension().is_some_and(|x| x == "yaml") || p.components().count() > 1 {
                p
            } else {
                args.scenarios_dir.join(format!("{s}.yaml"))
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

fn run_file(path: &Path, args: &Args) -> Result<Vec<String>, Error> {
    let scenario = Scenario::load(path)?;
    let stem = path
        .file_stem()
        .map_or_else(|| "scenario".into(), |s| s.to_string_lossy().into_owned());
    if scenario.robot != "paper" {
        return Err(Error::Scenario {
            path: path.to_path_buf(),
            element: "robot".into(),
            problem: format!(
                "the simulator binary is built for robot 'paper', not '{}'",
                scenario.robot
            ),
        });
    }
    let (nominal, plant) = paper_params::models(&scenario, path)?;
    let variants = (!args.controllers.is_empty()).then_some(args.controllers.as_slice());
    let bar = progress_bar(&stem);
    let start = Instant::now();
    let mut on_progress = |name: &str, f: f64| {
        bar.set_message(name.to_string());
        bar.set_position((f * 1000.0) as u64);
    };
    let runs = run::run_scenario::<_, 5, 4, 4, 1, 2>(
        &scenario,
        &nominal,
        &plant,
        variants,
        &mut on_progress,
    )?;
    let wall_ms = start.elapsed().as_secs_f64() * 1e3 / runs.len().max(1) as f64;
    bar.finish_and_clear();
    let dir = args.out.join(&stem);
    output::write(&dir.join("log.csv"), &output::csv(&runs))?;
    let file = MetricsFile {
        scenario: &stem,
        description: &scenario.description,
        duration: scenario.duration,
        plant_rate: scenario.plant_rate,
        controller_rate: scenario.controller_rate,
        runs: runs.iter().map(|r| &r.metrics).collect(),
    };
    output::write(&dir.join("metrics.json"), &output::metrics_json(&file))?;
    if !args.no_plots {
        plot::draw_all(&dir, &stem, &runs)?;
    }
    Ok(runs
        .iter()
        .map(|r| output::table_line(&stem, &r.metrics, wall_ms))
        .collect())
}

fn main() -> ExitCode {
    let args = Args::parse();
    let files = match scenario_files(&args) {
        Ok(f) => f,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::FAILURE;
        }
    };
    let mut lines = Vec::new();
    let mut failed = false;
    for f in &files {
        match run_file(f, &args) {
            Ok(l) => lines.extend(l),
            Err(e) => {
                eprintln!("error: {e}");
                failed = true;
            }
        }
    }
    println!("{}", output::table_header());
    for l in &lines {
        println!("{l}");
    }
    println!("results in {}", args.out.display());
    if failed {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    }
}

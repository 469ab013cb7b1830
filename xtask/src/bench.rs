//! `cargo xtask bench`: generation, compile and evaluation costs per robot, against a numeric baseline.
//!
//! The flow: write the bench family (differential base + 2..7-DoF arm) under `target/bench/robots/`;
//! generate every robot (the family, and every robot under `model/robots/`) in a child process
//! that reports its own times and peak memory; write all emitted modules into one harness
//! workspace under `target/bench/harness/`, compile each robot's crate in release (timed), run
//! the timing loops; print one table and the power-law fits over the family, and write them to
//! BENCHMARKS.md. `--robot <name> --json` does the same for one robot and prints one JSON object.
//! `--against pinocchio` times arm7, big13 and paper, then the same robots in Pinocchio (`pinocchio`),
//! and writes the section "Against Pinocchio" instead.

mod child;
mod family;
mod fit;
pub(crate) mod harness;
mod pinocchio;
mod report;

use anyhow::{Context, bail};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Command-line arguments of `cargo xtask bench`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Benchmark only this robot: a name under model/robots/ or a family member `family<n>`, n = 2..7.
    #[arg(long)]
    robot: Option<String>,
    /// With --robot: print one JSON object (medians in ns, generation costs) instead of the table.
    #[arg(long, requires = "robot")]
    json: bool,
    /// Samples per timed function (the median is reported).
    #[arg(long, default_value_t = 51)]
    samples: usize,
    /// Target duration of one sample, microseconds.
    #[arg(long, default_value_t = 1000)]
    sample_us: u64,
    /// Complete timing runs, interleaved over all robots; each figure is the median over them (this
    /// VM's speed drifts within seconds, and a slow phase then touches one run, not every figure).
    #[arg(long, default_value_t = 3)]
    rounds: usize,
    /// Compile the timing harness for this machine's CPU (`-C target-cpu=native`, in a target
    /// directory of its own) and write the "Benchmarks and scaling, native CPU" section instead.
    #[arg(long)]
    native: bool,
    /// Do not rewrite the "Benchmarks and scaling" section of BENCHMARKS.md.
    #[arg(long)]
    no_write: bool,
    /// Also time the same robots in another library (`pinocchio`: installed from PyPI into
    /// target/pinocchio/, its generated and generic code) and write the section "Against Pinocchio".
    #[arg(long, value_parser = ["pinocchio"], conflicts_with = "native")]
    against: Option<String>,
    /// Internal: generate this description in this process and print its costs as JSON.
    #[arg(long, hide = true)]
    child_generate: Option<PathBuf>,
    /// Internal: where the generation child writes the module source.
    #[arg(long, hide = true)]
    child_out: Option<PathBuf>,
}

/// An unoptimised xtask would measure an unoptimised generator: rebuild in release and re-execute.
fn reexec_in_release() -> anyhow::Result<()> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let target = crate::workspace::target_dir()?;
    eprintln!("bench: building xtask in release (derivation is timed optimised)");
    let status = std::process::Command::new(cargo)
        .args([
            "build",
            "--release",
            "-j2",
            "--quiet",
            "-p",
            "xtask",
            "--manifest-path",
        ])
        .arg(crate::workspace::root()?.join("Cargo.toml"))
        .env("CARGO_TARGET_DIR", &target)
        .status()
        .context("cannot run cargo to build xtask in release")?;
    if !status.success() {
        bail!("cargo build --release -p xtask failed");
    }
    let exe = target.join("release/xtask");
    let status = std::process::Command::new(&exe)
        .args(std::env::args_os().skip(1))
        .env("CARGO_TARGET_DIR", &target)
        .status()
        .with_context(|| format!("{}: cannot run", exe.display()))?;
    if !status.success() {
        std::process::exit(status.code().unwrap_or(1));
    }
    Ok(())
}

/// Every robot to measure: (name, yaml), family first by DoF, then model/robots/* sorted.
fn robots(
    root: &Path,
    bench_dir: &Path,
    only: Option<&str>,
) -> anyhow::Result<Vec<report::Target>> {
    let mut list = Vec::new();
    for n in family::DOF_RANGE {
        if only.is_none_or(|o| o == family::name(n)) {
            list.push((
                family::name(n),
                family::write(&bench_dir.join("robots"), n)?,
                Some(n),
            ));
        }
    }
    let model_robots = root.join("model/robots");
    let mut names: Vec<String> = match std::fs::read_dir(&model_robots) {
        Ok(rd) => rd
            .filter_map(Result::ok)
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .collect(),
        Err(_) => Vec::new(),
    };
    names.sort();
    for name in names {
        let yaml = model_robots.join(&name).join("robot.yaml");
        if yaml.is_file() && only.is_none_or(|o| o == name) {
            list.push((name, yaml, None));
        }
    }
    if let Some(o) = only
        && list.is_empty()
    {
        bail!(
            "{}: no robot '{o}' (expected model/robots/{o}/robot.yaml or family2..family7)",
            model_robots.display()
        );
    }
    Ok(list)
}

/// Runs `cargo xtask bench`.
pub fn run(args: Args) -> anyhow::Result<()> {
    if let Some(yaml) = &args.child_generate {
        let out = args
            .child_out
            .as_deref()
            .context("--child-generate needs --child-out")?;
        return child::run_child(yaml, out);
    }
    if cfg!(debug_assertions) && std::env::var_os("WMM_BENCH_NO_REEXEC").is_none() {
        return reexec_in_release();
    }
    let start = Instant::now();
    let root = crate::workspace::root()?;
    let bench_dir = root.join("target/bench");
    // Progress goes to stderr so that `--json` keeps stdout to the one object.
    let progress = |msg: &str| eprintln!("bench [{:>6.1} s] {msg}", start.elapsed().as_secs_f64());
    let mut list = robots(&root, &bench_dir, args.robot.as_deref())?;
    let against = args.against.is_some();
    if against && args.robot.is_none() {
        list.retain(|(name, _, _)| pinocchio::ROBOTS.contains(&name.as_str()));
    }
    // Pinocchio is installed and its program compiled first: a failure there costs no timing run.
    let pin_dir = crate::workspace::target_dir()?.join("pinocchio");
    let pin_exe = if against {
        Some(pinocchio::prepare(&pin_dir, &progress)?)
    } else {
        None
    };
    let exe = std::env::current_exe().context("cannot locate the running xtask binary")?;
    let src_dir = bench_dir.join("generated");
    std::fs::create_dir_all(&src_dir)
        .with_context(|| format!("{}: cannot create", src_dir.display()))?;
    let mut entries = Vec::new();
    let mut costs = Vec::new();
    for (name, yaml, _) in &list {
        progress(&format!("generating {name}"));
        let out = src_dir.join(format!("{name}.rs"));
        let cost = child::spawn(&exe, yaml, &out)?;
        let source = std::fs::read_to_string(&out)
            .with_context(|| format!("{}: cannot read", out.display()))?;
        entries.push(harness::Entry {
            name: cost.name.clone(),
            yaml: yaml.clone(),
            source,
        });
        costs.push(cost);
    }
    let h = harness::Harness {
        dir: bench_dir.join("harness"),
        root: root.clone(),
        target_dir: crate::workspace::target_dir()?.join(if args.native {
            "bench-native"
        } else {
            "bench-portable"
        }),
        rustflags: if args.native {
            "-C target-cpu=native".to_owned()
        } else {
            harness::PORTABLE_RUSTFLAGS.to_owned()
        },
    };
    h.write(&entries)?;
    let build_times = h.build(&entries, &progress)?;
    // With --against, Pinocchio's programs generate and compile their code now (before any timing, so
    // that no compiler runs beside it) and then time their side after each of our rounds.
    let ours: Vec<pinocchio::Ours<'_>> = entries
        .iter()
        .zip(&list)
        .map(|(e, (_, yaml, _))| pinocchio::Ours {
            name: &e.name,
            yaml,
            source: &e.source,
        })
        .collect();
    let mut session = match &pin_exe {
        Some(exe) => Some(pinocchio::Session::start(
            &pin_dir,
            exe,
            &ours,
            args.samples,
            args.sample_us,
            &progress,
        )?),
        None => None,
    };
    progress("timing");
    let (evals, runs) = h.run_rounds(
        args.rounds.max(1),
        args.samples,
        args.sample_us,
        &progress,
        &mut || match session.as_mut() {
            Some(s) => {
                progress("timing Pinocchio's side of the round");
                s.round()
            }
            None => Ok(()),
        },
    )?;
    let section = match session {
        Some(s) => {
            let how = pinocchio::Method {
                samples: args.samples,
                sample_us: args.sample_us,
                command: args_line(&args),
            };
            Some(s.finish(&ours, &runs, &how)?)
        }
        None => None,
    };
    let rows = report::rows(&list, costs, build_times, evals)?;
    // Every number of the run, machine-readable, for later comparison.
    let all: Vec<serde_json::Value> = rows.iter().map(report::json).collect();
    let results = bench_dir.join("results.json");
    std::fs::write(&results, serde_json::Value::Array(all).to_string())
        .with_context(|| format!("{}: cannot write", results.display()))?;
    if args.json {
        println!("{}", report::json(&rows[0]));
        return Ok(());
    }
    let text = report::render(
        &rows,
        &args_line(&args),
        args.samples,
        args.rounds.max(1),
        args.native,
    );
    println!("{text}");
    if let Some(section) = section {
        println!("{section}");
        if !args.no_write {
            let path = root.join("BENCHMARKS.md");
            report::write_section(&path, "## Against Pinocchio", &section)?;
            progress(&format!(
                "wrote the section Against Pinocchio of {}",
                path.display()
            ));
        }
        progress("done");
        return Ok(());
    }
    if args.robot.is_none() && !args.no_write {
        let path = root.join("BENCHMARKS.md");
        report::write_section(&path, report::heading(args.native), &text)?;
        progress(&format!("wrote {}", path.display()));
    }
    progress("done");
    Ok(())
}

/// The command line that reproduces a run, for the report.
fn args_line(args: &Args) -> String {
    let mut s = String::from("cargo xtask bench");
    if let Some(r) = &args.robot {
        s.push_str(&format!(" --robot {r}"));
    }
    if args.samples != 51 {
        s.push_str(&format!(" --samples {}", args.samples));
    }
    if args.sample_us != 1000 {
        s.push_str(&format!(" --sample-us {}", args.sample_us));
    }
    if args.native {
        s.push_str(" --native");
    }
    if let Some(a) = &args.against {
        s.push_str(&format!(" --against {a}"));
    }
    if args.rounds != 3 {
        s.push_str(&format!(" --rounds {}", args.rounds));
    }
    s
}

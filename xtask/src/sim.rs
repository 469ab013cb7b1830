//! `cargo xtask sim [scenario ...] [--robot NAME|PATH ...] [--controller ...]`: run scenarios in the
//! closed-loop simulator.
//!
//! xtask never links the generated model: it spawns
//! `cargo run --release -p controller --features sim --bin sim -- ...` from the workspace root, passing
//! the scenario folder and the output folder explicitly, so a stale or broken model cannot break the
//! other xtask commands. Scenario files write `target/sim/<scenario>/`; `--robot NAME` runs the
//! default scenario of a robot under `model/robots/` into `target/sim/<NAME>/` (a robot added there
//! but not generated yet is generated first); `--robot path/to/robot.yaml` generates a robot kept
//! outside the repository into a harness crate under `target/sim/harness/` ([`harness`]) and runs its
//! default scenario there.

mod harness;

use anyhow::{Context, bail};
use std::path::{Path, PathBuf};

/// Command-line arguments of `cargo xtask sim`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Scenario names under scenarios/ (without .yaml) or paths; every scenario when neither a
    /// scenario nor --robot is given.
    pub scenarios: Vec<String>,
    /// Run the default scenario of a robot: a name under model/robots/, or the path of a robot.yaml
    /// kept anywhere (repeat for several).
    #[arg(long = "robot", value_name = "NAME|PATH")]
    pub robots: Vec<String>,
    /// Run these controller variants instead of each scenario's list: feedback, nn, computed_torque,
    /// computed_torque_nn (repeat the flag or separate by commas).
    #[arg(long = "controller", value_delimiter = ',')]
    pub controllers: Vec<String>,
    /// Output folder (default target/sim).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Skip the PNG plots.
    #[arg(long)]
    pub no_plots: bool,
    /// A parameter file (as `cargo xtask identify --out` writes it) for the controller's nominal
    /// model in every run, in place of each scenario's `nominal_params_file`.
    #[arg(long, value_name = "FILE")]
    pub nominal_params: Option<PathBuf>,
    /// Build the simulator for this machine's CPU (`-C target-cpu=native`, in the target directory
    /// `sim-native` of its own). The outputs are the same; the runs are faster.
    #[arg(long, conflicts_with = "portable")]
    pub native: bool,
    /// Build the simulator for baseline x86-64 (SSE2) even on a CPU that has the x86-64-v3
    /// instructions (AVX2, FMA, BMI), which are used by default where present. The outputs are the
    /// same either way.
    #[arg(long)]
    pub portable: bool,
}

/// How the simulator binary is compiled: for which CPU, and so in which target directory.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Build {
    /// The caller's flags, in the project's target directory.
    Portable,
    /// `-C target-cpu=x86-64-v3` in `<target>/sim-x86-64-v3`: any CPU with AVX2, FMA and BMI2.
    V3,
    /// `-C target-cpu=native` in `<target>/sim-native`: this machine's CPU exactly.
    Native,
}

impl Build {
    /// The build `cargo xtask sim` makes: `--native` or `--portable` as asked, otherwise x86-64-v3
    /// when the running CPU has every feature of that level (detected now, on the machine that
    /// will run the binary) and the caller's RUSTFLAGS choose no CPU themselves.
    pub(crate) fn choose(args: &Args) -> Build {
        let caller = std::env::var("RUSTFLAGS").unwrap_or_default();
        Build::decide(args.native, args.portable, &caller, has_x86_64_v3())
    }

    /// [`Build::choose`] from its inputs: the two flags, the caller's RUSTFLAGS and whether the CPU
    /// has x86-64-v3.
    fn decide(native: bool, portable: bool, caller_rustflags: &str, v3: bool) -> Build {
        if native {
            Build::Native
        } else if portable || caller_rustflags.contains("target-cpu") || !v3 {
            Build::Portable
        } else {
            Build::V3
        }
    }

    /// Points the cargo invocation `cmd` at this build's target directory and flags, keeping any
    /// RUSTFLAGS of the caller; returns the target directory.
    ///
    /// Rust never contracts a multiply and an add into a fused multiply-add, and the controller's
    /// and the model's functions are plain IEEE arithmetic (libm in software), so the wider
    /// instructions change the speed but not a bit of the results. Each CPU level has a target
    /// directory of its own: a directory shared between machines (or clones) never hands one a
    /// binary built for instructions it lacks, and switching levels rebuilds nothing.
    pub(crate) fn apply(self, cmd: &mut std::process::Command) -> anyhow::Result<PathBuf> {
        let target = crate::workspace::target_dir()?;
        let target = match self {
            Build::Portable => target,
            Build::V3 => target.join(V3_TARGET),
            Build::Native => target.join(NATIVE_TARGET),
        };
        // Set even for the portable build: the external-robot harness is a workspace of its own,
        // whose default target directory would be inside it.
        cmd.env("CARGO_TARGET_DIR", &target);
        let cpu = match self {
            Build::Portable => return Ok(target),
            Build::V3 => "x86-64-v3",
            Build::Native => "native",
        };
        let caller = std::env::var("RUSTFLAGS").ok();
        cmd.env("RUSTFLAGS", cpu_rustflags(caller.as_deref(), cpu));
        Ok(target)
    }
}

/// Whether the running CPU has every feature of x86-64-v3 (always false off x86-64).
fn has_x86_64_v3() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::is_x86_feature_detected!("avx")
            && std::is_x86_feature_detected!("avx2")
            && std::is_x86_feature_detected!("bmi1")
            && std::is_x86_feature_detected!("bmi2")
            && std::is_x86_feature_detected!("f16c")
            && std::is_x86_feature_detected!("fma")
            && std::is_x86_feature_detected!("lzcnt")
            && std::is_x86_feature_detected!("movbe")
            && std::is_x86_feature_detected!("xsave")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// The target directories, under the project's, of the x86-64-v3 and `--native` builds: their
/// artifacts differ from the portable build's, which would otherwise be rebuilt after every switch.
const V3_TARGET: &str = "sim-x86-64-v3";
const NATIVE_TARGET: &str = "sim-native";

/// The caller's RUSTFLAGS (if any) followed by `-C target-cpu=<cpu>`.
fn cpu_rustflags(caller: Option<&str>, cpu: &str) -> String {
    match caller.map(str::trim).filter(|f| !f.is_empty()) {
        Some(f) => format!("{f} -C target-cpu={cpu}"),
        None => format!("-C target-cpu={cpu}"),
    }
}

/// Whether a `--robot` value names a description file rather than a robot under model/robots/.
fn is_path(robot: &str) -> bool {
    let p = Path::new(robot);
    p.extension().is_some_and(|x| x == "yaml") || p.components().count() > 1
}

/// The simulator options every run gets: controllers, plots, output folder.
fn common_args(args: &Args, out: &Path) -> anyhow::Result<Vec<std::ffi::OsString>> {
    let mut v: Vec<std::ffi::OsString> = Vec::new();
    if let Some(p) = &args.nominal_params {
        // The simulator runs from the workspace root: the caller's relative path is resolved here.
        let abs = std::fs::canonicalize(p)
            .with_context(|| format!("--nominal-params {}: cannot read", p.display()))?;
        v.push("--nominal-params".into());
        v.push(abs.into());
    }
    for c in &args.controllers {
        v.push("--controller".into());
        v.push(c.into());
    }
    v.push("--out".into());
    v.push(out.into());
    if args.no_plots {
        v.push("--no-plots".into());
    }
    Ok(v)
}

/// Runs `cargo xtask sim`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let root = crate::workspace::root()?;
    let out = match &args.out {
        Some(o) if o.is_absolute() => o.clone(),
        Some(o) => std::env::current_dir()?.join(o),
        None => root.join("target").join("sim"),
    };
    let (paths, names): (Vec<&String>, Vec<&String>) = args.robots.iter().partition(|r| is_path(r));
    let build = Build::choose(&args);
    let mut missing = false;
    for n in &names {
        if !root
            .join("model/robots")
            .join(n)
            .join("robot.yaml")
            .is_file()
        {
            let known = crate::codegen::discover(&root.join("model/robots"))?
                .into_iter()
                .map(|(n, _)| n)
                .collect::<Vec<_>>()
                .join(", ");
            bail!("--robot {n}: no model/robots/{n}/robot.yaml (known: {known}; or give a path)");
        }
        missing |= !root.join("model/src").join(format!("{n}.rs")).is_file();
    }
    if missing {
        // A robot added as two files under model/robots/: generate the model crate so that the
        // simulator binary compiles it in.
        crate::codegen::run(crate::codegen::Args {
            check: false,
            robot: None,
            out: None,
        })?;
    }
    if !args.scenarios.is_empty() || !names.is_empty() || paths.is_empty() {
        let mut cmd = crate::workspace::simulator_bin(&root, "sim", false);
        build.apply(&mut cmd)?;
        for s in &args.scenarios {
            // Paths given relative to the caller's directory stay valid from the workspace root.
            let p = Path::new(s);
            if p.exists() {
                let abs = std::fs::canonicalize(p)
                    .with_context(|| format!("{s}: cannot resolve scenario path"))?;
                cmd.arg(abs);
            } else {
                cmd.arg(s);
            }
        }
        for n in &names {
            cmd.arg("--robot").arg(n);
        }
        cmd.arg("--scenarios-dir").arg(root.join("scenarios"));
        cmd.args(common_args(&args, &out)?);
        let status = cmd
            .status()
            .context("cannot start cargo run for the simulator")?;
        if !status.success() {
            bail!("simulator failed ({status})");
        }
    }
    for p in paths {
        let yaml = std::fs::canonicalize(p).with_context(|| format!("--robot {p}: cannot read"))?;
        harness::run(&root, &yaml, &common_args(&args, &out)?, build)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::{Build, cpu_rustflags};

    #[test]
    fn the_v3_build_is_the_default_only_where_nothing_else_is_asked() {
        assert_eq!(Build::decide(false, false, "", true), Build::V3);
        assert_eq!(Build::decide(false, false, "", false), Build::Portable);
        assert_eq!(Build::decide(false, true, "", true), Build::Portable);
        // A CPU the caller chose is kept.
        assert_eq!(
            Build::decide(false, false, "-C target-cpu=znver2", true),
            Build::Portable
        );
        assert_eq!(Build::decide(true, false, "", false), Build::Native);
    }

    #[test]
    fn cpu_builds_keep_the_callers_rustflags() {
        assert_eq!(cpu_rustflags(None, "native"), "-C target-cpu=native");
        assert_eq!(
            cpu_rustflags(Some("  "), "x86-64-v3"),
            "-C target-cpu=x86-64-v3"
        );
        assert_eq!(
            cpu_rustflags(Some("-C debuginfo=0"), "native"),
            "-C debuginfo=0 -C target-cpu=native"
        );
    }
}

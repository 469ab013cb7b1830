//! `cargo xtask pil [scenario | --robot NAME] [--controller nn] [--duration S] [--inject panic|fault]`:
//! processor-in-the-loop, the firmware under QEMU against the plant simulator.
//!
//! Three steps, each a child process (xtask links neither the model nor the controller):
//! 1. `pil settings` (the controller crate's `pil` binary) writes the scenario's f32 controller
//!    configuration and nominal parameters as Rust source into `target/pil/<scenario>/settings.rs`;
//! 2. `firmware/build.sh` builds the firmware with them for thumbv7em-none-eabihf (rustup's target,
//!    or Debian's toolchain with `-Z build-std=core`: see firmware/toolchain.sh);
//! 3. `pil run` starts `qemu-system-arm -M mps2-an386` on the ELF, exchanges one sensor frame and
//!    one command frame per control period over two named pipes, compares every command with the
//!    host f32 controller's, writes `target/pil/<scenario>/metrics.json` and prints a table.

use anyhow::{Context, bail};
use std::path::{Path, PathBuf};
use std::process::Command;

/// Command-line arguments of `cargo xtask pil`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Scenario name under scenarios/ (without .yaml) or a path (default fig9_experiment, unless
    /// --robot is given).
    pub scenario: Option<String>,
    /// Run the default scenario of this generated robot instead (paper, arm7, big13: the robots the
    /// firmware has a feature for).
    #[arg(long, conflicts_with = "scenario")]
    pub robot: Option<String>,
    /// Controller variant the firmware runs: feedback, nn, computed_torque, computed_torque_nn.
    #[arg(long, default_value = "nn")]
    pub controller: String,
    /// Simulated seconds (default: the scenario's duration).
    #[arg(long)]
    pub duration: Option<f64>,
    /// Make the firmware panic (`panic`) or raise a HardFault (`fault`) at --inject-step: the run
    /// must then end with an error and the last command frame in the safe state.
    #[arg(long, value_parser = ["panic", "fault"])]
    pub inject: Option<String>,
    /// Control step at which --inject strikes.
    #[arg(long, default_value_t = 100)]
    pub inject_step: u64,
    /// Output folder (default `target/pil/<scenario>`).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

fn scenario_path(root: &Path, s: &str) -> anyhow::Result<PathBuf> {
    let p = Path::new(s);
    let file = if p.exists() {
        p.to_path_buf()
    } else {
        root.join("scenarios").join(format!("{s}.yaml"))
    };
    std::fs::canonicalize(&file).with_context(|| format!("{}: no such scenario", file.display()))
}

/// Runs `cargo xtask pil`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let root = crate::workspace::root()?;
    // The scenario as the pil binary takes it: a file, or --robot NAME for a default scenario.
    let (which, name): (Vec<std::ffi::OsString>, String) = match &args.robot {
        Some(r) => (vec!["--robot".into(), r.into()], r.clone()),
        None => {
            let file = scenario_path(&root, args.scenario.as_deref().unwrap_or("fig9_experiment"))?;
            let name = file
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| "scenario".into());
            (vec![file.into_os_string()], name)
        }
    };
    let out = match &args.out {
        Some(o) if o.is_absolute() => o.clone(),
        Some(o) => std::env::current_dir()?.join(o),
        None => root.join("target").join("pil").join(&name),
    };
    std::fs::create_dir_all(&out).with_context(|| format!("{}: cannot create", out.display()))?;
    let settings = out.join("settings.rs");
    let st = crate::workspace::simulator_bin(&root, "pil", true)
        .arg("settings")
        .args(&which)
        .args(["--controller", &args.controller])
        .arg("--out")
        .arg(&settings)
        .stderr(std::process::Stdio::inherit())
        .output()
        .context("cannot run cargo")?;
    if !st.status.success() {
        bail!("{name}: cannot write the firmware settings");
    }
    // `pil settings` prints the scenario's robot: the firmware feature to build.
    let robot = String::from_utf8_lossy(&st.stdout).trim().to_string();
    // The firmware reads its settings from one fixed file, rewritten only when they change: its
    // build script reruns on the file's date and on the variable's value, so runs with the same
    // settings into other folders reuse the built firmware.
    let text = std::fs::read_to_string(&settings)
        .with_context(|| format!("{}: cannot read", settings.display()))?;
    let fixed = root.join("target/firmware/settings.rs");
    if std::fs::read_to_string(&fixed).ok().as_deref() != Some(text.as_str()) {
        std::fs::create_dir_all(root.join("target/firmware"))?;
        let tmp = fixed.with_extension("rs.tmp");
        std::fs::write(&tmp, &text).with_context(|| format!("{}: cannot write", tmp.display()))?;
        std::fs::rename(&tmp, &fixed)
            .with_context(|| format!("{}: cannot write", fixed.display()))?;
    }
    let build = Command::new("bash")
        .arg(root.join("firmware/build.sh"))
        .env("WMM_FIRMWARE_CONFIG", &fixed)
        .env("WMM_FIRMWARE_ROBOT", &robot)
        .env("CARGO_TARGET_DIR", root.join("target"))
        .output()
        .context("cannot run firmware/build.sh")?;
    eprint!("{}", String::from_utf8_lossy(&build.stderr));
    if !build.status.success() {
        bail!("firmware/build.sh failed");
    }
    let stdout = String::from_utf8_lossy(&build.stdout);
    let Some(elf) = stdout.lines().last().map(PathBuf::from) else {
        bail!("firmware/build.sh printed no ELF path");
    };
    let mut cmd = crate::workspace::simulator_bin(&root, "pil", true);
    cmd.arg("run")
        .args(&which)
        .args(["--controller", &args.controller])
        .arg("--elf")
        .arg(&elf)
        .arg("--out")
        .arg(&out);
    if let Some(d) = args.duration {
        cmd.arg("--duration").arg(d.to_string());
    }
    if let Some(i) = &args.inject {
        cmd.args(["--inject", i]);
        cmd.arg("--inject-step").arg(args.inject_step.to_string());
    }
    let st = cmd.status().context("cannot run cargo")?;
    if !st.success() {
        bail!(
            "processor-in-the-loop run of {name} failed (QEMU's output: {})",
            out.join("qemu.log").display()
        );
    }
    println!("wrote {}", out.join("metrics.json").display());
    Ok(())
}

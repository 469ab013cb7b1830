//! `pil`: processor-in-the-loop runs of the firmware under QEMU against the plant simulator.
//!
//! Usually started by `cargo xtask pil [scenario]`, in two calls: `pil settings` writes the f32
//! configuration of a scenario as Rust source for the firmware's build, `pil run` starts the built
//! firmware in `qemu-system-arm`, closes the loop with the simulated robot every control period,
//! runs the host f32 controller on the same inputs and alone, and writes `metrics.json`.

mod elf;
mod qemu;

use clap::{Parser, Subcommand};
use controller::config::Config;
use controller::sim::Error;
use controller::sim::pil::{Comparison, Stepper, config_f32, firmware_settings, run};
use controller::sim::run::config;
use controller::sim::scenario::{Scenario, parse_mode};
use model::Dynamics;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Parser, Debug)]
#[command(
    name = "pil",
    about = "Processor-in-the-loop runs of the firmware under QEMU"
)]
struct Cli {
    #[command(subcommand)]
    command: Cmd,
}

/// Which scenario: a file, or a robot's default scenario.
#[derive(clap::Args, Debug, Clone)]
struct Which {
    /// The scenario file.
    scenario: Option<PathBuf>,
    /// The default scenario of this generated robot (instead of a file).
    #[arg(long)]
    robot: Option<String>,
    /// Controller variant.
    #[arg(long, default_value = "nn")]
    controller: String,
}

#[derive(Subcommand, Debug)]
enum Cmd {
    /// Write the firmware's settings (f32 configuration and parameters) for a scenario and print
    /// the scenario's robot.
    Settings {
        #[command(flatten)]
        which: Which,
        /// The Rust file to write.
        #[arg(long)]
        out: PathBuf,
    },
    /// Run the firmware against the simulator.
    Run {
        #[command(flatten)]
        which: Which,
        /// The firmware ELF (built with the settings of the same scenario and variant).
        #[arg(long)]
        elf: PathBuf,
        /// Output folder (metrics.json, qemu.log, the pipes).
        #[arg(long)]
        out: PathBuf,
        /// Simulated seconds (default: the scenario's duration).
        #[arg(long)]
        duration: Option<f64>,
        /// Make the firmware panic (`panic`) or fault (`fault`) at step --inject-step.
        #[arg(long)]
        inject: Option<String>,
        /// Step of the injected failure.
        #[arg(long, default_value_t = 100)]
        inject_step: u64,
    },
}

/// The options of `pil run` besides the scenario.
struct RunOpts {
    elf: PathBuf,
    out: PathBuf,
    duration: Option<f64>,
    inject: Option<(qemu::Inject, u64)>,
}

fn io(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::Io {
        path: path.into(),
        reason: e.to_string(),
    }
}

/// Three significant digits: the same value when both round to the same 3-digit mantissa.
fn same_3_digits(a: f64, b: f64) -> bool {
    format!("{a:.2e}") == format!("{b:.2e}")
}

/// The scenario and the name it is reported under.
fn scenario(w: &Which) -> Result<(Scenario, PathBuf), Error> {
    match (&w.scenario, &w.robot) {
        (Some(p), None) => Ok((Scenario::load(p)?, p.clone())),
        (None, Some(r)) => Ok((
            Scenario::default_for(r)?,
            PathBuf::from(format!("<default scenario of {r}>")),
        )),
        _ => Err(Error::Scenario {
            path: "command line".into(),
            element: "scenario".into(),
            problem: "give a scenario file or --robot NAME (not both)".into(),
        }),
    }
}

fn main() -> ExitCode {
    let cmd = Cli::parse().command;
    let which = match &cmd {
        Cmd::Settings { which, .. } | Cmd::Run { which, .. } => which.clone(),
    };
    let r = scenario(&which).and_then(|(s, path)| {
        let mode = parse_mode(&which.controller).ok_or_else(|| Error::Scenario {
            path: "command line".into(),
            element: "--controller".into(),
            problem: format!(
                "unknown controller '{}' (feedback, nn, computed_torque, computed_torque_nn)",
                which.controller
            ),
        })?;
        model::dispatch!(s.robot.as_str(), m => {
            let (nominal, plant) = controller::sim_models!(m, &s, &path)?;
            let cfg = config::<_, { m::NQ }, { m::NV }, { m::NU }, { m::NC }, { m::NA }>(
                &s, mode, &nominal,
            )?;
            let p32 = nominal.params().cast::<f32>();
            match &cmd {
                Cmd::Settings { out, .. } => {
                    let values: Vec<(&str, f32)> = m::Params::<f32>::NAMES
                        .iter()
                        .map(|n| (*n, p32.get(n).unwrap_or(f32::NAN)))
                        .collect();
                    let text =
                        firmware_settings(&path.display().to_string(), &config_f32(&cfg), &values)?;
                    // Written only when it changed: the firmware's build script reruns on its date.
                    if std::fs::read_to_string(out).ok().as_deref() != Some(text.as_str()) {
                        controller::sim::output::write(out, &text)?;
                    }
                    println!("{}", s.robot);
                    Ok(())
                }
                Cmd::Run { elf, out, duration, inject, inject_step, .. } => {
                    let inject = match inject.as_deref() {
                        None => None,
                        Some("panic") => Some((qemu::Inject::Panic, *inject_step)),
                        Some("fault") => Some((qemu::Inject::Fault, *inject_step)),
                        Some(x) => {
                            return Err(Error::Scenario {
                                path: "command line".into(),
                                element: "--inject".into(),
                                problem: format!("unknown failure '{x}' (panic, fault)"),
                            });
                        }
                    };
                    let opts = RunOpts { elf: elf.clone(), out: out.clone(), duration: *duration, inject };
                    pil::<
                        _,
                        _,
                        { m::NQ },
                        { m::NV },
                        { m::NU },
                        { m::NC },
                        { m::NA },
                        { controller::nn::input_capacity(m::NA) },
                        { controller::nn::hidden_units(m::NA) },
                    >(
                        &s, &path, &which.controller, &opts, &plant, || m::Model::new(p32), &cfg,
                    )
                }
            }
        }, _ => Err(Error::Scenario {
            path: path.clone(),
            element: "robot".into(),
            problem: format!(
                "no generated robot '{}' (known: {})",
                s.robot,
                model::ROBOTS.join(", ")
            ),
        }))
    });
    match r {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

/// One PIL run of scenario `s` with the controller configuration `cfg`, then the host f32 run.
#[allow(clippy::too_many_arguments)]
fn pil<
    D,
    D32,
    const NQ: usize,
    const NV: usize,
    const NU: usize,
    const NC: usize,
    const NA: usize,
    const NI: usize,
    const NH: usize,
>(
    s: &Scenario,
    path: &Path,
    controller: &str,
    opts: &RunOpts,
    plant: &D,
    nominal32: impl Fn() -> D32,
    cfg: &Config<f64, NA>,
) -> Result<(), Error>
where
    D: Dynamics<f64, NQ, NV, NU, NC> + Clone,
    D32: Dynamics<f32, NQ, NV, NU, NC>,
{
    let (elf, out) = (opts.elf.as_path(), opts.out.as_path());
    let bytes = std::fs::read(elf).map_err(|e| io(elf, e))?;
    let (text, data, bss) = elf::sizes(&bytes).map_err(|e| io(elf, e))?;
    std::fs::create_dir_all(out).map_err(|e| io(out, e))?;
    let steps = (opts.duration.unwrap_or(s.duration) * s.controller_rate).round() as u64;
    let c32 = config_f32(cfg);
    let label = controller;
    let t0 = std::time::Instant::now();
    let mut fw = qemu::Firmware::<NA>::start(elf, out, opts.inject)?;
    let (pil_m, cmp) = run::<D, D32, NQ, NV, NU, NC, NA, NI, NH>(
        s,
        label,
        &c32,
        nominal32(),
        plant,
        steps,
        Some(&mut fw as &mut dyn Stepper<NA>),
    )?;
    let ticks = std::mem::take(&mut fw.ticks);
    let log = fw.log();
    let (stack, cal_ticks, startup_stack) = fw.stop()?;
    let wall = t0.elapsed().as_secs_f64();
    let (host_m, _) =
        run::<D, D32, NQ, NV, NU, NC, NA, NI, NH>(s, label, &c32, nominal32(), plant, steps, None)?;
    let per_tick = f64::from(controller::hardware::wire::CALIBRATION_INSTRUCTIONS)
        / f64::from(cal_ticks.max(1));
    let mean_ticks = ticks.iter().map(|t| f64::from(*t)).sum::<f64>() / ticks.len().max(1) as f64;
    let max_ticks = ticks.iter().copied().max().unwrap_or(0);
    let pairs = [
        (
            "rms_position_second_half",
            pil_m.rms_position_second_half,
            host_m.rms_position_second_half,
        ),
        (
            "rms_heading_second_half",
            pil_m.rms_heading_second_half,
            host_m.rms_heading_second_half,
        ),
        (
            "rms_arm_second_half",
            pil_m.rms_arm_second_half,
            host_m.rms_arm_second_half,
        ),
        ("rms_position", pil_m.rms_position, host_m.rms_position),
        ("rms_arm", pil_m.rms_arm, host_m.rms_arm),
    ];
    let metrics_match = pairs.iter().all(|(_, a, b)| same_3_digits(*a, *b));
    let mut json = serde_json::to_value(&pil_m).map_err(|e| io(out, e))?;
    let extra = serde_json::json!({
        "scenario": path.display().to_string(),
        "robot": s.robot,
        "simulated_seconds": steps as f64 / s.controller_rate,
        "max_command_difference": cmp.max_command_difference,
        "max_abs_command_difference": cmp.max_abs_command_difference,
        "steps_with_commands_not_bit_identical": cmp.steps_differing,
        "fault_code_mismatches": cmp.fault_code_mismatches,
        "text_bytes": text,
        "data_bytes": data,
        "bss_bytes": bss,
        "stack_bytes": stack,
        "startup_stack_bytes": startup_stack,
        "flash_bytes": text + data,
        "ram_bytes": data + bss + u64::from(stack.max(startup_stack)),
        "instructions_per_step": mean_ticks * per_tick,
        "max_instructions_per_step": f64::from(max_ticks) * per_tick,
        "instructions_per_timer_tick": per_tick,
        "metrics_match_host_f32_3_digits": metrics_match,
        "host_f32": serde_json::to_value(&host_m).map_err(|e| io(out, e))?,
        "wall_seconds": wall,
    });
    if let (Some(o), Some(e)) = (json.as_object_mut(), extra.as_object()) {
        for (k, v) in e {
            o.insert(k.clone(), v.clone());
        }
    }
    let text_json = serde_json::to_string_pretty(&json).map_err(|e| io(out, e))? + "\n";
    controller::sim::output::write(&out.join("metrics.json"), &text_json)?;
    print_table(
        &pil_m,
        &host_m,
        &cmp,
        steps,
        (text, data, bss, stack, startup_stack),
        mean_ticks * per_tick,
        f64::from(max_ticks) * per_tick,
        wall,
    );
    for line in log.lines().filter(|l| l.starts_with("wmm-firmware")) {
        println!("{line}");
    }
    let faults = pil_m.fault_steps;
    if faults > 0 || cmp.fault_code_mismatches > 0 {
        return Err(Error::Firmware {
            step: steps,
            problem: format!(
                "{faults} fault steps in the PIL run ({} fault codes differ from the host's)",
                cmp.fault_code_mismatches
            ),
        });
    }
    if cmp.max_command_difference > 1e-5 || !metrics_match {
        return Err(Error::Firmware {
            step: steps,
            problem: format!(
                "the firmware's commands differ from the host f32 controller's by {:.3e} of their limits, metrics equal to 3 digits: {metrics_match}",
                cmp.max_command_difference
            ),
        });
    }
    Ok(())
}

#[allow(clippy::too_many_arguments)]
fn print_table(
    pil: &controller::sim::metrics::Metrics,
    host: &controller::sim::metrics::Metrics,
    cmp: &Comparison,
    steps: u64,
    mem: (u64, u64, u64, u32, u32),
    ips: f64,
    ips_max: f64,
    wall: f64,
) {
    println!("{:<34} {:>14} {:>14}", "", "firmware (PIL)", "host f32");
    for (k, a, b) in [
        (
            "rms position 2nd half (m)",
            pil.rms_position_second_half,
            host.rms_position_second_half,
        ),
        (
            "rms heading 2nd half (rad)",
            pil.rms_heading_second_half,
            host.rms_heading_second_half,
        ),
        (
            "rms arm 2nd half (rad)",
            pil.rms_arm_second_half,
            host.rms_arm_second_half,
        ),
        (
            "max position error (m)",
            pil.max_position_error,
            host.max_position_error,
        ),
        (
            "peak wheel torque (N m)",
            pil.peak_wheel_torque,
            host.peak_wheel_torque,
        ),
    ] {
        println!("{k:<34} {a:>14.4e} {b:>14.4e}");
    }
    println!(
        "{:<34} {:>14} {:>14}",
        "fault steps", pil.fault_steps, host.fault_steps
    );
    println!(
        "steps {steps}; commands differ by at most {:.3e} of their limits ({:.3e} absolute), {} steps not bit-identical",
        cmp.max_command_difference, cmp.max_abs_command_difference, cmp.steps_differing
    );
    let (text, data, bss, stack, startup) = mem;
    let peak = u64::from(stack.max(startup));
    println!(
        "flash {} B (text {text} + data {data}); RAM {} B (data {data} + bss {bss} + stack {peak}: control loop {stack}, start-up {startup})",
        text + data,
        data + bss + peak
    );
    println!("instructions per step: mean {ips:.0}, max {ips_max:.0}; wall {wall:.1} s");
}

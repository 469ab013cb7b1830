//! Processor-in-the-loop on the host side: the plant and sensors of a scenario closed around an
//! external f32 controller (the firmware under QEMU), with the host build of the same f32 controller
//! run on the same inputs every step as the reference.
//!
//! [`config_f32`] casts a scenario's configuration to f32 and [`firmware_settings`] writes it (and the
//! nominal parameters) as Rust source for the firmware's build, so that both sides run bit-identical
//! configurations. [`run`] closes the loop: per control period the sensors are read from the
//! simulated hardware, rounded to f32, handed to a [`Stepper`] (the firmware link, or nothing for the
//! host-only run) and to the host f32 controller, and the commands applied to the plant are the
//! stepper's. Metrics are the simulator's, measured on the true plant state.

use super::error::Error;
use super::hardware::SimHardware;
use super::metrics::{Accumulator, Metrics, wrap_angle};
use super::run::{controller_error, motor, plant, sensor_config};
use super::scenario::Scenario;
use crate::config::{
    Config, EstimatorConfig, FaultConfig, Gains, Limits, MonitorBounds, ReferenceConfig, Sinusoid,
};
use crate::hardware::{Commands, Hardware, MotorModel, Sensors};
use crate::nn::NnConfig;
use crate::{Controller, FaultCode};
use model::Dynamics;

/// f64 to f32, rounding to nearest (the cast every f32 value of a PIL run goes through).
fn f(x: f64) -> f32 {
    x as f32
}

fn sinusoid(s: &Sinusoid<f64>) -> Sinusoid<f32> {
    Sinusoid {
        bias: f(s.bias),
        amp: f(s.amp),
        freq: f(s.freq),
        phase: f(s.phase),
    }
}

fn nn(n: &NnConfig<f64>) -> NnConfig<f32> {
    NnConfig {
        inputs: n.inputs.map(|i| i.map(|(s, k)| (s, f(k)))),
        hidden: n.hidden,
        seed: n.seed,
        v_scale: f(n.v_scale),
        learning_rate: f(n.learning_rate),
        w_max: f(n.w_max),
    }
}

/// The configuration in f32: every real field rounded to nearest, everything else copied.
pub fn config_f32<const NA: usize>(c: &Config<f64, NA>) -> Config<f32, NA> {
    let (g, r, l, e, k, m) = (
        &c.gains,
        &c.reference,
        &c.limits,
        &c.estimator,
        &c.faults,
        &c.monitor,
    );
    Config {
        period: f(c.period),
        mode: c.mode,
        gains: Gains {
            k1: f(g.k1),
            k2: f(g.k2),
            k3: f(g.k3),
            k4: g.k4.map(f),
            k5: g.k5.map(f),
            k6: f(g.k6),
            lambda: g.lambda.map(f),
        },
        reference: ReferenceConfig {
            start: r.start.map(f),
            v: sinusoid(&r.v),
            omega: sinusoid(&r.omega),
            arm: r.arm.map(|a| sinusoid(&a)),
        },
        nn_vehicle: nn(&c.nn_vehicle),
        nn_arm: nn(&c.nn_arm),
        saturation: c.saturation,
        wheel_saturation: c.wheel_saturation,
        motor: MotorModel {
            rated_torque: f(c.motor.rated_torque),
            rated_speed: f(c.motor.rated_speed),
            supply_voltage: f(c.motor.supply_voltage),
            no_load_speed: f(c.motor.no_load_speed),
            gear_ratio: f(c.motor.gear_ratio),
        },
        limits: Limits {
            wheel_torque: f(l.wheel_torque),
            arm_effort: l.arm_effort.map(f),
            duty: f(l.duty),
            v_command: f(l.v_command),
            omega_command: f(l.omega_command),
            arm_position: l.arm_position.map(|(a, b)| (f(a), f(b))),
            arm_speed: f(l.arm_speed),
            arm_velocity: l.arm_velocity.map(f),
            traction_acceleration: f(l.traction_acceleration),
        },
        estimator: EstimatorConfig {
            counts_per_turn: f(e.counts_per_turn),
            velocity_filter: f(e.velocity_filter),
            derivative_filter: f(e.derivative_filter),
            initial_pose: e.initial_pose.map(f),
            pose_fix_gain: f(e.pose_fix_gain),
            pose_fix_heading_gain: f(e.pose_fix_heading_gain),
            pose_fix_gate: f(e.pose_fix_gate),
            pose_fix_heading_gate: f(e.pose_fix_heading_gate),
            pose_fix_confirm: e.pose_fix_confirm,
            pose_fix_max_latency: f(e.pose_fix_max_latency),
        },
        faults: FaultConfig {
            overrun: f(k.overrun),
            jump: f(k.jump),
            early: f(k.early),
            encoder_margin: f(k.encoder_margin),
            arm_margin: f(k.arm_margin),
            recovery_samples: k.recovery_samples,
            safe_arm: k.safe_arm,
            stale_fraction: f(k.stale_fraction),
            resume_time: f(k.resume_time),
            hold_time: f(k.hold_time),
            arm_stale_speed: f(k.arm_stale_speed),
            arm_recover_band: f(k.arm_recover_band),
            arm_residual_effort: f(k.arm_residual_effort),
            arm_resolution: f(k.arm_resolution),
        },
        monitor: MonitorBounds {
            w_ideal: f(m.w_ideal),
            eps: f(m.eps),
            tau_d: f(m.tau_d),
            enabled: m.enabled,
        },
        gravity_feedforward: c.gravity_feedforward,
    }
}

/// Rust source of `config()` and `params()` for the firmware's build script. The configuration is
/// its derived `Debug` text, a valid struct expression once the enum variants are imported; the
/// parameters are set by name (`Params::get_mut`) on the description's defaults, which works for
/// every generated robot, numeric models without parameters included. An f32 printed by `Debug`
/// (shortest round-trip form) parses back to the same bits. An infinite configuration value (a limit
/// that is not there, such as `limits.arm_velocity` without a URDF velocity) is written as
/// `f32::INFINITY`; a NaN, or a non-finite parameter, fails.
pub fn firmware_settings<const NA: usize>(
    source: &str,
    config: &Config<f32, NA>,
    params: &[(&str, f32)],
) -> Result<String, Error> {
    let c = infinities_as_constants(&format!("{config:?}"));
    let bad = |what: &str| Error::Scenario {
        path: source.into(),
        element: what.into(),
        problem: "a value is not finite, the firmware cannot be configured with it".into(),
    };
    if c.contains("NaN") {
        return Err(bad("controller configuration"));
    }
    let mut values = String::new();
    for (name, v) in params {
        if !v.is_finite() {
            return Err(bad(&format!("params.{name}")));
        }
        values.push_str(&format!("        (\"{name}\", {v:?}),\n"));
    }
    let n = params.len();
    Ok(format!(
        "// Generated by `cargo xtask pil` from {source}: the f32 controller configuration and\n\
         // nominal parameters of the firmware. Do not edit.\n\
         #[allow(unused_imports)]\n\
         use controller::config::{{Config, EstimatorConfig, FaultConfig, Gains, Limits, MonitorBounds,\n\
         ReferenceConfig, Sinusoid, Mode::*, SafeArm::*, SaturationPolicy::*, WheelSaturation::*}};\n\
         #[allow(unused_imports)]\n\
         use controller::nn::{{NnConfig, Signal::*}};\n\
         #[allow(unused_imports)]\n\
         use controller::hardware::MotorModel;\n\n\
         /// The controller configuration.\n\
         #[rustfmt::skip]\n\
         pub fn config() -> Config<f32, NA> {{\n    {c}\n}}\n\n\
         /// The nominal model parameters.\n\
         #[rustfmt::skip]\n\
         pub fn params() -> Params<f32> {{\n\
         \x20   #[allow(unused_mut)]\n\
         \x20   let mut p = Params::<f64>::default().cast::<f32>();\n\
         \x20   let values: [(&str, f32); {n}] = [\n{values}    ];\n\
         \x20   for (name, v) in values {{\n\
         \x20       if let Some(x) = p.get_mut(name) {{\n\
         \x20           *x = v;\n\
         \x20       }}\n\
         \x20   }}\n\
         \x20   p\n\
         }}\n"
    ))
}

/// `Debug` text with every `inf` value (a whole token: not part of a name) written as the constant
/// `f32::INFINITY`, which has a source form; `-inf` becomes `-f32::INFINITY`.
fn infinities_as_constants(text: &str) -> String {
    let word = |c: Option<char>| c.is_some_and(|c| c.is_alphanumeric() || c == '_');
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(at) = rest.find("inf") {
        let before = rest[..at]
            .chars()
            .next_back()
            .or_else(|| out.chars().next_back());
        let after = rest[at + 3..].chars().next();
        out.push_str(&rest[..at]);
        out.push_str(if word(before) || word(after) {
            "inf"
        } else {
            "f32::INFINITY"
        });
        rest = &rest[at + 3..];
    }
    out.push_str(rest);
    out
}

/// One controller step computed outside the host: sensors in, commands and fault code out.
pub trait Stepper<const NA: usize> {
    /// Runs step `k` on `sensors`.
    fn step(
        &mut self,
        k: u64,
        sensors: &Sensors<f32, NA>,
    ) -> Result<(Commands<f32, NA>, u32), Error>;
}

/// What a closed-loop f32 run measured besides the simulator's metrics.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Comparison {
    /// Largest |c_stepper - c_host| / limit over every step and command (limit: the duty limit for
    /// the wheels, the effort limit for each arm joint).
    pub max_command_difference: f64,
    /// Largest |c_stepper - c_host| in the commands' own units.
    pub max_abs_command_difference: f64,
    /// Steps whose commands were not bit-identical.
    pub steps_differing: u64,
    /// Steps whose fault codes differed.
    pub fault_code_mismatches: u64,
}

/// Closes the loop of scenario `s` for `steps` control periods around the f32 controller on
/// `nominal` with configuration `cfg` and networks sized NI, NH (the firmware's). With a stepper, the stepper's commands drive the plant and the
/// host controller runs alongside on the same sensors; without one, the host controller drives it.
#[allow(clippy::too_many_arguments)]
pub fn run<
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
    label: &str,
    cfg: &Config<f32, NA>,
    nominal: D32,
    plant_model: &D,
    steps: u64,
    mut stepper: Option<&mut dyn Stepper<NA>>,
) -> Result<(Metrics, Comparison), Error>
where
    D: Dynamics<f64, NQ, NV, NU, NC> + Clone,
    D32: Dynamics<f32, NQ, NV, NU, NC>,
{
    let mut ctrl = Controller::<f32, D32, NQ, NV, NU, NC, NA, NI, NH>::new(nominal, *cfg)
        .map_err(controller_error)?;
    let sensors = sensor_config(s);
    let arm_centre: Vec<f64> = cfg
        .reference
        .arm
        .iter()
        .map(|a| f64::from(a.bias))
        .collect();
    let mut hw: SimHardware<D, NQ, NV, NU, NC, NA> = SimHardware::new(
        plant(s, plant_model.clone(), &arm_centre)?,
        motor(s, &D::WHEEL_JOINTS),
        sensors,
        1.0 / s.plant_rate,
    )?;
    let period = 1.0 / s.controller_rate;
    let duration = steps as f64 * period;
    let a = plant_model.axle_offset();
    let mut acc = Accumulator::new(label, duration);
    acc.m.variant = super::scenario::mode_name(cfg.mode).into();
    let mut cmp = Comparison::default();
    let limits: Vec<f64> = core::iter::repeat_n(f64::from(cfg.limits.duty), 2)
        .chain(cfg.limits.arm_effort.iter().map(|x| f64::from(*x)))
        .collect();
    for k in 0..steps {
        let s64 = hw.read();
        let s32 = Sensors {
            time: f(s64.time),
            wheel_counts: s64.wheel_counts,
            arm_positions: s64.arm_positions.map(f),
        };
        let host = ctrl.step(&s32);
        let (commands, fault) = match stepper.as_deref_mut() {
            Some(st) => {
                let (c, code) = st.step(k, &s32)?;
                let pairs = c.wheel_duty.iter().chain(c.arm_effort.iter()).zip(
                    host.commands
                        .wheel_duty
                        .iter()
                        .chain(host.commands.arm_effort.iter()),
                );
                let mut differs = false;
                for ((x, y), lim) in pairs.zip(&limits) {
                    let d = (f64::from(*x) - f64::from(*y)).abs();
                    differs |= x.to_bits() != y.to_bits();
                    cmp.max_abs_command_difference = cmp.max_abs_command_difference.max(d);
                    cmp.max_command_difference = cmp.max_command_difference.max(d / lim);
                }
                cmp.steps_differing += u64::from(differs);
                cmp.fault_code_mismatches += u64::from(code != host.fault as u32);
                (c, code)
            }
            None => (host.commands, host.fault as u32),
        };
        let tel = &host.telemetry;
        let st = *hw.plant.state();
        let (sn, cs) = st.q[2].sin_cos();
        let pose = [
            st.q[0] + cs * a[0] - sn * a[1],
            st.q[1] + sn * a[0] + cs * a[1],
            st.q[2],
        ];
        let rp = tel.reference_pose.map(f64::from);
        let arm_err = (0..NA)
            .map(|j| (f64::from(tel.arm_reference[j]) - st.q[3 + j]).powi(2))
            .sum::<f64>()
            .sqrt();
        let ep = ((rp[0] - pose[0]).powi(2) + (rp[1] - pose[1]).powi(2)).sqrt();
        let eh = wrap_angle(rp[2] - pose[2]);
        acc.m.steps += 1;
        // The start-up rule of the simulator: the unbroken run of Starting/Recovering from step one.
        let starting = acc.m.steps == acc.m.startup_steps + 1
            && (fault == FaultCode::Starting as u32 || fault == FaultCode::Recovering as u32);
        if fault == FaultCode::None as u32 {
            acc.add_errors(f64::from(tel.time), ep, eh, arm_err);
        } else if starting {
            acc.m.startup_steps += 1;
        } else {
            acc.m.fault_steps += 1;
        }
        let wn = tel.weight_norms.map(f64::from);
        let m = &mut acc.m;
        m.max_weight_norm_vehicle = m.max_weight_norm_vehicle.max(wn[0]);
        m.max_weight_norm_arm = m.max_weight_norm_arm.max(wn[1]);
        m.final_weight_norm_vehicle = wn[0];
        m.final_weight_norm_arm = wn[1];
        m.v4_final = f64::from(tel.v4);
        m.e_norm_final = f64::from(tel.e_norm);
        m.e_bound_final = f64::from(tel.e_bound);
        m.max_constraint_residual = m
            .max_constraint_residual
            .max(hw.plant.constraint_residual().amax());
        hw.write(&Commands {
            wheel_duty: commands.wheel_duty.map(f64::from),
            arm_effort: commands.arm_effort.map(f64::from),
        });
        hw.advance(period)?;
        for (i, t) in hw.applied_torque().iter().enumerate() {
            if i < 2 {
                m_max(&mut acc.m.peak_wheel_torque, *t);
            } else {
                m_max(&mut acc.m.peak_arm_effort, *t);
            }
        }
    }
    Ok((acc.finish(), cmp))
}

fn m_max(m: &mut f64, t: f64) {
    *m = m.max(t.abs());
}

#[cfg(test)]
mod tests {
    use super::{config_f32, firmware_settings, infinities_as_constants};
    use crate::Config;

    #[test]
    fn infinite_values_are_written_as_the_constant_and_names_are_left_alone() {
        assert_eq!(
            infinities_as_constants("a: [inf, -inf, 1.0], info: inf, x_inf: 2.0, inf_y: inf }"),
            "a: [f32::INFINITY, -f32::INFINITY, 1.0], info: f32::INFINITY, x_inf: 2.0, \
             inf_y: f32::INFINITY }"
        );
        assert_eq!(infinities_as_constants("inf"), "f32::INFINITY");
    }

    /// The paper's configuration has no joint rate limits (+inf): the firmware's settings spell them
    /// `f32::INFINITY`; a NaN anywhere is still refused.
    #[test]
    fn the_firmware_settings_carry_an_absent_limit_and_refuse_a_nan() {
        let c = config_f32(&Config::<f64, 2>::paper());
        let text = firmware_settings("paper.yaml", &c, &[]).expect("settings");
        assert!(
            text.contains("arm_velocity: [f32::INFINITY, f32::INFINITY]"),
            "{text}"
        );
        let mut bad = c;
        bad.gains.k1 = f32::NAN;
        let e = firmware_settings("paper.yaml", &bad, &[]).expect_err("NaN accepted");
        assert!(e.to_string().contains("paper.yaml"), "{e}");
    }
}

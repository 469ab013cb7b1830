//! Closed-loop behaviour on an independent RK4 plant of the closed-form fixture: tracking, friction and
//! its NN compensation, computed torque, fault recovery, and the V4 monitor against closed-form Mbar.

mod common;

use common::fixture::{Ctl, Fixture};
use common::plant::Plant;
use controller::config::Sinusoid;
use controller::{Config, FaultCode, Hardware, Mode};
use nalgebra::SVector;

/// A gentle reference: v_r = 0.5 m/s, omega_r = 0.2 sin(0.5 t), arm 0.5 sin(0.698 t + j pi/2).
fn config(mode: Mode) -> Config<f64, 2> {
    let mut cfg = Config::<f64, 2>::paper();
    cfg.mode = mode;
    cfg.reference.v = Sinusoid {
        bias: 0.5,
        amp: 0.0,
        freq: 0.0,
        phase: 0.0,
    };
    cfg.reference.omega = Sinusoid {
        bias: 0.0,
        amp: 0.2,
        freq: 0.5,
        phase: 0.0,
    };
    for (j, a) in cfg.reference.arm.iter_mut().enumerate() {
        *a = Sinusoid {
            bias: 0.0,
            amp: 0.5,
            freq: 0.698,
            phase: std::f64::consts::FRAC_PI_2 * j as f64,
        };
    }
    cfg
}

/// Base pose whose axle midpoint is at `mid` for the fixture (a = (-d, 0)).
fn base_from_midpoint(f: &Fixture<f64>, mid: [f64; 3], arm: [f64; 2]) -> SVector<f64, 5> {
    SVector::from([
        mid[0] + f.d * mid[2].cos(),
        mid[1] + f.d * mid[2].sin(),
        mid[2],
        arm[0],
        arm[1],
    ])
}

/// Statistics of a run over its last `tail` seconds.
#[derive(Debug)]
struct Run {
    /// RMS distance between the true axle midpoint and the reference, m.
    pos_rms: f64,
    /// RMS arm error (true positions), rad.
    arm_rms: f64,
    /// RMS of the velocity error e_c (v component), m/s.
    ec_rms: f64,
    /// Largest weight norm seen.
    w_peak: f64,
    faults: usize,
}

fn run(
    f: Fixture<f64>,
    cfg: Config<f64, 2>,
    friction: bool,
    start_mid: [f64; 3],
    seconds: f64,
    tail: f64,
    hook: impl Fn(usize, &mut controller::Sensors<f64, 2>),
) -> Run {
    let mut cfg_pose = cfg;
    cfg_pose.estimator.initial_pose = start_mid;
    let mut ctl = Ctl::new(f, cfg_pose).unwrap();
    let mut plant = Plant::new(
        f,
        base_from_midpoint(&f, start_mid, [0.0, 0.0]),
        cfg.estimator.counts_per_turn,
    );
    plant.motor = cfg.motor;
    plant.friction = friction;
    plant.count_offset = i64::from(i32::MAX) - 5000;
    let n = (seconds / cfg.period) as usize;
    let from = ((seconds - tail) / cfg.period) as usize;
    let (mut pos2, mut arm2, mut ec2, mut k, mut peak, mut faults) =
        (0.0, 0.0, 0.0, 0usize, 0.0f64, 0usize);
    for i in 0..n {
        let mut s = plant.read();
        hook(i, &mut s);
        let out = ctl.step(&s);
        plant.write(&out.commands);
        if out.fault.is_fault() {
            faults += 1;
        }
        let t = &out.telemetry;
        peak = peak.max(t.weight_norms[0]).max(t.weight_norms[1]);
        if i >= from && !out.fault.is_fault() {
            // Plant state after the period vs the reference at the end of the period.
            let mid = plant.midpoint();
            pos2 += (mid[0] - t.reference_pose[0]).powi(2) + (mid[1] - t.reference_pose[1]).powi(2);
            let rt = t.reference_time;
            let qd: [f64; 2] = std::array::from_fn(|j| cfg.reference.arm[j].value(rt));
            arm2 += (qd[0] - s.arm_positions[0]).powi(2) + (qd[1] - s.arm_positions[1]).powi(2);
            ec2 += t.e_c[0].powi(2);
            k += 1;
        }
    }
    let k = k.max(1) as f64;
    Run {
        pos_rms: (pos2 / k).sqrt(),
        arm_rms: (arm2 / k / 2.0).sqrt(),
        ec_rms: (ec2 / k).sqrt(),
        w_peak: peak,
        faults,
    }
}

#[test]
fn feedback_tracks_without_friction_from_an_offset_start() {
    // Without gravity on the arm, as in the paper's Fig. 5 (feedback alone leaves a gravity offset).
    let flat = Fixture {
        g: 0.0,
        ..Fixture::default()
    };
    let r = run(
        flat,
        config(Mode::Feedback),
        false,
        [-0.3, 0.2, 0.3],
        20.0,
        5.0,
        |_, _| {},
    );
    assert!(r.pos_rms < 0.01, "{r:?}");
    assert!(r.arm_rms < 0.05, "{r:?}");
    // Only the start-up samples are not controlled.
    assert_eq!(r.faults, 3, "{r:?}");
}

#[test]
fn nn_compensation_reduces_the_friction_error() {
    let fb = run(
        Fixture::default(),
        config(Mode::Feedback),
        true,
        [0.0, 0.0, 0.0],
        40.0,
        10.0,
        |_, _| {},
    );
    let mut cfg = config(Mode::Neural);
    cfg.nn_vehicle.learning_rate = 20.0;
    cfg.nn_arm.learning_rate = 20.0;
    cfg.gains.k6 = 0.1;
    let nn = run(
        Fixture::default(),
        cfg,
        true,
        [0.0, 0.0, 0.0],
        40.0,
        10.0,
        |_, _| {},
    );
    eprintln!("feedback {fb:?}\nneural {nn:?}");
    // With friction the feedback law leaves a steady velocity error and arm error (the paper's Fig. 6) ...
    assert!(fb.ec_rms > 0.003, "{fb:?}");
    // ... that the networks remove for the most part (Fig. 7).
    assert!(
        nn.ec_rms < 0.5 * fb.ec_rms,
        "feedback {fb:?}\nneural {nn:?}"
    );
    assert!(
        nn.arm_rms < 0.5 * fb.arm_rms,
        "feedback {fb:?}\nneural {nn:?}"
    );
    assert!(nn.w_peak <= (34.0f64.sqrt() / 0.1).min(cfg.nn_vehicle.w_max) + 1e-9);
}

#[test]
fn computed_torque_with_the_exact_model_beats_feedback() {
    let fb = run(
        Fixture::default(),
        config(Mode::Feedback),
        false,
        [0.0, 0.0, 0.0],
        20.0,
        10.0,
        |_, _| {},
    );
    let ct = run(
        Fixture::default(),
        config(Mode::ComputedTorque),
        false,
        [0.0, 0.0, 0.0],
        20.0,
        10.0,
        |_, _| {},
    );
    eprintln!("feedback {fb:?}\ncomputed torque {ct:?}");
    assert!(
        ct.arm_rms < 0.5 * fb.arm_rms,
        "feedback {fb:?}\ncomputed torque {ct:?}"
    );
    assert!(ct.pos_rms < 0.01, "{ct:?}");
}

#[test]
fn recovers_after_a_sensor_dropout() {
    // Steps 500..520 deliver NaN arm positions: the controller writes the safe command, then resumes.
    let flat = Fixture {
        g: 0.0,
        ..Fixture::default()
    };
    let r = run(
        flat,
        config(Mode::Neural),
        false,
        [0.0, 0.0, 0.0],
        20.0,
        5.0,
        |i, s| {
            if (500..520).contains(&i) {
                s.arm_positions[0] = f64::NAN;
            }
        },
    );
    assert!(r.pos_rms < 0.01 && r.arm_rms < 0.05, "{r:?}");
    // 3 start-up samples, 20 faulty ones, then an overrun (the gap) and 3 recovery samples.
    assert!(r.faults >= 23 && r.faults <= 28, "{r:?}");
}

#[test]
fn v4_matches_the_closed_form_reduced_mass_matrix() {
    let f = Fixture::default();
    let cfg = config(Mode::Feedback);
    let mut ctl = Ctl::new(f, cfg).unwrap();
    let mut plant = Plant::new(
        f,
        base_from_midpoint(&f, [0.0; 3], [0.0; 2]),
        cfg.estimator.counts_per_turn,
    );
    plant.motor = cfg.motor;
    let mut checked = 0;
    for _ in 0..300 {
        let s = plant.read();
        let out = ctl.step(&s);
        plant.write(&out.commands);
        if out.fault.is_fault() {
            continue;
        }
        let t = out.telemetry;
        // Mbar = blockdiag(diag(m + 2Iw/r^2, I - m d^2 + 2Iw l^2/r^2), Spong's arm inertia at q2).
        let kw = 2.0 * f.iw / (f.r * f.r);
        let (mv, mw) = (f.m + kw, f.i - f.m * f.d * f.d + kw * f.l * f.l);
        let c2 = s.arm_positions[1].cos();
        let a11 = f.m1 * f.lc1 * f.lc1
            + f.m2 * (f.l1 * f.l1 + f.lc2 * f.lc2 + 2.0 * f.l1 * f.lc2 * c2)
            + f.i1
            + f.i2;
        let a12 = f.m2 * (f.lc2 * f.lc2 + f.l1 * f.lc2 * c2) + f.i2;
        let a22 = f.m2 * f.lc2 * f.lc2 + f.i2;
        let [e1, e2, e3] = t.e;
        let v1 = 0.5 * (e1 * e1 + e2 * e2) + (1.0 - e3.cos()) / cfg.gains.k2;
        let [ev, ew] = t.e_c;
        let [r1, r2] = t.r;
        let v4 = v1
            + 0.5
                * (mv * ev * ev
                    + mw * ew * ew
                    + a11 * r1 * r1
                    + 2.0 * a12 * r1 * r2
                    + a22 * r2 * r2);
        assert!(
            (t.v4 - v4).abs() < 1e-9 * (1.0 + v4),
            "V4 {} vs {}",
            t.v4,
            v4
        );
        let bound = (cfg.gains.k6 * 10.0f64.powi(2) / 4.0 + 0.5 + 0.5) / 10.0;
        assert!((t.e_bound - bound).abs() < 1e-12);
        checked += 1;
    }
    assert!(checked > 290);
}

#[test]
fn faults_write_the_safe_command_and_name_the_cause() {
    let f = Fixture::default();
    let mut cfg = config(Mode::Neural);
    // No hold of the last command: every faulted step writes the safe command itself
    // (`held_command_then_safe_command` covers the hold).
    cfg.faults.hold_time = 0.0;
    let mut ctl = Ctl::new(f, cfg).unwrap();
    let mut plant = Plant::new(
        f,
        base_from_midpoint(&f, [0.0; 3], [0.3, -0.2]),
        cfg.estimator.counts_per_turn,
    );
    plant.motor = cfg.motor;
    for _ in 0..100 {
        let out = ctl.run_once(&mut plant);
        assert!(out.commands.wheel_duty.iter().all(|d| d.is_finite()));
    }
    let good = plant.read();
    let mut expect = |s: controller::Sensors<f64, 2>, code: FaultCode| {
        let out = ctl.step(&s);
        assert_eq!(out.fault, code, "{s:?}");
        assert_eq!(out.commands.wheel_duty, [0.0, 0.0]);
        // Holding effort: the arm gravity torque at the last configuration, within limits.
        let g = model::Dynamics::reduced_gravity_vector(
            &f,
            &base_from_midpoint(&f, [0.0; 3], good.arm_positions),
        );
        for j in 0..2 {
            assert!(
                (out.commands.arm_effort[j] - g[2 + j]).abs() < 0.05 * g[2 + j].abs() + 1e-2,
                "{:?} vs {g:?}",
                out.commands.arm_effort
            );
        }
    };
    let t = good.time;
    expect(
        controller::Sensors {
            time: f64::NAN,
            ..good
        },
        FaultCode::NonFiniteTime,
    );
    expect(
        controller::Sensors {
            time: t - 0.5,
            ..good
        },
        FaultCode::ClockBackwards,
    );
    expect(
        controller::Sensors {
            time: t - 0.5,
            ..good
        },
        FaultCode::ClockStalled,
    );
    expect(
        controller::Sensors {
            time: t - 0.5 + 0.001,
            ..good
        },
        FaultCode::ClockEarly,
    );
    // From here the arm readings move by a micro-radian per sample, as a live sensor's do: readings
    // repeated to the bit after the arm's motion would be a stuck sensor, and the arm jump below
    // would then be judged over the whole time since the last accepted reading.
    let live = |k: f64| [good.arm_positions[0] + 1e-6 * k, good.arm_positions[1]];
    expect(
        controller::Sensors {
            time: t + 0.5,
            arm_positions: live(1.0),
            ..good
        },
        FaultCode::ClockJump,
    );
    expect(
        controller::Sensors {
            time: t + 0.52,
            arm_positions: live(2.0),
            ..good
        },
        FaultCode::Overrun,
    );
    // The jumped counters become the new baseline: later samples are compared with them.
    let c = [
        good.wheel_counts[0].wrapping_add(100_000),
        good.wheel_counts[1],
    ];
    expect(
        controller::Sensors {
            time: t + 0.53,
            wheel_counts: c,
            arm_positions: live(3.0),
        },
        FaultCode::EncoderJump,
    );
    let good = controller::Sensors {
        wheel_counts: c,
        arm_positions: live(3.0),
        ..good
    };
    expect(
        controller::Sensors {
            time: t + 0.54,
            arm_positions: [good.arm_positions[0] + 1.0, good.arm_positions[1]],
            ..good
        },
        FaultCode::ArmJump,
    );
    expect(
        controller::Sensors {
            time: t + 0.55,
            arm_positions: [9.0, 0.0],
            ..good
        },
        FaultCode::ArmOutOfLimits,
    );
    expect(
        controller::Sensors {
            time: t + 0.55,
            arm_positions: [f64::INFINITY, 0.0],
            ..good
        },
        FaultCode::NonFiniteArm,
    );
    // Recovery: sane samples at the nominal period after the last one (a bad arm sample still moves
    // the estimator's clock: its wheel counters are integrated); the law runs on the third. The
    // readings move by a micro-radian per sample, as a live sensor's do: a reading repeated to the bit
    // under the written commands is what the stuck-sensor residual reports as `ArmStale`.
    let arm = [good.arm_positions[0] + 1.0, good.arm_positions[1]];
    let codes: Vec<FaultCode> = (1..=4)
        .map(|k| {
            ctl.step(&controller::Sensors {
                time: t + 0.55 + 0.01 * k as f64,
                wheel_counts: c,
                arm_positions: [arm[0] + 1e-6 * k as f64, arm[1] - 1e-6 * k as f64],
            })
            .fault
        })
        .collect();
    assert_eq!(
        codes,
        [
            FaultCode::Recovering,
            FaultCode::Recovering,
            FaultCode::None,
            FaultCode::None
        ]
    );
}

/// A sample fault once the law has run first holds the law's last command for `faults.hold_time`, then
/// writes the safe command (zero duty); the law resumes with a blend from the safe command, not a jump.
#[test]
fn held_command_then_safe_command() {
    let f = Fixture::default();
    let cfg = config(Mode::Neural);
    let mut ctl = Ctl::new(f, cfg).unwrap();
    let mut plant = Plant::new(
        f,
        base_from_midpoint(&f, [0.0; 3], [0.3, -0.2]),
        cfg.estimator.counts_per_turn,
    );
    plant.motor = cfg.motor;
    let mut last = None;
    for _ in 0..100 {
        last = Some(ctl.run_once(&mut plant).commands);
    }
    let last = last.unwrap();
    let hold = (cfg.faults.hold_time / cfg.period).ceil() as usize;
    let good = plant.read();
    let mut outs = Vec::new();
    for k in 0..hold + 2 {
        outs.push(ctl.step(&controller::Sensors {
            time: good.time + 0.01 * k as f64,
            arm_positions: [f64::NAN, 0.0],
            ..good
        }));
    }
    for o in &outs[..hold] {
        assert_eq!(o.fault, FaultCode::NonFiniteArm);
        assert_eq!(o.commands, last);
    }
    for o in &outs[hold..] {
        assert_eq!(o.commands.wheel_duty, [0.0, 0.0]);
    }
}

//! Fault injection in the simulator: scenario `faults:` entries are checked with errors that name the
//! file and the entry, each kind is detected as docs/faults.md says, and the per-fault metrics are
//! filled in.
#![cfg(feature = "sim")]

mod common_robots;

use common_robots::robot_text;

use controller::sim::fault_metrics::FaultMetrics;
use controller::sim::scenario::Scenario;
use model::{arm7, paper};
use std::path::Path;

/// 4 s of the fig9_experiment configuration with the given `faults:` entries.
fn text(faults: &str) -> String {
    format!(
        "robot: paper
duration: 4.0
controller_rate: 100.0
runs: [nn]
start: {{ x: 0.0, y: 0.0, theta_deg: 0.0 }}
sensors: {{ encoder_ppr: 600, quadrature: 4, arm_noise_std: 0.001 }}
motor: {{ kind: paper, gear_ratio: 10.0 }}
reference:
  v: {{ bias: 1.1 }}
  omega_deg: {{ bias: -5.7, amp: 28.0, freq: 0.5 }}
params: {{ iyy_wheel_r: 0.001, iyy_wheel_l: 0.001, ixx_wheel_r: 0.0005, ixx_wheel_l: 0.0005, izz_wheel_r: 0.0005, izz_wheel_l: 0.0005 }}
friction: {{ a0: 0.2, a1: 0.02, a2: 0.01 }}
controller: {{ k6: 0.1, learning_rate: 10.0 }}
faults:
{faults}"
    )
}

fn parse_error(faults: &str) -> String {
    match Scenario::parse(&text(faults), Path::new("scenarios/x.yaml")) {
        Ok(_) => panic!("accepted: {faults}"),
        Err(e) => e.to_string(),
    }
}

/// The fault metrics of the `nn` run of a scenario with one fault entry.
fn one_fault(entry: &str) -> (FaultMetrics, u64, u64) {
    let t = text(&format!("  - {entry}\n"));
    let path = Path::new("<test>");
    let s = Scenario::parse(&t, path).expect("scenario");
    let runs = controller::sim_run!(paper, &s, path, None, &mut |_, _| {}).expect("run");
    let r = &runs[0];
    (
        r.faults.faults[0].clone(),
        r.faults.non_finite_commands,
        r.faults.out_of_limit_commands,
    )
}

#[test]
fn bad_entries_are_errors_naming_the_file_and_the_entry() {
    let e = parse_error(
        "  - { at: 1.0, kind: overrun }\n  - { at: 2.0, kind: arm_nan, joint: 0, colour: red }\n",
    );
    assert!(
        e.contains("scenarios/x.yaml") && e.contains("faults[1]") && e.contains("colour"),
        "{e}"
    );
    let e = parse_error("  - { at: 1.0, kind: arm_nan, joint: 0, counts: 5 }\n");
    assert!(
        e.contains("scenarios/x.yaml") && e.contains("faults[0].counts") && e.contains("arm_nan"),
        "{e}"
    );
    let e = parse_error("  - { at: 1.0, kind: brownout }\n");
    assert!(
        e.contains("faults[0].kind") && e.contains("brownout"),
        "{e}"
    );
    let e = parse_error("  - { at: 1.0, kind: encoder_frozen }\n");
    assert!(e.contains("faults[0].wheel"), "{e}");
    let e = parse_error("  - { at: 1.0, duration: 2.0, every: 1.0, kind: overrun }\n");
    assert!(e.contains("faults[0].every"), "{e}");
}

#[test]
fn a_payload_on_a_numeric_robot_is_an_error() {
    let t = "robot: arm7\nduration: 1.0\nfaults:\n  - { at: 0.5, kind: payload, link: link7, mass: 1.0 }\n";
    let path = Path::new("<test>");
    let s = Scenario::parse(t, path).expect("scenario");
    let e = match controller::sim_run!(arm7, &s, path, None, &mut |_, _| {}) {
        Ok(_) => panic!("payload on a numeric robot accepted"),
        Err(e) => e.to_string(),
    };
    assert!(e.contains("m_link7") && e.contains("symbolic"), "{e}");
}

#[test]
fn sensor_and_timing_faults_are_detected_as_documented() {
    let cases = [
        (
            "{ at: 2.0, kind: encoder_glitch, wheel: right, counts: 6000 }",
            0,
            "encoder_jump",
        ),
        (
            "{ at: 2.0, duration: 0.2, kind: encoder_frozen, wheel: left }",
            1,
            "encoder_stale",
        ),
        (
            "{ at: 2.0, duration: 0.2, kind: arm_inf, joint: 1 }",
            0,
            "non_finite_arm",
        ),
        (
            "{ at: 2.0, duration: 0.2, kind: time_backwards, offset: 0.5 }",
            0,
            "clock_backwards",
        ),
        (
            "{ at: 2.0, duration: 0.2, kind: time_forward, offset: 0.5 }",
            0,
            "clock_jump",
        ),
        ("{ at: 2.0, duration: 0.03, kind: overrun }", 3, "overrun"),
    ];
    for (entry, after, code) in cases {
        let (f, non_finite, out_of_limit) = one_fault(entry);
        assert_eq!(f.detected_after_periods, Some(after), "{entry}: {f:?}");
        assert_eq!(f.detected_as.as_deref(), Some(code), "{entry}: {f:?}");
        assert_eq!((non_finite, out_of_limit), (0, 0), "{entry}");
        // Back within twice the pre-fault error within 0.5 s, and no full-range command jump.
        assert!(f.recovery_s.is_some_and(|r| r < 0.5), "{entry}: {f:?}");
        assert!(f.max_command_jump < 0.3, "{entry}: {f:?}");
    }
}

#[test]
fn actuator_faults_are_not_observed_and_the_loop_recovers() {
    for entry in [
        "{ at: 2.0, duration: 0.3, kind: motor_dead, wheel: right }",
        "{ at: 2.0, duration: 0.5, kind: payload, link: link2, mass: 2.0 }",
    ] {
        let (f, non_finite, out_of_limit) = one_fault(entry);
        assert_eq!(f.detected_after_periods, None, "{entry}: {f:?}");
        assert_eq!(f.safe_steps, 0, "{entry}: {f:?}");
        assert_eq!((non_finite, out_of_limit), (0, 0), "{entry}");
        assert!(f.recovery_s.is_some(), "{entry}: {f:?}");
    }
}

#[test]
fn a_slipping_wheel_turns_its_encoder_without_moving_the_base() {
    // Paper's motor at a held 0.5 duty on the right wheel: with no traction the base sees none of its
    // torque and the wheel spins up towards the motor's free speed, which its counter shows.
    use controller::sim::hardware::{SensorConfig, SimHardware};
    use controller::{Commands, Hardware, MotorModel};
    let plant = controller::sim::Plant::new(paper::Model::default(), nalgebra::SVector::zeros())
        .expect("plant");
    let sensors = SensorConfig {
        counts_per_turn: 24000.0,
        arm_noise_std: 0.0,
        seed: 1,
    };
    let mut hw: SimHardware<_, 5, 4, 4, 1, 2> =
        SimHardware::new(plant, MotorModel::paper(), sensors, 1e-3).expect("hardware");
    hw.faults.slip[0] = Some((0.0, 0.001));
    hw.write(&Commands {
        wheel_duty: [0.5, 0.0],
        arm_effort: [0.0; 2],
    });
    hw.advance(0.5).expect("advance");
    let s = hw.read();
    let base_speed = hw.plant.state().nu[0].abs();
    let free = 0.5 * MotorModel::<f64>::paper().max_wheel_speed();
    let slip_rate = hw.slip_angle()[0] / 0.5;
    assert!(base_speed < 1e-9, "base moved: v = {base_speed}");
    assert!(s.wheel_counts[0] > 1000, "counter {}", s.wheel_counts[0]);
    assert!(
        slip_rate > 0.5 * free && slip_rate < free,
        "average spin {slip_rate} rad/s against free speed {free}"
    );
}

#[test]
fn a_sensor_stuck_on_a_slow_joint_is_seen_by_the_residual() {
    // Joint 0 follows sin(0.698 t): at 2.2 s it turns round at 0.03 rad/s, far below the rate check's
    // 0.2 rad/s, so only the model-based residual can see that its reading stopped.
    let (f, non_finite, out_of_limit) =
        one_fault("{ at: 2.2, duration: 0.3, kind: arm_stuck, joint: 0 }");
    assert_eq!(f.detected_as.as_deref(), Some("arm_stale"), "{f:?}");
    assert!(f.detected_after_periods.is_some_and(|p| p < 30), "{f:?}");
    assert_eq!((non_finite, out_of_limit), (0, 0));
    assert!(f.recovery_s.is_some(), "{f:?}");
}

/// arm7 (ideal motors, 1 kHz, quiet arm sensors) with its right wheel counter frozen for 0.37 s while
/// the arm moved fast: under the safe command the arm coasted, and the law's return drove joints 1, 3 and
/// 4 onto their URDF limits, where the plant's end stops hold them. A reading that repeats on a limit the
/// joint was moving towards, or on which the effort pushes outwards, is a joint at its stop, not a stuck
/// sensor: found by a random fault soak on arm7, the stuck-sensor residual used to flag the held joints
/// for good (every later sample of the nn run `arm_stale`). tests/arm_limits.rs checks the two
/// exemptions one by one.
#[test]
fn joints_held_by_their_end_stops_are_not_stuck_sensors() {
    let text = robot_text(
        "arm7",
        4.0,
        1000.0,
        -5.0,
        537,
        "  - { at: 2.2406297120673875, duration: 0.3716285248317338, kind: encoder_frozen, wheel: right }\n",
    );
    let path = Path::new("<arm7 stops>");
    let s = Scenario::parse(&text, path).expect("scenario");
    let runs = controller::sim_run!(arm7, &s, path, None, &mut |_, _| {}).expect("run");
    let limits: Vec<(f64, f64)> = arm7::ARM_JOINTS
        .iter()
        .map(|j| (j.lower, j.upper))
        .collect();
    for r in &runs {
        let name = &r.metrics.controller;
        // The joints the law drove onto a limit after the freeze (the case this test is about).
        let on_limit: Vec<usize> = (0..limits.len())
            .filter(|&j| {
                r.rows.iter().any(|row| {
                    let (lo, hi) = limits[j];
                    row.t > 2.6 && (row.arm()[j] <= lo || row.arm()[j] >= hi)
                })
            })
            .collect();
        assert!(
            on_limit.len() >= 2,
            "{name}: joints on a limit {on_limit:?}"
        );
        let tail: Vec<u8> = r
            .rows
            .iter()
            .filter(|row| row.t >= 3.6)
            .map(|row| row.fault)
            .collect();
        assert!(
            !tail.is_empty() && tail.iter().all(|c| *c == 0),
            "{name}: not back in normal operation: {tail:?}"
        );
    }
}

/// arm7 on its reference from the start, joint 1's reading NaN for 0.36 s while the arm moves. The
/// first good reading after the gap is compared with the last one before it over the whole gap, not
/// over one period: found by a random fault soak on arm7, it used to be taken for a jump (`arm_jump`)
/// and its rate, 0.36 s of motion over 1 ms, entered the filtered arm rates (up to 105 rad/s); the
/// stuck-sensor checks then predicted Coriolis accelerations of hundreds of rad/s^2 and the nn run
/// stayed `arm_stale` to its end.
#[test]
fn the_arm_rates_after_a_gap_in_the_readings_span_the_gap() {
    let text = robot_text(
        "arm7",
        2.0,
        1000.0,
        0.0,
        1,
        "  - { at: 1.0, duration: 0.3563115366235502, kind: arm_nan, joint: 0 }\n",
    );
    let path = Path::new("<arm7 gap>");
    let s = Scenario::parse(&text, path).expect("scenario");
    let runs = controller::sim_run!(arm7, &s, path, None, &mut |_, _| {}).expect("run");
    for r in &runs {
        let name = &r.metrics.controller;
        // Every sample after the gap is sane: the law runs again once `recovery_samples` have passed.
        let after: Vec<(f64, u8)> = r
            .rows
            .iter()
            .filter(|row| row.t > 1.3573 && row.fault != 0)
            .map(|row| (row.t, row.fault))
            .collect();
        assert!(
            after.iter().all(|(t, c)| *t < 1.37 && *c == 2),
            "{name}: codes after the gap {after:?}"
        );
        assert_eq!(
            r.faults.faults[0].detected_as.as_deref(),
            Some("non_finite_arm")
        );
    }
}

/// The `nn` run of 14 s with a wheel slipping for 1 s at 6 s (after the start-up transient), with or without a
/// pose sensor: the slip's metrics, the pose-fix report, and the largest odometry error
/// |true - estimated position| over the last 2 s.
fn slip_run(
    pose_fix: &str,
) -> (
    FaultMetrics,
    Option<controller::sim::fault_metrics::PoseFixReport>,
    f64,
) {
    let t = text("  - { at: 6.0, duration: 1.0, kind: wheel_slip, wheel: right, traction: 0.0 }\n")
        .replace("duration: 4.0", "duration: 14.0")
        .replace(
            "arm_noise_std: 0.001 }",
            &format!("arm_noise_std: 0.001{pose_fix} }}"),
        );
    let path = Path::new("<test>");
    let s = Scenario::parse(&t, path).expect("scenario");
    let runs = controller::sim_run!(paper, &s, path, None, &mut |_, _| {}).expect("run");
    let r = &runs[0];
    assert_eq!(
        (r.faults.non_finite_commands, r.faults.out_of_limit_commands),
        (0, 0)
    );
    let odometry = r
        .rows
        .iter()
        .filter(|row| row.t >= 12.0)
        .map(|row| (row.pose[0] - row.estimate[0]).hypot(row.pose[1] - row.estimate[1]))
        .fold(0.0, f64::max);
    (r.faults.faults[0].clone(), r.faults.pose_fixes, odometry)
}

#[test]
fn a_slip_is_recovered_with_a_pose_fix_and_not_without() {
    let (_, none, alone) = slip_run("");
    assert!(none.is_none());
    let (fused, report, with_fix) =
        slip_run(", pose_fix: { rate: 5.0, noise: 0.01, heading_noise: 0.005, latency: 0.1 }");
    let report = report.expect("pose fix report");
    assert!(report.delivered >= 65 && report.fused > 0, "{report:?}");
    // Odometry alone keeps the slip's error; the fixes remove it to their own noise level (1 cm).
    assert!(
        alone > 0.05 && with_fix < 0.03,
        "odometry error {alone} alone, {with_fix} with fixes"
    );
    assert!(fused.recovery_s.is_some_and(|r| r < 4.0), "{fused:?}");
}

/// A glitch on a counter that is frozen: the frozen reading moves by 60 counts (within the jump
/// bound, so it looks like one period's motion) and back 0.1 s later, while the counter stays frozen
/// for 0.3 s. Neither step is motion: found by a random fault soak on big13, where the two steps entered
/// the odometry and the trusted wheel-rate ratio, and the predictions for the frozen wheel then turned
/// the heading estimate by 1.8 rad. Here, before the fix, the estimate ended 0.62 m and 0.81 rad off
/// the true pose; the predictions alone leave about 1 cm.
#[test]
fn a_glitch_on_a_frozen_counter_is_not_motion() {
    let t = text(
        "  - { at: 2.0, duration: 0.3, kind: encoder_frozen, wheel: left }
  - { at: 2.1, duration: 0.1, kind: encoder_glitch, wheel: left, counts: 60 }
",
    );
    let path = Path::new("<glitch on a frozen counter>");
    let s = Scenario::parse(&t, path).expect("scenario");
    let runs = controller::sim_run!(paper, &s, path, None, &mut |_, _| {}).expect("runs");
    let end = runs[0].rows.last().expect("rows");
    let position = (end.pose[0] - end.estimate[0]).hypot(end.pose[1] - end.estimate[1]);
    let heading = (end.pose[2] - end.estimate[2]).abs();
    assert!(
        position < 0.05 && heading < 0.02,
        "odometry {position} m and {heading} rad off at the end"
    );
}

#[test]
fn a_bad_pose_fix_sensor_is_an_error_naming_the_key() {
    let t = text("  - { at: 1.0, kind: overrun }\n").replace(
        "arm_noise_std: 0.001 }",
        "arm_noise_std: 0.001, pose_fix: { rate: 0.0 } }",
    );
    let e = Scenario::parse(&t, Path::new("scenarios/x.yaml"))
        .err()
        .map(|e| e.to_string())
        .unwrap_or_default();
    assert!(
        e.contains("scenarios/x.yaml") && e.contains("sensors.pose_fix.rate"),
        "{e}"
    );
}

//! `SimHardware` checks: encoder quantisation and wrap-around, seeded arm noise, duty -> torque.
#![cfg(feature = "sim")]

mod common_sim;

use common_sim::Rig;
use controller::hardware::{Commands, Hardware, MotorModel};
use controller::sim::hardware::encoder_count;
use controller::sim::{Plant, SensorConfig, SimHardware};
use nalgebra::SVector;
use std::f64::consts::TAU;

fn hw(noise: f64, seed: u64) -> SimHardware<Rig, 5, 4, 4, 1, 2> {
    let plant =
        Plant::new(Rig::default(), SVector::from([0.0, 0.0, 0.0, 0.3, -0.4])).expect("plant");
    let sensors = SensorConfig {
        counts_per_turn: 24_000.0,
        arm_noise_std: noise,
        seed,
    };
    SimHardware::new(plant, MotorModel::paper(), sensors, 1e-3).expect("hardware")
}

#[test]
fn encoder_counts_are_floored_and_wrap_like_a_32_bit_counter() {
    assert_eq!(encoder_count(0.0, 24_000.0), 0);
    assert_eq!(encoder_count(TAU, 24_000.0), 24_000);
    assert_eq!(encoder_count(TAU * 0.5 + 1e-9, 24_000.0), 12_000);
    assert_eq!(encoder_count(-1e-9, 24_000.0), -1);
    // One count below and at 2^31: the counter wraps to i32::MIN.
    let per_count = TAU / 24_000.0;
    assert_eq!(
        encoder_count((2f64.powi(31) - 0.5) * per_count, 24_000.0),
        i32::MAX
    );
    assert_eq!(
        encoder_count((2f64.powi(31) + 0.5) * per_count, 24_000.0),
        i32::MIN
    );
}

#[test]
fn arm_noise_has_the_configured_deviation_and_is_seeded() {
    let (mut a, mut b, mut c) = (hw(0.01, 5), hw(0.01, 5), hw(0.01, 6));
    let n = 20_000;
    let (mut sum, mut sum_sq) = (0.0, 0.0);
    let mut differs = false;
    for _ in 0..n {
        let (sa, sb, sc) = (a.read(), b.read(), c.read());
        assert_eq!(sa, sb);
        differs |= sa != sc;
        let e = sa.arm_positions[0] - 0.3;
        sum += e;
        sum_sq += e * e;
    }
    let mean = sum / n as f64;
    let std = (sum_sq / n as f64 - mean * mean).sqrt();
    assert!(mean.abs() < 5e-4, "mean {mean}");
    assert!((std - 0.01).abs() < 5e-4, "std {std}");
    assert!(differs);
    // Without noise the positions are exact.
    assert_eq!(hw(0.0, 1).read().arm_positions, [0.3, -0.4]);
}

/// At rest the paper motor's torque is gear * tau_stall * duty with tau_stall = tau_rated w_nl /
/// (w_nl - w_rated) = 0.02 * 3500 / 500 = 0.14 N m, computed here from the ratings.
#[test]
fn duty_becomes_wheel_torque_through_the_motor_model() {
    let mut h = hw(0.0, 1);
    h.write(&Commands {
        wheel_duty: [0.5, -0.25],
        arm_effort: [0.7, f64::NAN],
    });
    h.advance(1e-3).expect("advance");
    let tau = h.applied_torque();
    let stall_at_wheel = 10.0 * 0.02 * 3500.0 / 500.0;
    assert!((tau[0] - 0.5 * stall_at_wheel).abs() < 1e-12, "{tau}");
    assert!((tau[1] + 0.25 * stall_at_wheel).abs() < 1e-12, "{tau}");
    assert_eq!(tau[2], 0.7);
    assert_eq!(tau[3], 0.0, "a NaN effort must be dropped");
}

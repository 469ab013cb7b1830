//! The DC motor model against the resistance / torque-constant form, and the reference generator
//! against closed-form arcs and a fine independent integration.

use controller::MotorModel;
use controller::config::{ReferenceConfig, Sinusoid};
use controller::reference::Reference;
use proptest::prelude::*;

/// A motor with armature resistance R, constant k and supply V: tau_s = k V / R, w_nl = V / k; the rated
/// point is any point on the full-duty line.
fn motor(r: f64, k: f64, v: f64, gear: f64) -> MotorModel<f64> {
    let w_nl = v / k;
    let rated_speed = 0.8 * w_nl;
    let rated_torque = k * (v - k * rated_speed) / r;
    MotorModel {
        rated_torque,
        rated_speed,
        supply_voltage: v,
        no_load_speed: w_nl,
        gear_ratio: gear,
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn torque_follows_the_armature_equation(r in 0.5..5.0f64, k in 0.01..0.1f64, d in -1.0..1.0f64, w in -50.0..50.0f64, gear in 1.0..50.0f64) {
        let m = motor(r, k, 24.0, gear);
        let current = (d * 24.0 - k * gear * w) / r;
        let expected = gear * k * current;
        let got = m.torque_for_duty(d, w);
        prop_assert!((got - expected).abs() < 1e-9 * (1.0 + expected.abs()), "{got} vs {expected}");
        // duty_for_torque inverts it wherever the duty is not clamped.
        let back = m.duty_for_torque(got, w);
        prop_assert!((back - d).abs() < 1e-9);
    }

    #[test]
    fn duty_is_always_within_one(t in prop::num::f64::ANY, w in prop::num::f64::ANY) {
        let d = MotorModel::<f64>::paper().duty_for_torque(t, w);
        prop_assert!(d.is_finite() && d.abs() <= 1.0);
    }
}

#[test]
fn paper_motor_numbers() {
    let m = MotorModel::<f64>::paper();
    let rpm = std::f64::consts::PI / 30.0;
    assert!((m.stall_torque() - 0.020 * 3500.0 / 500.0).abs() < 1e-12);
    // At the rated speed and full duty the motor gives its rated torque (at the wheel: times the gear).
    assert!((m.torque_for_duty(1.0, 3000.0 * rpm / 10.0) - 0.2).abs() < 1e-12);
    // Back-EMF: holding the same torque at speed needs more duty.
    assert!(m.duty_for_torque(0.1, 10.0) > m.duty_for_torque(0.1, 0.0));
    assert!((m.max_wheel_speed() - 3500.0 * rpm / 10.0).abs() < 1e-12);
}

fn sin(bias: f64, amp: f64, freq: f64) -> Sinusoid<f64> {
    Sinusoid {
        bias,
        amp,
        freq,
        phase: 0.0,
    }
}

#[test]
fn reference_follows_exact_arcs() {
    let cfg = ReferenceConfig {
        start: [1.0, 2.0, 0.5],
        v: sin(0.7, 0.0, 0.0),
        omega: sin(0.3, 0.0, 0.0),
        arm: [sin(0.0, 1.0, 0.698)],
    };
    let mut r = Reference::new(cfg);
    for _ in 0..1000 {
        r.advance(0.01);
    }
    let s = r.sample();
    let (rad, th): (f64, f64) = (0.7 / 0.3, 0.5 + 0.3 * 10.0);
    let expected = [
        1.0 + rad * (th.sin() - 0.5f64.sin()),
        2.0 - rad * (th.cos() - 0.5f64.cos()),
        th,
    ];
    for i in 0..3 {
        assert!(
            (s.pose[i] - expected[i]).abs() < 1e-9,
            "{:?} vs {expected:?}",
            s.pose
        );
    }
    assert!((s.q[0] - (0.698f64 * 10.0).sin()).abs() < 1e-9);
    assert!((s.qd[0] - 0.698 * (0.698f64 * 10.0).cos()).abs() < 1e-9);
}

#[test]
fn reference_matches_fine_integration_with_varying_rates() {
    // The paper's omega_r = (-1 + 6 sin(0.0139 t)) deg/s made faster, and a varying v_r.
    let cfg = ReferenceConfig {
        start: [0.0; 3],
        v: sin(1.0, 0.3, 0.5),
        omega: sin(-0.1, 0.5, 0.3),
        arm: [],
    };
    let mut r = Reference::<f64, 0>::new(cfg);
    for _ in 0..2000 {
        r.advance(0.01);
    }
    // Independent fine Euler integration of (24), 1000 times smaller steps.
    let (mut x, mut y, mut th, h) = (0.0f64, 0.0f64, 0.0f64, 1e-5);
    for k in 0..2_000_000 {
        let t = (k as f64 + 0.5) * h;
        let (v, w) = (1.0 + 0.3 * (0.5 * t).sin(), -0.1 + 0.5 * (0.3 * t).sin());
        let thm = th + 0.5 * w * h;
        x += v * thm.cos() * h;
        y += v * thm.sin() * h;
        th += w * h;
    }
    let p = r.sample().pose;
    assert!(
        (p[0] - x).abs() < 1e-4 && (p[1] - y).abs() < 1e-4 && (p[2] - th).abs() < 1e-6,
        "{p:?} vs {:?}",
        [x, y, th]
    );
}

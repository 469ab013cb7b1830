//! Odometry from synthetic, quantised, wrapping encoder counts reproduces straight lines and arcs.

use controller::odometry::{Odometry, WheelGeometry, count_increment};
use std::f64::consts::TAU;

const CPT: f64 = 24000.0;

fn geometry(signs: [f64; 2]) -> WheelGeometry<f64> {
    WheelGeometry {
        radius: 0.05,
        half_axle: 0.175,
        signs,
        counts_per_turn: CPT,
    }
}

/// Quantised counter of a wheel joint angle, with an offset so the i32 counter wraps.
fn counts(phi: f64, offset: i64) -> i32 {
    ((phi * CPT / TAU).floor() as i64 + offset) as i32
}

/// Drives a constant (v, omega) for n periods from the origin pose, returns the odometry pose.
fn drive(v: f64, w: f64, dt: f64, n: usize, signs: [f64; 2], offset: i64) -> [f64; 3] {
    let g = geometry(signs);
    let mut odo = Odometry::new(g, [1.0, -2.0, 0.3]);
    let rate = [
        signs[0] * (v + g.half_axle * w) / g.radius,
        signs[1] * (v - g.half_axle * w) / g.radius,
    ];
    let mut prev = [counts(0.0, offset), counts(0.0, offset)];
    for k in 1..=n {
        let t = k as f64 * dt;
        let now = [counts(rate[0] * t, offset), counts(rate[1] * t, offset)];
        odo.update([
            count_increment(prev[0], now[0]),
            count_increment(prev[1], now[1]),
        ]);
        prev = now;
    }
    odo.pose
}

/// One count of a wheel is this much travel; the final counts are exact up to one count per wheel.
fn tolerance() -> f64 {
    2.0 * TAU / CPT * 0.05
}

#[test]
fn straight_line() {
    let (v, dt, n) = (0.8, 0.01, 1000);
    let p = drive(v, 0.0, dt, n, [1.0, 1.0], 0);
    let s = v * dt * n as f64;
    let expected = [1.0 + s * 0.3f64.cos(), -2.0 + s * 0.3f64.sin()];
    assert!(
        (p[0] - expected[0]).abs() < tolerance() && (p[1] - expected[1]).abs() < tolerance(),
        "{p:?} vs {expected:?}"
    );
    assert!((p[2] - 0.3).abs() < tolerance() / 0.175);
}

#[test]
fn arc_with_flipped_left_axis_and_wrapping_counters() {
    // Left wheel axis along -y (s_L = -1) and counters starting just below i32::MAX.
    let (v, w, dt, n) = (0.5, 0.4, 0.01, 1500);
    let p = drive(v, w, dt, n, [1.0, -1.0], i64::from(i32::MAX) - 1000);
    let t = dt * n as f64;
    let radius = v / w;
    let th = 0.3 + w * t;
    let expected = [
        1.0 + radius * (th.sin() - 0.3f64.sin()),
        -2.0 - radius * (th.cos() - 0.3f64.cos()),
        th,
    ];
    // Heading is exact to the quantisation of the final counts; position errors may accumulate through
    // per-period heading quantisation, bounded by the lever arm times the heading quantum.
    let dth = tolerance() / 0.175;
    assert!(
        (p[2] - expected[2]).abs() < dth,
        "heading {} vs {}",
        p[2],
        expected[2]
    );
    let pos_tol = tolerance() + v * t * dth;
    assert!(
        (p[0] - expected[0]).abs() < pos_tol && (p[1] - expected[1]).abs() < pos_tol,
        "{p:?} vs {expected:?} (tol {pos_tol})"
    );
}

#[test]
fn arc_is_exact_without_quantisation() {
    // Counts per turn so fine that quantisation vanishes: each period follows the arc exactly.
    let g = WheelGeometry {
        radius: 0.05,
        half_axle: 0.175,
        signs: [1.0, 1.0],
        counts_per_turn: 1e9,
    };
    let mut odo = Odometry::new(g, [0.0, 0.0, 0.0]);
    let (v, w, dt) = (1.0, 1.0, 0.1);
    let per_period = [
        (v + g.half_axle * w) / g.radius * dt,
        (v - g.half_axle * w) / g.radius * dt,
    ];
    let dn = per_period.map(|phi| (phi * 1e9 / TAU).round() as i32);
    for _ in 0..10 {
        odo.update(dn);
    }
    let expected = [1.0f64.sin(), 1.0 - 1.0f64.cos(), 1.0];
    for i in 0..3 {
        assert!(
            (odo.pose[i] - expected[i]).abs() < 1e-6,
            "{:?} vs {expected:?}",
            odo.pose
        );
    }
}

#[test]
fn increment_wraps() {
    assert_eq!(count_increment(i32::MAX, i32::MIN), 1);
    assert_eq!(count_increment(i32::MIN, i32::MAX), -1);
    assert_eq!(count_increment(-5, 7), 12);
}

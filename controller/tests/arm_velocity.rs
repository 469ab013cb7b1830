//! The arm law's desired joint rate qdot_rd + Lambda e_r is limited to each joint's rated speed
//! (`limits.arm_velocity`, the URDF's `velocity`): a large position error drives the joint at that
//! speed, not at Lambda times the error, and a small one leaves the paper's law exactly as it is.
#![cfg(feature = "sim")]

use controller::sim::scenario::Scenario;
use controller::{Config, Sensors, StepOutput};
use model::{arm7, paper};
use std::path::Path;

type PaperCtl = controller::controller_type!(f64, paper);

/// The paper's controller with joint 1's reference held at 0 rad and its rate limited to `limit`.
fn controller(limit: f64) -> PaperCtl {
    let mut c = Config::<f64, 2>::paper();
    c.reference.arm[0].amp = 0.0;
    c.reference.arm[0].bias = 0.0;
    c.limits.arm_velocity[0] = limit;
    PaperCtl::new(paper::Model::default(), c).expect("controller")
}

/// Period k (100 Hz) with joint 1 at `q1` moving towards 0 at 0.01 rad/s, joint 2 moving slowly (no
/// reading repeats to the bit, which the stuck-sensor checks would question).
fn sample(k: u32, q1: f64) -> Sensors<f64, 2> {
    let t = 0.01 * f64::from(k);
    Sensors {
        time: t,
        wheel_counts: [0, 0],
        arm_positions: [q1 + 0.01 * t * (-q1).signum(), 1e-4 * f64::from(k)],
    }
}

/// The outputs of 100 periods with joint 1 starting at q1.
fn run(limit: f64, q1: f64) -> Vec<StepOutput<f64, 2>> {
    let mut ctl = controller(limit);
    (0..100).map(|k| ctl.step(&sample(k, q1))).collect()
}

#[test]
fn a_large_arm_error_asks_for_the_rated_speed_only() {
    let lambda = Config::<f64, 2>::paper().gains.lambda[0];
    // 0.8 rad from its reference, Lambda e_r is 4 rad/s; the limit is 0.5 rad/s. The joint moves at
    // 0.01 rad/s towards the reference, so r = 0.5 - 0.01 once the rate filter has settled.
    let limited = run(0.5, -0.8);
    let unlimited = run(f64::INFINITY, -0.8);
    let last = |o: &[StepOutput<f64, 2>]| o.last().expect("outputs").telemetry;
    let (l, u) = (last(&limited), last(&unlimited));
    assert!(
        (l.r[0] - 0.49).abs() < 0.01,
        "limited r = {} (e_r = {})",
        l.r[0],
        l.e_r[0]
    );
    assert!(
        u.r[0] > 0.9 * lambda * 0.79,
        "unlimited r = {} (e_r = {})",
        u.r[0],
        u.e_r[0]
    );
    // The arm effort follows r: k5 r with the network's term, far smaller when limited.
    assert!(
        limited.last().expect("outputs").commands.arm_effort[0]
            < 0.5 * unlimited.last().expect("outputs").commands.arm_effort[0],
        "{l:?}\n{u:?}"
    );
}

#[test]
fn a_small_arm_error_leaves_the_law_unchanged_to_the_bit() {
    // 0.01 rad from the reference: Lambda e_r = 0.05 rad/s, well inside a 0.5 rad/s limit.
    assert_eq!(run(0.5, 0.01), run(f64::INFINITY, 0.01));
}

#[test]
fn a_rate_limit_that_is_not_positive_is_rejected() {
    for bad in [0.0, -1.0, f64::NAN] {
        let mut c = Config::<f64, 2>::paper();
        c.limits.arm_velocity[1] = bad;
        let e = match PaperCtl::new(paper::Model::default(), c) {
            Ok(_) => panic!("accepted arm_velocity {bad}"),
            Err(e) => e.to_string(),
        };
        assert!(e.contains("limits.arm_velocity"), "{e}");
    }
}

/// arm7 in closed loop with joint 1's reference 1.2 rad from where the joint starts (its reference's
/// bias), its URDF speed 2.1 rad/s. The law asks for at most that speed; the joint overshoots it while
/// the filtered rate estimate lags the light joint's first acceleration. Measured (2026-12-18): a
/// peak of 5.2 rad/s at 13 ms and at most 3.2 rad/s after 0.1 s, in both runs; without the limit
/// (Lambda e_r = 6 rad/s at the start) 14.4 and 6.5 rad/s. Both reach the reference.
#[test]
fn arm7_closes_a_large_arm_error_near_its_rated_speed() {
    let rest = "    - { amp: 0.0 }\n".repeat(6);
    let text = format!(
        "robot: arm7
duration: 2.0
plant_rate: 1000.0
controller_rate: 1000.0
log_rate: 1000.0
runs: [nn, computed_torque_nn]
start: {{ x: 0.0, y: 0.0, theta_deg: 0.0 }}
sensors: {{ encoder_ppr: 250000, quadrature: 4 }}
motor: {{ kind: ideal }}
reference:
  v: {{ bias: 1.0 }}
  arm:
    - {{ amp: 1.2, freq: 0.698, phase: 1.5707963267948966 }}
{rest}"
    );
    let path = Path::new("<arm7 velocity>");
    let s = Scenario::parse(&text, path).expect("scenario");
    let runs = controller::sim_run!(arm7, &s, path, None, &mut |_, _| {}).expect("runs");
    let limit = arm7::ARM_JOINTS[0].velocity;
    assert_eq!(limit, 2.1);
    for r in &runs {
        let speeds: Vec<(f64, f64)> = r
            .rows
            .windows(2)
            .map(|w| {
                (
                    w[1].t,
                    (w[1].arm()[0] - w[0].arm()[0]).abs() / (w[1].t - w[0].t),
                )
            })
            .collect();
        let peak = speeds.iter().map(|s| s.1).fold(0.0, f64::max);
        let late = speeds
            .iter()
            .filter(|s| s.0 > 0.1)
            .map(|s| s.1)
            .fold(0.0, f64::max);
        let name = &r.metrics.controller;
        assert!(peak < 7.0, "{name}: joint 1 at up to {peak} rad/s");
        assert!(
            late < 2.0 * limit,
            "{name}: joint 1 at {late} rad/s after 0.1 s"
        );
        let end = r.rows.last().expect("rows");
        assert!(
            (end.arm_reference()[0] - end.arm()[0]).abs() < 0.01,
            "{name}: joint 1 did not reach its reference: {end:?}"
        );
    }
}

//! Arm joints at their limits: the plant's end stops hold a joint at its URDF limit (position clamped,
//! rate into the stop removed, free to leave), and the controller drives back a joint whose finite,
//! rate-consistent reading lies slightly beyond its limits instead of stopping for good.
#![cfg(feature = "sim")]

use controller::sim::Plant;
use controller::{Config, Controller, FaultCode, Sensors};
use model::paper;
use nalgebra::SVector;

type PaperPlant = Plant<paper::Model<f64>, 5, 4, 4, 1>;

#[test]
fn an_end_stop_holds_the_joint_at_its_limit_and_lets_it_leave() {
    let upper = paper::ARM_JOINTS[0].upper;
    let mut q0 = SVector::<f64, 5>::zeros();
    q0[3] = upper - 0.05;
    let mut p = PaperPlant::new(paper::Model::default(), q0).expect("plant");
    // 5 N m on joint 1 of a 1 kg m^2 link reaches the stop within 0.2 s and keeps pressing.
    let push = SVector::<f64, 4>::from([0.0, 0.0, 5.0, 0.0]);
    let mut reached = false;
    for _ in 0..1000 {
        p.step(&push, 1e-3).expect("step");
        let s = p.state();
        assert!(s.q[3] <= upper, "joint beyond its stop: {}", s.q[3]);
        if s.q[3] == upper {
            reached = true;
            assert!(s.nu[2] <= 1e-12, "rate into the stop: {}", s.nu[2]);
        }
    }
    assert!(reached, "never reached the stop: {}", p.state().q[3]);
    assert_eq!(p.state().q[3], upper);
    let pull = SVector::<f64, 4>::from([0.0, 0.0, -5.0, 0.0]);
    for _ in 0..100 {
        p.step(&pull, 1e-3).expect("step");
    }
    assert!(
        p.state().q[3] < upper - 1e-3,
        "did not leave: {}",
        p.state().q[3]
    );
}

type PaperCtl = controller::controller_type!(f64, paper);

/// The paper's controller with joint 1 limited to [-1, 1] rad.
fn controller() -> PaperCtl {
    let mut c = Config::<f64, 2>::paper();
    c.limits.arm_position[0] = (-1.0, 1.0);
    c.reference.arm[0].amp = 0.0;
    Controller::new(paper::Model::default(), c).expect("controller")
}

/// A sample at period k with joint 1 at q1; joint 2 moves slowly, so that no reading repeats to the
/// bit (which the stuck-sensor residual would take for a stuck sensor under the law's effort).
fn sample(k: u32, q1: f64) -> Sensors<f64, 2> {
    Sensors {
        time: 0.01 * f64::from(k),
        wheel_counts: [0, 0],
        arm_positions: [q1, 1e-4 * f64::from(k)],
    }
}

#[test]
fn a_rate_consistent_reading_slightly_beyond_the_limits_is_driven_back() {
    let mut ctl = controller();
    let margin = ctl.config().faults.arm_margin;
    let mut k = 0;
    for _ in 0..10 {
        ctl.step(&sample(k, 0.95));
        k += 1;
    }
    // The joint drifts out at 0.5 rad/s to 0.1 rad beyond the limit plus the margin, then starts back:
    // every sample is finite and consistent with the one before, so the law keeps running and pushes
    // the joint back towards its reference (0 rad), inside the range.
    let mut q = 0.95;
    while q < 1.0 + margin + 0.1 {
        q += 0.005;
        ctl.step(&sample(k, q));
        k += 1;
    }
    for _ in 0..20 {
        q -= 0.001;
        let out = ctl.step(&sample(k, q));
        k += 1;
        assert!(q > 1.0 + margin);
        assert_eq!(out.fault, FaultCode::None, "q = {q}: {out:?}");
        assert!(out.commands.arm_effort[0] < 0.0, "{:?}", out.commands);
    }
}

#[test]
fn a_reading_that_jumps_beyond_the_limits_or_lies_far_out_is_not_trusted() {
    let mut ctl = controller();
    let f = ctl.config().faults;
    let mut k = 0;
    for _ in 0..10 {
        ctl.step(&sample(k, 0.95));
        k += 1;
    }
    // A jump of 0.5 rad in one period (the paper's arm_speed bound is 20 rad/s x 1.5 x 10 ms = 0.3 rad).
    let out = ctl.step(&sample(k, 1.45));
    k += 1;
    assert_eq!(out.fault, FaultCode::ArmOutOfLimits);
    // Far beyond the limit plus margin plus band: never trusted, however steady.
    let far = 1.0 + f.arm_margin + f.arm_recover_band + 0.05;
    let mut last = None;
    for _ in 0..40 {
        let out = ctl.step(&sample(k, far + 1e-4 * f64::from(k)));
        k += 1;
        assert_eq!(out.fault, FaultCode::ArmOutOfLimits);
        last = Some(out);
    }
    // After the hold time, the safe command: zero wheel duty.
    assert_eq!(last.expect("steps").commands.wheel_duty, [0.0; 2]);
}

/// Joint 1 runs at 1 rad/s (five times `faults.arm_stale_speed`) from 0.9 rad to `stop` and its reading
/// then stays there, to the bit, for 50 periods, with the reference of joint 1 at `target`; the codes of
/// the samples from the arrival on.
fn run_into(stop: f64, upper: f64, target: f64) -> Vec<FaultCode> {
    let mut c = Config::<f64, 2>::paper();
    c.limits.arm_position[0] = (-upper, upper);
    c.reference.arm[0].amp = 0.0;
    c.reference.arm[0].bias = target;
    let mut ctl: PaperCtl = Controller::new(paper::Model::default(), c).expect("controller");
    let mut k = 0;
    let mut q = 0.9;
    for _ in 0..10 {
        ctl.step(&sample(k, q));
        k += 1;
    }
    while q < stop {
        q = (q + 0.01).min(stop);
        ctl.step(&sample(k, q));
        k += 1;
    }
    (0..50)
        .map(|_| {
            let out = ctl.step(&sample(k, stop));
            k += 1;
            out.fault
        })
        .collect()
}

#[test]
fn a_joint_that_runs_into_its_stop_is_not_a_stuck_sensor() {
    // On its upper limit, pushed outwards by the law (reference beyond the limit): the end stop holds
    // it, neither the rate check nor the residual may call the sensor stuck.
    let held = run_into(1.0, 1.0, 1.5);
    assert!(
        held.iter().all(|c| *c == FaultCode::None),
        "held by its stop: {held:?}"
    );
    // The same reading mid-range (limit at 2 rad): a joint at 1 rad/s does not stop within a period.
    let mid = run_into(1.0, 2.0, 1.5);
    assert_eq!(mid[0], FaultCode::ArmStale, "mid-range: {mid:?}");
    // On the limit but pulled inwards (reference at 0 rad): the joint would leave its stop, so a
    // reading that stays there is a stuck sensor, found by the residual.
    let pulled = run_into(1.0, 1.0, 0.0);
    assert!(
        pulled.contains(&FaultCode::ArmStale),
        "pulled off its stop: {pulled:?}"
    );
}

//! Every generated robot in the controller and the simulator: construction from the robot's own
//! joints, the dimension checks, the default scenario's closed loop (short horizon; the 100 s
//! acceptance runs are `#[ignore]`d for release builds), and the parameter lookup by name.
#![cfg(feature = "sim")]

use controller::sim::metrics::Metrics;
use controller::sim::run;
use controller::sim::scenario::Scenario;
use controller::{Config, Controller, Error};
use model::{arm7, big13, offset_base, paper};
use std::path::Path;

/// The default scenario of `robot` over `duration` seconds (with the scenario's `seed`, 1 unless
/// given), every run's metrics and its log rows.
macro_rules! default_run {
    ($m:ident, $duration:expr) => {{ default_run!($m, $duration, 1) }};
    ($m:ident, $duration:expr, $seed:expr) => {{
        let mut s = Scenario::default_for($m::NAME).unwrap_or_else(|e| panic!("{e}"));
        s.duration = $duration;
        s.seed = $seed;
        let p = Path::new("default");
        controller::sim_run!($m, &s, p, None, &mut |_, _| {}).unwrap_or_else(|e| panic!("{e}"))
    }};
}

fn get<'a>(runs: &'a [run::RunResult], label: &str) -> &'a Metrics {
    &runs
        .iter()
        .find(|r| r.metrics.controller == label)
        .unwrap_or_else(|| panic!("no run {label}"))
        .metrics
}

fn get_all(runs: &[run::RunResult]) -> impl Iterator<Item = &Metrics> {
    runs.iter().map(|r| &r.metrics)
}

/// Reference amplitudes of `Config::for_arm`: centred in the URDF range, inside its middle half and
/// below half the velocity limit; the position, effort and rate limits are the URDF's.
#[test]
fn references_fit_the_urdf_limits() {
    fn check<const NA: usize>(joints: &[model::ArmJoint; NA]) {
        let c = Config::<f64, NA>::for_arm(joints);
        for (j, (a, r)) in joints.iter().zip(c.reference.arm.iter()).enumerate() {
            let lo = r.bias - r.amp;
            let hi = r.bias + r.amp;
            if a.lower.is_finite() {
                let quarter = 0.25 * (a.upper - a.lower);
                assert!(lo >= a.lower + quarter - 1e-12, "{}: {lo}", a.name);
                assert!(hi <= a.upper - quarter + 1e-12, "{}: {hi}", a.name);
                assert_eq!(c.limits.arm_position[j], (a.lower, a.upper));
            }
            if a.velocity.is_finite() {
                assert!(r.amp * r.freq <= 0.5 * a.velocity + 1e-12, "{}", a.name);
                assert_eq!(c.limits.arm_velocity[j], a.velocity, "{}", a.name);
            } else {
                assert_eq!(c.limits.arm_velocity[j], f64::INFINITY, "{}", a.name);
            }
            if a.effort.is_finite() {
                assert_eq!(c.limits.arm_effort[j], a.effort);
            }
            assert!(r.amp > 0.0);
        }
        assert!(c.validate().is_ok());
        assert!(c.gravity_feedforward);
    }
    check(&arm7::ARM_JOINTS);
    check(&big13::ARM_JOINTS);
    check(&offset_base::ARM_JOINTS);
    check(&paper::ARM_JOINTS);
}

/// The wheels' URDF effort bounds the controller's wheel torque (`Config::for_robot`, and the
/// scenario configuration whatever the motor) and is the ideal motor's stall torque in the simulator;
/// a robot whose URDF rates no wheel keeps the motor's limit (the paper's 2000 N m ideal source).
#[test]
fn the_urdf_wheel_effort_is_the_wheel_torque_limit() {
    assert_eq!(arm7::WHEEL_JOINTS.map(|w| w.effort), [8.0, 8.0]);
    // The paper's motor gives 1.4 N m at the wheel: below arm7's rating, so for_robot keeps it.
    let paper_default = Config::<f64, 2>::paper().limits.wheel_torque;
    let c = Config::<f64, { arm7::NA }>::for_robot(&arm7::Model::default()).unwrap();
    assert_eq!(c.limits.wheel_torque, paper_default.min(8.0));
    let rated = |effort: [f64; 2]| {
        let mut w = arm7::WHEEL_JOINTS;
        w[0].effort = effort[0];
        w[1].effort = effort[1];
        Config::<f64, 2>::paper()
            .with_wheel_efforts(&w)
            .limits
            .wheel_torque
    };
    assert_eq!(rated([0.5, f64::INFINITY]), 0.5);
    assert_eq!(rated([0.9, 0.7]), 0.7);
    assert_eq!(rated([f64::INFINITY; 2]), paper_default);
    for motor in ["ideal", "paper"] {
        let mut s = Scenario::default_for("arm7").unwrap();
        s.motor.kind = Some(motor.into());
        let c =
            run::config::<_, { arm7::NQ }, { arm7::NV }, { arm7::NU }, { arm7::NC }, { arm7::NA }>(
                &s,
                controller::Mode::Feedback,
                &arm7::Model::default(),
            )
            .unwrap();
        let expected = if motor == "ideal" {
            8.0
        } else {
            paper_default.min(8.0)
        };
        assert_eq!(c.limits.wheel_torque, expected, "{motor}");
    }
    let s = Scenario::default_for("arm7").unwrap();
    assert_eq!(run::motor(&s, &arm7::WHEEL_JOINTS).stall_torque(), 8.0);
    let s = Scenario::default_for("big13").unwrap();
    assert_eq!(run::motor(&s, &big13::WHEEL_JOINTS).stall_torque(), 2000.0);
}

/// Every robot builds a controller in f64 from its own joints, 10 arm joints included.
#[test]
fn every_robot_builds_a_controller() {
    macro_rules! builds {
        ($m:ident) => {{
            let c = Config::<f64, { $m::NA }>::for_arm(&$m::ARM_JOINTS);
            let ctl = <controller::controller_type!(f64, $m)>::new($m::Model::default(), c);
            assert!(ctl.is_ok(), "{}: {:?}", $m::NAME, ctl.err());
        }};
    }
    builds!(arm7);
    builds!(big13);
    builds!(offset_base);
    builds!(paper);
    assert_eq!(big13::NA, 10);
}

/// A configuration of another size than the model fails at construction, naming the dimensions.
#[test]
fn a_configuration_of_another_size_is_rejected() {
    let r = Controller::<
        f64,
        arm7::Model<f64>,
        { arm7::NQ },
        { arm7::NV },
        { arm7::NU },
        { arm7::NC },
        6,
        96,
        48,
    >::new(arm7::Model::default(), Config::<f64, 6>::paper());
    let e = r.expect_err("dimension mismatch accepted");
    assert!(matches!(e, Error::Dimensions { na: 6, nq: 10, .. }), "{e}");
    // A configuration sized from a model of another arm is refused too.
    let e =
        Config::<f64, 6>::for_robot(&arm7::Model::default()).expect_err("size mismatch accepted");
    assert!(matches!(e, Error::Dimensions { na: 6, nq: 10, .. }), "{e}");
    let s = Scenario::default_for("arm7").expect("default scenario");
    let e = run::base_config::<_, { arm7::NQ }, { arm7::NV }, { arm7::NU }, { arm7::NC }, 6>(
        &s,
        &arm7::Model::default(),
    )
    .expect_err("size mismatch accepted");
    assert!(e.to_string().contains("robot 'arm7' (7 arm joints)"), "{e}");
}

/// Parameters by name: a symbolic robot's plant is perturbed through `Params::NAMES`; a numeric
/// robot refuses any perturbation with a clear error; an unknown name is an error naming it.
#[test]
fn parameters_by_name_for_symbolic_and_numeric_robots() {
    let p = Path::new("s.yaml");
    let s = Scenario::parse("robot: offset_base\nplant: { mass_scale: 2.0 }\n", p).expect("parses");
    let (nominal, plant) = controller::sim_models!(offset_base, &s, p).expect("models");
    let (pn, pp) = (nominal.params(), plant.params());
    let mut scaled = 0;
    for name in offset_base::Params::<f64>::NAMES {
        let (a, b) = (pn.get(name).expect("field"), pp.get(name).expect("field"));
        if name.starts_with("m_") {
            assert_eq!(b, 2.0 * a, "{name}");
            scaled += 1;
        } else {
            assert_eq!(a, b, "{name}");
        }
    }
    assert!(scaled >= 3);
    let s = Scenario::parse("robot: offset_base\nparams: { m_nothing: 1.0 }\n", p).expect("parses");
    let e = controller::sim_models!(offset_base, &s, p)
        .expect_err("unknown name")
        .to_string();
    assert!(
        e.contains("s.yaml: params.m_nothing: robot 'offset_base' has no parameter"),
        "{e}"
    );
    let s = Scenario::parse("robot: arm7\nplant: { inertia_scale: 0.7 }\n", p).expect("parses");
    let e = controller::sim_models!(arm7, &s, p)
        .expect_err("numeric robot perturbed")
        .to_string();
    assert!(e.contains("numeric parameters"), "{e}");
}

/// The default scenario's closed loop on every robot over a short horizon: both controllers run
/// without a fault after the start-up (`Starting` and two `Recovering` samples), keep the rolling constraint, and the arm follows its
/// reference to within a tenth of the largest reference amplitude by the end.
#[test]
fn default_scenario_runs_without_faults_on_every_robot() {
    macro_rules! short {
        ($m:ident, $t:expr) => {{
            let runs = default_run!($m, $t);
            let amp = Config::<f64, { $m::NA }>::for_arm(&$m::ARM_JOINTS)
                .reference
                .arm
                .iter()
                .fold(0.0_f64, |a, r| a.max(r.amp));
            for label in ["feedback", "nn", "computed_torque", "computed_torque_nn"] {
                let m = get(&runs, label);
                assert_eq!(
                    (m.startup_steps, m.fault_steps),
                    (3, 0),
                    "{} {label}: {m:?}",
                    $m::NAME
                );
                assert!(
                    m.max_constraint_residual < 1e-6,
                    "{} {label}: {m:?}",
                    $m::NAME
                );
                assert!(
                    m.rms_arm_second_half.is_finite()
                        && m.rms_arm_second_half < 0.1 * amp * ($m::NA as f64).sqrt(),
                    "{} {label}: {m:?}",
                    $m::NAME
                );
            }
        }};
    }
    let t = if cfg!(debug_assertions) { 10.0 } else { 20.0 };
    short!(arm7, t);
    short!(offset_base, t);
    short!(big13, t);
}

/// Acceptance on the 100 s default scenario with friction (issue's item for `cargo xtask sim --robot`):
/// the model-free NN controller (with the gravity feedforward both runs share) has a second-half RMS
/// position error at least 5x and an arm error at least 3x smaller than the feedback controller's, and
/// no run has a fault step after the start-up (the `Starting` sample and the two `Recovering` samples
/// after it, counted as `startup_steps`).
fn nn_beats_feedback(runs: &[run::RunResult], robot: &str) {
    let (fb, nn) = (get(runs, "feedback"), get(runs, "nn"));
    let pos = fb.rms_position_second_half / nn.rms_position_second_half;
    let arm = fb.rms_arm_second_half / nn.rms_arm_second_half;
    eprintln!("{robot}: position ratio {pos:.2}, arm ratio {arm:.2}");
    assert!(pos >= 5.0, "{robot}: position ratio {pos}");
    assert!(arm >= 3.0, "{robot}: arm ratio {arm}");
    for m in get_all(runs) {
        assert_eq!(
            (m.startup_steps, m.fault_steps),
            (3, 0),
            "{robot} {}",
            m.controller
        );
    }
}

/// The default seed and three others: the seed draws both networks' first layers, so the ratios
/// must not rest on one lucky draw.
const SEEDS: [u64; 4] = [1, 2, 3, 4];

#[test]
#[ignore = "100 s scenarios: run in release"]
fn nn_beats_feedback_on_arm7() {
    for seed in SEEDS {
        nn_beats_feedback(
            &default_run!(arm7, 100.0, seed),
            &format!("arm7 seed {seed}"),
        );
    }
}

#[test]
#[ignore = "100 s scenarios: run in release"]
fn nn_beats_feedback_on_big13() {
    for seed in SEEDS {
        nn_beats_feedback(
            &default_run!(big13, 100.0, seed),
            &format!("big13 seed {seed}"),
        );
    }
}

/// arm7 at its URDF wheel torque (8 N m; the default runs asked up to 170 N m of an unlimited
/// source): from (-5 m, -5 m) every controller's wheel torque stays at the rating (the ideal
/// source's back-EMF term adds at most 1e-5 of it while a wheel turns against the command) and
/// the computed-torque controllers converge like the others. Clamped wheel by wheel with the
/// kinematic law's whole vdot_c in the feedforward, both computed-torque runs spun in place with
/// the two wheels at opposite limits (second-half RMS position errors 5-12 m).
#[test]
#[ignore = "100 s scenarios: run in release"]
fn computed_torque_converges_at_the_urdf_wheel_torque_on_arm7() {
    let runs = default_run!(arm7, 100.0);
    for m in get_all(&runs) {
        assert!(
            m.peak_wheel_torque <= 8.0 * (1.0 + 1e-4),
            "{}: {}",
            m.controller,
            m.peak_wheel_torque
        );
        assert!(
            m.peak_wheel_torque >= 8.0 * (1.0 - 1e-3),
            "{}: the start-up saturates",
            m.controller
        );
    }
    for label in ["computed_torque", "computed_torque_nn"] {
        let m = get(&runs, label);
        assert!(
            m.max_position_error_second_half < 0.05 && m.rms_arm_second_half < 0.05,
            "{label}: {m:?}"
        );
    }
}

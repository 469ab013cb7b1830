//! Scenario-level checks: every scenario file loads, errors name file and key, runs are reproducible
//! byte for byte, the constraint holds along runs, and the NN controller stays bounded on the +-30 %
//! robustness plant.
#![cfg(feature = "sim")]

use controller::sim::output;
use controller::sim::scenario::Scenario;
use model::paper;
use std::path::{Path, PathBuf};

fn scenarios_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios")
}

fn load(name: &str) -> Scenario {
    let p = scenarios_dir().join(format!("{name}.yaml"));
    Scenario::load(&p).unwrap_or_else(|e| panic!("{e}"))
}

fn run_csv(s: &Scenario) -> (String, Vec<controller::sim::metrics::Metrics>) {
    let (nominal, plant) = controller::sim_models!(paper, s, Path::new("test")).expect("models");
    let runs = controller::run_robot!(
        run_scenario,
        paper,
        s,
        &nominal,
        &plant,
        None,
        &mut |_, _| {}
    )
    .expect("runs");
    (
        output::csv(&runs),
        runs.into_iter().map(|r| r.metrics).collect(),
    )
}

#[test]
fn every_scenario_file_loads_and_builds_its_models() {
    let mut n = 0;
    for entry in std::fs::read_dir(scenarios_dir()).expect("scenarios folder") {
        let p = entry.expect("entry").path();
        if p.extension().is_some_and(|x| x == "yaml") {
            let s = Scenario::load(&p).unwrap_or_else(|e| panic!("{e}"));
            controller::sim_models!(paper, &s, &p).unwrap_or_else(|e| panic!("{e}"));
            n += 1;
        }
    }
    assert!(n >= 6, "only {n} scenarios");
}

#[test]
fn bad_scenarios_name_file_key_and_problem() {
    let p = Path::new("bad.yaml");
    let cases = [
        ("duraton: 3", "unknown field"),
        ("runs: [fedback]", "runs[0]: unknown controller 'fedback'"),
        ("duration: -1", "duration: must be finite and positive"),
        ("friction: { a0: -0.2 }", "friction.a0"),
        ("plant_rate: 1000\ncontroller_rate: 300", "controller_rate"),
        ("motor: { kind: turbo }", "motor.kind"),
        ("runs: [nn, nn]", "label 'nn' is used twice"),
    ];
    for (text, want) in cases {
        let e = Scenario::parse(text, p).expect_err(text).to_string();
        assert!(e.starts_with("bad.yaml: "), "{e}");
        assert!(e.contains(want), "{text}: {e}");
    }
    let s = Scenario::parse("params: { iyy_wheel: 1.0 }", p).expect("parses");
    let e = controller::sim_models!(paper, &s, p)
        .expect_err("unknown parameter")
        .to_string();
    assert!(
        e.contains("bad.yaml: params.iyy_wheel: robot 'paper' has no parameter 'iyy_wheel'"),
        "{e}"
    );
}

/// A short noisy, disturbed, friction-laden run twice: identical CSV bytes; another seed: different.
#[test]
fn runs_are_reproducible_byte_for_byte() {
    let mut s = load("robustness");
    s.duration = 1.5;
    s.controller_rate = 100.0;
    s.log_rate = 100.0;
    let (a, ma) = run_csv(&s);
    let (b, mb) = run_csv(&s);
    assert_eq!(a, b);
    assert_eq!(ma, mb);
    assert!(a.lines().count() > 250, "{} lines", a.lines().count());
    s.seed += 1;
    let (c, _) = run_csv(&s);
    assert_ne!(a, c, "the seed changes nothing");
}

/// +-30 % masses and inertias, disturbances, friction, noise: the NN controller keeps bounded errors and
/// weights, A qdot = 0 holds to rounding, and no fault other than the start-up sample occurs.
#[test]
fn nn_controller_is_robust_to_thirty_percent_model_error() {
    let mut s = load("robustness");
    s.duration = 8.0;
    s.controller_rate = 200.0;
    s.plant_rate = 1000.0;
    s.start.x = 0.0;
    s.start.y = -0.2;
    let (_, metrics) = run_csv(&s);
    let nn = metrics
        .iter()
        .find(|m| m.controller == "nn")
        .expect("nn run");
    assert!(nn.max_position_error_second_half < 0.05, "{nn:?}");
    assert!(nn.max_arm_error_second_half < 0.05, "{nn:?}");
    assert!(
        nn.max_weight_norm_vehicle <= 50.0 + 1e-9 && nn.max_weight_norm_arm <= 50.0 + 1e-9,
        "{nn:?}"
    );
    assert!(
        nn.max_weight_norm_vehicle > 0.0,
        "the network did not learn"
    );
    // Start-up only: the first sample seeds the estimator, then `recovery_samples` sane samples pass.
    let startup = u64::from(
        controller::Config::<f64, 2>::paper()
            .faults
            .recovery_samples,
    );
    assert!(nn.fault_steps == 0 && nn.startup_steps <= startup, "{nn:?}");
    for m in &metrics {
        assert!(m.max_constraint_residual < 1e-12, "{m:?}");
        assert!(m.rms_position.is_finite() && m.peak_wheel_torque.is_finite());
    }
}

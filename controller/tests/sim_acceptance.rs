//! The paper scenarios behind the README's results, at full length (100 s); slow in debug builds, so ignored by default:
//! `cargo test --release -p controller --features sim --test sim_acceptance -- --ignored`.
#![cfg(feature = "sim")]

use controller::sim::metrics::Metrics;
use controller::sim::run;
use controller::sim::scenario::Scenario;
use model::paper;
use std::path::Path;

fn metrics(name: &str) -> Vec<Metrics> {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../scenarios")
        .join(format!("{name}.yaml"));
    let s = Scenario::load(&p).unwrap_or_else(|e| panic!("{e}"));
    let (nominal, plant) = controller::sim_models!(paper, &s, &p).unwrap_or_else(|e| panic!("{e}"));
    let runs = run::run_scenario::<
        _,
        { paper::NQ },
        { paper::NV },
        { paper::NU },
        { paper::NC },
        { paper::NA },
    >(&s, &nominal, &plant, None, &mut |_, _| {})
    .unwrap_or_else(|e| panic!("{e}"));
    runs.into_iter().map(|r| r.metrics).collect()
}

fn get<'a>(m: &'a [Metrics], label: &str) -> &'a Metrics {
    m.iter()
        .find(|r| r.controller == label)
        .unwrap_or_else(|| panic!("no run {label}"))
}

#[test]
#[ignore = "100 s scenarios: run in release"]
fn nn_beats_feedback_under_friction_on_the_consistent_robot() {
    let m = metrics("fig7_friction_nn");
    let (fb, nn) = (get(&m, "feedback"), get(&m, "nn"));
    let pos = fb.rms_position_second_half / nn.rms_position_second_half;
    let arm = fb.rms_arm_second_half / nn.rms_arm_second_half;
    assert!(pos >= 5.0, "position ratio {pos}");
    assert!(arm >= 3.0, "arm ratio {arm}");
    assert!(nn.max_weight_norm_vehicle <= 50.0 && nn.max_weight_norm_arm <= 50.0);
}

#[test]
#[ignore = "100 s scenarios: run in release"]
fn both_controllers_track_without_friction_and_as_printed_does_not() {
    for r in metrics("fig5_no_friction") {
        assert!(
            r.rms_position_second_half < 0.01 && r.rms_arm_second_half < 0.02,
            "{r:?}"
        );
    }
    for r in metrics("as_printed_friction") {
        assert!(
            r.rms_position_second_half > 0.1,
            "as printed unexpectedly tracks: {r:?}"
        );
    }
}

#[test]
#[ignore = "100 s scenarios: run in release"]
fn nn_tracks_the_thirty_percent_plant() {
    let m = metrics("robustness");
    let nn = get(&m, "nn");
    assert!(
        nn.rms_position_second_half < 0.01 && nn.max_position_error_second_half < 0.05,
        "{nn:?}"
    );
    assert!(nn.rms_arm_second_half < 0.01, "{nn:?}");
}

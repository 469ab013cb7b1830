//! The paper scenarios behind the README's results, at full length (100 s); slow in debug builds, so ignored by default:
//! `cargo test --release -p controller --features sim --test sim_acceptance -- --ignored`.
#![cfg(feature = "sim")]

use controller::sim::metrics::Metrics;
use controller::sim::scenario::Scenario;
use model::paper;
use std::path::Path;

fn metrics(name: &str) -> Vec<Metrics> {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../scenarios")
        .join(format!("{name}.yaml"));
    let s = Scenario::load(&p).unwrap_or_else(|e| panic!("{e}"));
    let (nominal, plant) = controller::sim_models!(paper, &s, &p).unwrap_or_else(|e| panic!("{e}"));
    let runs = controller::run_robot!(
        run_scenario,
        paper,
        &s,
        &nominal,
        &plant,
        None,
        &mut |_, _| {}
    )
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

/// One row of the README's results table: scenario, run label and the three second-half RMS
/// errors as printed (three significant digits).
struct Row {
    scenario: String,
    label: String,
    printed: [String; 3],
}

/// The first `backticked` word of a table cell.
fn ticked(cell: &str) -> Option<String> {
    let rest = cell.split_once('`')?.1;
    Some(rest.split_once('`')?.0.to_owned())
}

/// The rows of README.md's results table: `| \`scenario\` ... | \`label\` ... | pos | hdg | arm |`.
fn readme_rows() -> Vec<Row> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../README.md");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut rows = Vec::new();
    for line in text.lines().filter(|l| l.starts_with("| `")) {
        let cells: Vec<&str> = line.trim_matches('|').split('|').map(str::trim).collect();
        let (Some(scenario), Some(label)) =
            (ticked(cells[0]), cells.get(1).and_then(|c| ticked(c)))
        else {
            continue;
        };
        if cells.len() != 5 {
            continue;
        }
        let printed = [2, 3, 4].map(|k| cells[k].to_owned());
        rows.push(Row {
            scenario,
            label,
            printed,
        });
    }
    rows
}

/// Both numbers rounded to three significant digits agree.
fn same_to_three_digits(printed: &str, measured: f64) -> bool {
    let Ok(p) = printed.parse::<f64>() else {
        return false;
    };
    format!("{p:.2e}") == format!("{measured:.2e}")
}

/// Every figure of README.md's results table is what the simulator measures now, to the three
/// significant digits printed: the README cannot drift from the code.
#[test]
#[ignore = "100 s scenarios: run in release"]
fn readme_results_table_is_what_the_simulator_measures() {
    let rows = readme_rows();
    assert!(
        rows.len() >= 10,
        "README results table not found ({} rows)",
        rows.len()
    );
    let mut wrong = Vec::new();
    let mut cache: Vec<(String, Vec<Metrics>)> = Vec::new();
    for row in &rows {
        if !cache.iter().any(|(s, _)| *s == row.scenario) {
            cache.push((row.scenario.clone(), metrics(&row.scenario)));
        }
        let (_, runs) = cache
            .iter()
            .find(|(s, _)| *s == row.scenario)
            .expect("cached");
        let m = get(runs, &row.label);
        let measured = [
            m.rms_position_second_half,
            m.rms_heading_second_half,
            m.rms_arm_second_half,
        ];
        for (p, v) in row.printed.iter().zip(measured) {
            if !same_to_three_digits(p, v) {
                wrong.push(format!(
                    "{} / {}: README {p}, measured {v:.3e}",
                    row.scenario, row.label
                ));
            }
        }
    }
    assert!(
        wrong.is_empty(),
        "README.md disagrees with the simulator:\n{}",
        wrong.join("\n")
    );
}

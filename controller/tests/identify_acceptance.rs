//! The identification's acceptance runs behind docs/results.md, at full length, on the paper's robot
//! and the symbolic 7-DoF robot: slow in debug builds, so ignored by default:
//! `cargo test --release -p controller --features sim --test identify_acceptance -- --ignored --nocapture`.
//!
//! Each runs the excitation scenario (60 s), identifies the base parameters from its log (through the
//! CSV text), checks every well-conditioned one against the plant's true base parameters (computed
//! from the plant's parameters by the generated `standard_parameters` and `base_parameters`) and the
//! validation torque prediction, then runs the validation scenario's computed-torque controller with
//! the description's and with the fitted parameters on the same plant.
#![cfg(feature = "sim")]

use controller::sim::identify::log::{IdentLog, PlantTruth};
use controller::sim::identify::report::Report;
use controller::sim::identify::{Options, identify};
use controller::sim::metrics::Metrics;
use controller::sim::models::NominalParamsFile;
use controller::sim::output;
use controller::sim::scenario::Scenario;
use model::{arm7_sym, paper};
use std::path::{Path, PathBuf};

fn scenario_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../scenarios/{name}.yaml"))
}

fn load(name: &str) -> Scenario {
    Scenario::load(&scenario_path(name)).unwrap_or_else(|e| panic!("{e}"))
}

/// What each check prints and asserts for one robot.
fn check(report: &Report, beta_true: &[f64], tracking: (&Metrics, &Metrics), nn: &Metrics) {
    let mut well = 0;
    let mut worst: f64 = 0.0;
    for (b, t) in report.base_parameters.iter().zip(beta_true) {
        assert_eq!(b.truth, Some(*t), "{}", b.name);
        if b.well_conditioned {
            let err = (b.estimate - t).abs() / t.abs();
            assert!(err < 0.05, "{}: {} vs {t}", b.name, b.estimate);
            worst = worst.max(err);
            well += 1;
        }
    }
    let (urdf, fitted) = tracking;
    let true_motion = report
        .prediction_rms_rel_true_motion
        .expect("a simulated log has the truth");
    let ratio = |a: f64, b: f64| a / b;
    println!(
        "{}: {well} of {} base parameters well conditioned, worst error {:.3} %; condition number \
         {:.3e}; validation torque RMS {:.3} % (unfiltered {:.3} %; along the true motion, \
         unfiltered, {:.3} %)",
        report.robot,
        report.base_parameters.len(),
        100.0 * worst,
        report.condition_number,
        100.0 * report.prediction_rms_rel,
        100.0 * report.prediction_rms_rel_raw,
        100.0 * true_motion
    );
    for (label, m) in [("description", urdf), ("fitted", fitted), ("nn", nn)] {
        println!(
            "  {label:<12} position {:.3e} m, heading {:.3e} rad, arm {:.3e} rad",
            m.rms_position_second_half, m.rms_heading_second_half, m.rms_arm_second_half
        );
    }
    let rp = ratio(
        urdf.rms_position_second_half,
        fitted.rms_position_second_half,
    );
    let ra = ratio(urdf.rms_arm_second_half, fitted.rms_arm_second_half);
    println!("  fitted vs description: position {rp:.2}x, arm {ra:.2}x better");
    assert!(report.prediction_rms_rel < 0.02);
    // The applied torque itself, unfiltered, from the fitted parameters and the plant's motion.
    assert!(true_motion < 0.02);
    assert!(rp >= 3.0 && ra >= 3.0, "position {rp}, arm {ra}");
}

/// Runs `$excite` and `$validate` on robot module `$m`; returns nothing, asserts inside.
macro_rules! acceptance {
    ($m:ident, $excite:expr, $validate:expr) => {{
        let s = load($excite);
        let path = scenario_path($excite);
        let (nominal, plant) = controller::sim_models!($m, &s, &path).expect("models");
        let runs =
            controller::run_robot!(run_scenario, $m, &s, &nominal, &plant, None, &mut |_, _| {})
                .expect("excitation run");
        let csv = output::identification_csv(&runs[0].ident);
        let log = IdentLog::parse(&csv, Path::new("log.csv"), $m::NQ, $m::NU).expect("log");
        let named = |p: &$m::Params<f64>| {
            $m::Params::<f64>::NAMES
                .iter()
                .filter_map(|n| p.get(n).map(|v| (n.to_string(), v)))
                .collect::<std::collections::BTreeMap<_, _>>()
        };
        let truth = PlantTruth {
            params: NominalParamsFile {
                robot: s.robot.clone(),
                params: named(plant.params()),
            },
            friction: None,
        };
        let robot = controller::identification_model!($m, stringify!($m), named(nominal.params()));
        let report = identify::<_, { $m::NQ }, { $m::NV }, { $m::NU }, { $m::NC }>(
            &nominal,
            &robot,
            &log,
            Some(&truth),
            &Options::default(),
        )
        .expect("identify");
        let beta_true: Vec<f64> =
            $m::base_parameters(plant.params(), &$m::standard_parameters(plant.params()))
                .iter()
                .copied()
                .collect();
        let dir = tempfile::Builder::new()
            .prefix("wmm_identify_acc_")
            .tempdir()
            .expect("temp dir");
        let file = dir.path().join(format!("{}.yaml", stringify!($m)));
        output::write_atomic(&file, &report.params_yaml()).expect("write");
        let v = load($validate);
        let vpath = scenario_path($validate);
        let track = |s: &Scenario, variants: &[&str]| {
            let (nominal, plant) = controller::sim_models!($m, s, &vpath).expect("models");
            let names: Vec<String> = variants.iter().map(|v| v.to_string()).collect();
            controller::run_robot!(
                run_scenario,
                $m,
                s,
                &nominal,
                &plant,
                Some(&names),
                &mut |_, _| {}
            )
            .expect("validation run")
        };
        let urdf = track(&v, &["computed_torque", "nn"]);
        let mut vf = v.clone();
        vf.nominal_params_file = Some(file);
        let fitted = track(&vf, &["computed_torque"]);
        check(
            &report,
            &beta_true,
            (&urdf[0].metrics, &fitted[0].metrics),
            &urdf[1].metrics,
        );
    }};
}

#[test]
#[ignore = "60 s excitation and 100 s tracking runs: run in release"]
fn paper_robot_is_identified_and_tracks_better_with_the_fit() {
    acceptance!(paper, "identify_excitation", "identify_validation");
}

#[test]
#[ignore = "60 s excitation and 100 s tracking runs: run in release"]
fn seven_dof_robot_is_identified_and_tracks_better_with_the_fit() {
    acceptance!(
        arm7_sym,
        "identify_excitation_arm7_sym",
        "identify_validation_arm7_sym"
    );
}

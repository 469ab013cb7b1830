//! Identification end to end on a short log: the paper's robot on the `identify_excitation` plant
//! (+-30 % per link, quantised encoders, arm noise), 20 s instead of 60 s; the fit checked against the
//! plant's true base parameters, computed here from the plant's parameters by the generated
//! `standard_parameters` and `base_parameters` (not by the identification). Also: the fitted file is
//! what a scenario's `nominal_params_file` loads, and bad logs are errors naming line and column.
#![cfg(feature = "sim")]

use controller::sim::identify::log::{IdentLog, PlantTruth};
use controller::sim::identify::numeric::{Accessors, NumericModel};
use controller::sim::identify::{Options, identify};
use controller::sim::models::NominalParamsFile;
use controller::sim::output;
use controller::sim::scenario::Scenario;
use model::paper;
use std::collections::BTreeMap;
use std::path::Path;

fn scenario(seconds: f64) -> Scenario {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/identify_excitation.yaml");
    let mut s = Scenario::load(&p).unwrap_or_else(|e| panic!("{e}"));
    s.duration = seconds;
    s
}

fn named(p: &paper::Params<f64>) -> BTreeMap<String, f64> {
    paper::Params::<f64>::NAMES
        .iter()
        .filter_map(|n| p.get(n).map(|v| (n.to_string(), v)))
        .collect()
}

/// The log (through its CSV text, as `identify` reads it) and the plant's and controller's parameters.
fn simulate(s: &Scenario) -> (IdentLog, paper::Params<f64>, paper::Params<f64>) {
    let (nominal, plant) =
        controller::sim_models!(paper, s, Path::new("identify_excitation.yaml")).expect("models");
    let runs = controller::run_robot!(
        run_scenario,
        paper,
        s,
        &nominal,
        &plant,
        None,
        &mut |_, _| {}
    )
    .expect("run");
    let csv = output::identification_csv(&runs[0].ident);
    let log = IdentLog::parse(&csv, Path::new("log.csv"), paper::NQ, paper::NU).expect("log");
    (log, *plant.params(), *nominal.params())
}

#[test]
fn a_short_log_identifies_the_plant() {
    let s = scenario(20.0);
    let (log, plant, nominal) = simulate(&s);
    let truth = PlantTruth {
        params: NominalParamsFile {
            robot: "paper".into(),
            params: named(&plant),
        },
        friction: None,
    };
    let robot = controller::identification_model!(paper, "paper", named(&nominal));
    let model = paper::Model::new(nominal);
    let report = identify::<_, { paper::NQ }, { paper::NV }, { paper::NU }, { paper::NC }>(
        &model,
        &robot,
        &log,
        Some(&truth),
        &Options::default(),
    )
    .expect("identify");
    let beta_true = paper::base_parameters(&plant, &paper::standard_parameters(&plant));
    let beta_nominal = paper::base_parameters(&nominal, &paper::standard_parameters(&nominal));
    // The parameters the motion must excite: the vehicle's forward and yaw inertia, the arm's
    // gravity moment and the link inertias about their joints.
    for name in [
        "mr_base_link",
        "zzr_base_link",
        "zzr_link1",
        "mz_link2",
        "yy_link2",
    ] {
        let b = report
            .base_parameters
            .iter()
            .find(|b| b.name == name)
            .unwrap_or_else(|| panic!("no base parameter {name}"));
        assert!(b.well_conditioned, "{name} poorly conditioned: {b:?}");
    }
    let mut checked = 0;
    for (j, b) in report.base_parameters.iter().enumerate() {
        assert_eq!(b.truth, Some(beta_true[j]), "{}", b.name);
        if b.well_conditioned {
            let err = (b.estimate - beta_true[j]).abs() / beta_true[j].abs();
            assert!(
                err < 0.05,
                "{}: {} vs true {} ({err})",
                b.name,
                b.estimate,
                beta_true[j]
            );
            // The plant is not the nominal model: the fit moved towards the truth.
            let nominal_err = (beta_nominal[j] - beta_true[j]).abs() / beta_true[j].abs();
            assert!(
                err < nominal_err,
                "{}: {err} vs nominal {nominal_err}",
                b.name
            );
            checked += 1;
        }
    }
    assert!(checked >= 5);
    assert!(
        report.prediction_rms_rel < 0.02,
        "validation torque RMS {}",
        report.prediction_rms_rel
    );
    // The fitted file is what a scenario's nominal_params_file loads, and it carries the fit.
    let dir = tempfile::Builder::new()
        .prefix("wmm_identify_")
        .tempdir()
        .expect("temp dir");
    let file = dir.path().join("fitted.yaml");
    output::write_atomic(&file, &report.params_yaml()).expect("write");
    let mut s2 = scenario(1.0);
    s2.nominal_params_file = Some(file.clone());
    let (fitted, _) = controller::sim_models!(paper, &s2, Path::new("x.yaml")).expect("loads");
    let beta_fit = paper::base_parameters(
        fitted.params(),
        &paper::standard_parameters(fitted.params()),
    );
    for (j, b) in report.base_parameters.iter().enumerate() {
        assert!(
            (beta_fit[j] - b.estimate).abs() <= 1e-9 * b.estimate.abs().max(1e-6),
            "{}",
            b.name
        );
    }
}

/// The regressor found numerically from the dynamics alone spans what the generated one does: both
/// predict the validation torques alike.
#[test]
fn the_numeric_regressor_agrees_with_the_generated_one() {
    let (log, _, nominal) = simulate(&scenario(12.0));
    let opts = Options::default();
    let robot = controller::identification_model!(paper, "paper", named(&nominal));
    let model = paper::Model::new(nominal);
    let acc = Accessors {
        names: &paper::Params::<f64>::NAMES,
        field: paper::Params::<f64>::get_mut,
        make: paper::Model::new,
    };
    let numeric = NumericModel::<_, _, { paper::NQ }, { paper::NV }>::new::<
        { paper::NU },
        { paper::NC },
    >(acc, nominal, 40);
    assert_eq!(numeric.independent.len(), paper::NB);
    let nrobot = numeric.robot_model::<{ paper::NU }, { paper::NC }>("paper", named(&nominal));
    let run = |r| {
        identify::<_, { paper::NQ }, { paper::NV }, { paper::NU }, { paper::NC }>(
            &model, r, &log, None, &opts,
        )
        .expect("identify")
    };
    let (g, n) = (run(&robot), run(&nrobot));
    assert!((g.prediction_rms_rel - n.prediction_rms_rel).abs() < 1e-6 * g.prediction_rms_rel);
    assert!(
        g.base_parameters
            .iter()
            .all(|b| b.truth.is_none() && b.rel_error.is_none())
    );
}

#[test]
fn bad_logs_name_line_column_and_problem() {
    let header = output::identification_header(paper::NQ, paper::NU);
    let fields = header.trim_end().split(',').count();
    let row = |t: f64| {
        let mut v = vec![format!("{t}")];
        v.extend((1..fields).map(|_| "0".to_string()));
        v.join(",")
    };
    let good = format!("{header}{}\n{}\n{}\n", row(0.0), row(0.001), row(0.002));
    assert!(IdentLog::parse(&good, Path::new("a.csv"), paper::NQ, paper::NU).is_ok());
    let cases = [
        (
            good.replacen("q_meas2", "q_measX", 1),
            "a.csv:1:",
            "no column 'q_meas2'",
        ),
        (
            good.replace("\n0.001,0,", "\n0.001,zero,"),
            "a.csv:3:2:",
            "'zero' is not a finite number",
        ),
        (
            format!("{header}{}\n{}\n{}\n", row(0.0), row(0.001), row(0.005)),
            "a.csv:4:1:",
            "time step",
        ),
        (
            format!("{header}{}\n0.001,1\n", row(0.0)),
            "a.csv:3:",
            "2 fields",
        ),
        (String::new(), "a.csv:1:1:", "empty"),
    ];
    for (text, at, problem) in cases {
        let e = IdentLog::parse(&text, Path::new("a.csv"), paper::NQ, paper::NU)
            .expect_err("bad log")
            .to_string();
        assert!(e.starts_with(at) && e.contains(problem), "{e}");
    }
}

/// The perturbation scales each link's mass, centre of mass and inertia tensor by exactly 1.3 or 0.7
/// (one factor for the whole tensor), leaves the kinematic parameters alone, and repeats with its seed.
#[test]
fn the_perturbation_is_per_link_and_seeded() {
    let s = scenario(1.0);
    let (nominal, plant) = controller::sim_models!(paper, &s, Path::new("x.yaml")).expect("models");
    let (n, p) = (named(nominal.params()), named(plant.params()));
    assert_eq!(n["r"], p["r"]);
    let mut seen = std::collections::BTreeSet::new();
    for link in ["base_link", "wheel_r", "wheel_l", "link1", "link2"] {
        let ratio = |k: &str| p[&format!("{k}_{link}")] / n[&format!("{k}_{link}")];
        let m = ratio("m");
        assert!(
            (m - 1.3).abs() < 1e-12 || (m - 0.7).abs() < 1e-12,
            "{link}: {m}"
        );
        seen.insert((m * 10.0).round() as i64);
        let i = ratio("izz");
        for k in ["ixx", "iyy"] {
            assert!((ratio(k) - i).abs() < 1e-12, "{link} {k}");
        }
        assert!((i - 1.3).abs() < 1e-12 || (i - 0.7).abs() < 1e-12);
    }
    assert_eq!(seen.len(), 2, "both signs occur");
    let (_, again) = controller::sim_models!(paper, &s, Path::new("x.yaml")).expect("models");
    assert_eq!(again.params(), plant.params());
}

#[test]
fn bad_perturbations_and_parameter_files_name_file_key_and_problem() {
    let e = Scenario::parse(
        "plant: { perturbation: { fraction: 1.5 } }",
        Path::new("bad.yaml"),
    )
    .expect_err("fraction")
    .to_string();
    assert!(
        e.contains("bad.yaml: plant.perturbation.fraction: must be in [0, 1)"),
        "{e}"
    );
    let dir = tempfile::Builder::new()
        .prefix("wmm_identify_files_")
        .tempdir()
        .expect("temp dir");
    let cases = [
        (
            "other.yaml",
            "robot: arm7_sym\nparams: {}\n",
            "robot: the parameters are of robot 'arm7_sym'",
        ),
        (
            "unknown.yaml",
            "robot: paper\nparams: { m_bogus: 1.0 }\n",
            "params.m_bogus: robot 'paper' has no such parameter",
        ),
        ("broken.yaml", "robot: paper\nparams: [1, 2\n", "yaml:"),
    ];
    for (name, text, problem) in cases {
        let f = dir.path().join(name);
        std::fs::write(&f, text).expect("write");
        let mut s = scenario(1.0);
        s.nominal_params_file = Some(f.clone());
        let e = controller::sim_models!(paper, &s, Path::new("x.yaml"))
            .map(|_| ())
            .expect_err("bad file")
            .to_string();
        assert!(
            e.starts_with(&f.display().to_string()) && e.contains(problem),
            "{e}"
        );
    }
    let mut s = scenario(1.0);
    s.nominal_params_file = Some("missing.yaml".into());
    let e = controller::sim_models!(paper, &s, Path::new("scenarios/x.yaml"))
        .map(|_| ())
        .expect_err("missing")
        .to_string();
    assert!(e.starts_with("scenarios/missing.yaml: "), "{e}");
}

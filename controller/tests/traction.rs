//! The ground's grip as a limit of the computed-torque feedforward (`limits.traction_acceleration`,
//! mu g): its validation, the scenario key that sets it, and a closed loop where it binds.
#![cfg(feature = "sim")]

use controller::config::{Config, Mode};
use controller::sim::scenario::Scenario;
use model::paper;
use std::path::Path;

type PaperCtl = controller::controller_type!(f64, paper);

#[test]
fn a_grip_that_is_not_positive_is_rejected_and_none_is_accepted() {
    for bad in [0.0, -9.81, f64::NAN] {
        let mut c = Config::<f64, 2>::paper();
        c.limits.traction_acceleration = bad;
        let e = match PaperCtl::new(paper::Model::default(), c) {
            Ok(_) => panic!("accepted traction_acceleration {bad}"),
            Err(e) => e.to_string(),
        };
        assert!(e.contains("limits.traction_acceleration"), "{e}");
    }
    let mut c = Config::<f64, 2>::paper();
    c.limits.traction_acceleration = f64::INFINITY;
    assert!(PaperCtl::new(paper::Model::default(), c).is_ok());
}

/// The paper's robot from (-5 m, -5 m) under computed torque with an ideal 2000 N m wheel source: the
/// start-up transient's feedforward asks for far more than the grip. Scenario text for `grip`.
fn scenario(grip: &str) -> Scenario {
    let text = format!(
        "robot: paper
duration: 2.0
plant_rate: 1000.0
controller_rate: 1000.0
runs: [computed_torque]
start: {{ x: -5.0, y: -5.0, theta_deg: 0.0 }}
motor: {{ kind: ideal }}
controller: {{ {grip} }}
"
    );
    Scenario::parse(&text, Path::new("<traction>")).expect("scenario")
}

#[test]
fn the_scenario_key_sets_the_grip() {
    let model = paper::Model::default();
    let c = |s: &Scenario| {
        controller::sim::run::config::<_, 5, 4, 4, 1, 2>(s, Mode::ComputedTorque, &model)
            .expect("config")
    };
    assert_eq!(c(&scenario("")).limits.traction_acceleration, 9.81);
    assert_eq!(
        c(&scenario("traction_acceleration: 3.5"))
            .limits
            .traction_acceleration,
        3.5
    );
}

/// With the grip (mu g = 9.81 m/s^2 by default) the computed-torque run's peak wheel torque stays near
/// what the ground takes; without it (an infinite grip) the feedforward alone asks for several times
/// that (it reaches the 2000 N m source's limit). Plant and controller have the description's parameters,
/// so the bound per wheel is mu g Mbar_00 r / 2 with the generated model's Mbar_00 and r, read here
/// from the model (measured: a grip of 199 N m, peaks of 237 N m with it and 2000 N m without).
#[test]
fn the_feedforward_asks_no_more_than_the_grip_gives() {
    let run = |grip: &str| {
        let s = scenario(grip);
        let runs = controller::sim_run!(paper, &s, Path::new("<traction>"), None, &mut |_, _| {})
            .expect("run");
        runs[0].metrics.peak_wheel_torque
    };
    let model = paper::Model::default();
    let q = nalgebra::SVector::<f64, 5>::zeros();
    let m00 = model::Dynamics::reduced_mass_matrix(&model, &q)[(0, 0)];
    let r = model::Dynamics::wheel_radius(&model);
    let grip = 9.81 * m00 * r / 2.0;
    let bounded = run("");
    let unbounded = run("traction_acceleration: .inf");
    // The feedback terms (k4 e_c) come on top of the bounded feedforward: within twice the grip.
    assert!(
        bounded < 2.0 * grip,
        "peak {bounded} N m against a grip of {grip} N m"
    );
    assert!(
        unbounded > 2.0 * bounded,
        "without the grip {unbounded} N m, with it {bounded} N m"
    );
}

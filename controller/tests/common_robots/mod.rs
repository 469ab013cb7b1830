//! The scenario the fault tests run on the generated robots with numeric parameters (arm7: a 7-DoF
//! arm on the differential-drive base, 10 coordinates; big13: a torso, a 7-DoF arm and a 2-DoF head,
//! 13): the configuration of their default scenario with friction on every joint, ideal motors, fine
//! encoders, quiet arm sensors, the plant and the controller at 1 kHz, and both learning controllers
//! with the default scenario's network tuning.
#![allow(dead_code)]

/// The scenario text of `robot`: `duration` s logged at `log_rate` Hz from (`start`, `start`) with
/// heading 0 (-5 m: the start-up transient; 0: on the reference), networks and noise seeded by `seed`,
/// and the `faults` entries (one `  - { ... }` line each; none when empty).
pub fn robot_text(
    robot: &str,
    duration: f64,
    log_rate: f64,
    start: f64,
    seed: u64,
    faults: &str,
) -> String {
    let faults = if faults.is_empty() {
        " []\n".to_string()
    } else {
        format!("\n{faults}")
    };
    format!(
        "robot: {robot}
duration: {duration:?}
plant_rate: 1000.0
controller_rate: 1000.0
log_rate: {log_rate:?}
seed: {seed}
runs: [nn, computed_torque_nn]
start: {{ x: {start:?}, y: {start:?}, theta_deg: 0.0 }}
sensors: {{ encoder_ppr: 250000, quadrature: 4 }}
motor: {{ kind: ideal }}
friction: {{ a0: 0.2, a1: 0.02, a2: 0.01 }}
controller: {{ k6: 0.001, learning_rate: 10.0, vehicle_learning_rate: 50.0, w_max: 100.0 }}
faults:{faults}"
    )
}

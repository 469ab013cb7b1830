//! The simulator's reduced plant against a full-tree simulation in which the wheels are joints held by
//! rolling constraints (Lagrange multipliers, `tests::oracle`).
//!
//! Both sides integrate the paper robot with RK4 at the same step under the same constant torques, with
//! gravity on: the plant (`controller::sim::Plant` on the generated `model::paper`) integrates
//! qdot = S nu, Mbar nudot = Bbar tau - Cbar nu - Gbar; the oracle integrates q_f = (x, y, theta, phi_R,
//! phi_L, q_r) with M_f qdd_f + h_f = E tau + K^T lambda, K qdd_f + Kdot qd_f = 0, from its own CRBA, RNEA
//! and contact constraints. Wheel angles, pose and arm angles must agree.

use controller::sim::Plant;
use nalgebra::{DVector, SVector};
use std::collections::BTreeMap;
use std::path::Path;
use tests::oracle::Oracle;

/// The consistent-wheel variant of the paper robot used by the simulator scenarios.
fn overrides() -> BTreeMap<String, f64> {
    [
        ("iyy_wheel_r", 0.001),
        ("iyy_wheel_l", 0.001),
        ("ixx_wheel_r", 0.0005),
        ("ixx_wheel_l", 0.0005),
        ("izz_wheel_r", 0.0005),
        ("izz_wheel_l", 0.0005),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_string(), v))
    .collect()
}

fn full_rate(o: &Oracle, x: &DVector<f64>, tau: &[f64], n: usize) -> DVector<f64> {
    let (q, qd) = (
        x.rows(0, n).iter().copied().collect::<Vec<_>>(),
        x.rows(n, n).iter().copied().collect::<Vec<_>>(),
    );
    let qdd = o
        .constrained_acceleration_full(&q, &qd, tau)
        .expect("KKT system is regular");
    let mut out = DVector::zeros(2 * n);
    out.rows_mut(0, n).copy_from(&x.rows(n, n));
    out.rows_mut(n, n).copy_from(&qdd);
    out
}

#[test]
fn reduced_plant_matches_full_tree_with_rolling_constraints() {
    let yaml = Path::new(env!("CARGO_MANIFEST_DIR")).join("../model/robots/paper/robot.yaml");
    let robot = codegen::description::load(&yaml).expect("paper robot loads");
    let oracle = Oracle::with_params(&robot, &overrides());
    let params = model::paper::Params::<f64> {
        iyy_wheel_r: 0.001,
        iyy_wheel_l: 0.001,
        ixx_wheel_r: 0.0005,
        ixx_wheel_l: 0.0005,
        izz_wheel_r: 0.0005,
        izz_wheel_l: 0.0005,
        ..Default::default()
    };

    let q0 = [0.3, -0.2, 0.4, 0.5, -0.3];
    let nu0 = [0.5, 0.3, 0.8, -0.6];
    let tau = [0.3, -0.2, 0.1, 0.2];

    // Full-tree initial state from the oracle's own folding: qd_f = T(q) S(q) nu.
    let n = q0.len() + 2;
    let q_f0 = oracle.full_coords(&q0);
    let qd_f0 = oracle.fold(&q0) * oracle.s(&q0) * DVector::from_column_slice(&nu0);
    let mut x = DVector::zeros(2 * n);
    x.rows_mut(0, n)
        .copy_from(&DVector::from_column_slice(&q_f0));
    x.rows_mut(n, n).copy_from(&qd_f0);

    let mut plant =
        Plant::<_, 5, 4, 4, 1>::new(model::paper::Model::new(params), SVector::from(q0))
            .expect("dimensions");
    plant.set_velocity(SVector::from(nu0));
    let tau_v = SVector::from(tau);

    let dt = 1e-3;
    let mut worst = 0.0_f64;
    for _ in 0..400 {
        let k1 = full_rate(&oracle, &x, &tau, n);
        let k2 = full_rate(&oracle, &(&x + &k1 * (0.5 * dt)), &tau, n);
        let k3 = full_rate(&oracle, &(&x + &k2 * (0.5 * dt)), &tau, n);
        let k4 = full_rate(&oracle, &(&x + &k3 * dt), &tau, n);
        x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0);
        plant.step(&tau_v, dt).expect("plant integrates");
        let s = plant.state();
        // q_f = (x, y, theta, phi_R, phi_L, q_r) against the plant's (q, wheel angles).
        let reduced = [
            s.q[0],
            s.q[1],
            s.q[2],
            s.wheel_angles[0],
            s.wheel_angles[1],
            s.q[3],
            s.q[4],
        ];
        for (i, r) in reduced.iter().enumerate() {
            worst = worst.max((x[i] - r).abs());
        }
    }
    // Both runs moved: the arm swung and the base turned.
    assert!(
        (x[2] - q0[2]).abs() > 0.05 && (x[5] - q0[3]).abs() > 0.1,
        "state barely moved: {x}"
    );
    assert!(
        worst < 1e-6,
        "full tree and reduced plant differ by {worst:e}"
    );
}

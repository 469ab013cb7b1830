//! Self-checks of the numeric oracle against closed forms and against its own independent algorithms.
//!
//! Closed forms (written here, not taken from the oracle): the classic differential-drive M, A, S, B_v and the
//! wheel folding T of docs/design.md; Spong's planar two-link M, C, G. Consistency: CRBA versus the Jacobian route,
//! RNEA versus the Christoffel route, conservation of energy and momentum, and the reduced model versus the
//! Lagrange-multiplier full tree. Each test prints the worst error it measured (`--nocapture`).

use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;
use std::collections::BTreeMap;
use tests::oracle::Oracle;
use tests::oracle::christoffel::directional;
use tests::oracle::fixtures::{DiffDrive, TwoLink, diff_drive, spatial_arm, two_link_on_base};

/// Relative Frobenius error |a - b| / max(|b|, 1).
fn rel(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    (a - b).norm() / b.norm().max(1.0)
}

fn relv(a: &DVector<f64>, b: &DVector<f64>) -> f64 {
    (a - b).norm() / b.norm().max(1.0)
}

fn mat(rows: usize, cols: usize, data: &[f64]) -> DMatrix<f64> {
    DMatrix::from_row_slice(rows, cols, data)
}

fn cases(n: u32) -> ProptestConfig {
    ProptestConfig {
        cases: n,
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

/// A deterministic state generator for the long-running tests (splitmix64).
struct Rng(u64);

impl Rng {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        lo + (hi - lo) * (z >> 11) as f64 / (1u64 << 53) as f64
    }

    fn vec(&mut self, n: usize, scale: f64) -> Vec<f64> {
        (0..n).map(|_| self.uniform(-scale, scale)).collect()
    }
}

/// The classic differential-drive model of docs/design.md (Fierro and Lewis): total mass m, inertia I about the
/// reference point, and the wheel-spin terms 2 I_w / r^2 [[c^2, sc, 0], [sc, s^2, 0], [0, 0, l^2]].
fn classic_m(p: &DiffDrive, theta: f64) -> DMatrix<f64> {
    let (s, c) = theta.sin_cos();
    let m = p.m_base + 2.0 * p.m_wheel;
    let i = p.i_base
        + p.m_base * p.d.powi(2)
        + 2.0 * (p.i_transverse + p.m_wheel * (p.d.powi(2) + p.l.powi(2)));
    let w = 2.0 * p.i_spin / p.r.powi(2);
    let (md_s, md_c) = (m * p.d * s, m * p.d * c);
    mat(
        3,
        3,
        &[
            m + w * c * c,
            w * s * c,
            md_s,
            w * s * c,
            m + w * s * s,
            -md_c,
            md_s,
            -md_c,
            i + w * p.l.powi(2),
        ],
    )
}

proptest! {
    #![proptest_config(cases(64))]

    /// The classic M (with and without wheel-spin inertia, massless and massive wheels), A, S and B_v.
    #[test]
    fn diffdrive_reproduces_classic_model(theta in -4.0..4.0f64, x in -5.0..5.0f64, y in -5.0..5.0f64,
                                          spin in prop::bool::ANY, m_wheel in prop_oneof![Just(0.0), 0.1..2.0f64]) {
        let p = DiffDrive { i_spin: if spin { 0.3 } else { 0.0 }, m_wheel, ..DiffDrive::default() };
        let o = Oracle::new(&diff_drive(&p));
        let q = [x, y, theta];
        let (s, c) = theta.sin_cos();
        let e_m = rel(&o.m(&q), &classic_m(&p, theta));
        let e_a = rel(&o.a(&q), &mat(1, 3, &[-s, c, -p.d]));
        let e_s = rel(&o.s(&q), &mat(3, 2, &[c, -p.d * s, s, p.d * c, 0.0, 1.0]));
        let b_v = mat(3, 2, &[c, c, s, s, p.l, -p.l]) / p.r;
        let e_b = rel(&o.b(&q), &b_v);
        prop_assert!(e_m < 1e-13 && e_a < 1e-14 && e_s < 1e-14 && e_b < 1e-14, "M {e_m:e} A {e_a:e} S {e_s:e} B {e_b:e}");
    }

    /// T, A and S for an axle behind and beside the reference point, with the left axis along -y: docs/design.md's
    /// phidot_R = s_R (v + l omega) / r, phidot_L = s_L (v - l omega) / r, v = xd c + yd s - a_y thetad,
    /// A = [-s, c, a_x], S_v = [[c, a_y c + a_x s], [s, a_y s - a_x c], [0, 1]]; B flips the left column.
    #[test]
    fn folding_matches_design_closed_forms(theta in -4.0..4.0f64, neg in prop::bool::ANY,
                                           a_y in -0.2..0.2f64, d in -0.3..0.3f64) {
        let p = DiffDrive { a_y, d, left_axis_negative: neg, ..DiffDrive::default() };
        let o = Oracle::new(&diff_drive(&p));
        let (s, c) = theta.sin_cos();
        let (ax, l, r) = (-d, p.l, p.r);
        let s_l = if neg { -1.0 } else { 1.0 };
        let t = mat(5, 3, &[
            1.0, 0.0, 0.0,
            0.0, 1.0, 0.0,
            0.0, 0.0, 1.0,
            c / r, s / r, (l - a_y) / r,
            s_l * c / r, s_l * s / r, s_l * (-l - a_y) / r,
        ]);
        let q = [0.3, -0.2, theta];
        let e_t = rel(&o.fold(&q), &t);
        let e_a = rel(&o.a(&q), &mat(1, 3, &[-s, c, ax]));
        let s_v = mat(3, 2, &[c, a_y * c + ax * s, s, a_y * s - ax * c, 0.0, 1.0]);
        let e_s = rel(&o.s(&q), &s_v);
        let b = t.rows(3, 2).transpose();
        let e_b = rel(&o.b(&q), &b.into_owned());
        let g = o.geometry();
        prop_assert!((g.axle_offset[0] - ax).abs() < 1e-15 && (g.axle_offset[1] - a_y).abs() < 1e-15);
        prop_assert!(g.wheel_signs == [1.0, s_l] && (g.axle_half_length - l).abs() < 1e-15);
        prop_assert!(e_t < 1e-14 && e_a < 1e-14 && e_s < 1e-14 && e_b < 1e-14, "T {e_t:e} A {e_a:e} S {e_s:e} B {e_b:e}");
    }

    /// Spong, Hutchinson and Vidyasagar (ch. 7): the planar two-link arm block of M_f, C_f (base at rest), G_f.
    #[test]
    fn two_link_reproduces_spong(q1 in -3.0..3.0f64, q2 in -3.0..3.0f64, qd1 in -2.0..2.0f64, qd2 in -2.0..2.0f64,
                                 theta in -3.0..3.0f64) {
        let arm = TwoLink { m: [1.3, 0.8], l: [0.5, 0.4], lc: [0.22, 0.17], i: [0.05, 0.03], mount: [0.05, 0.0, 0.3] };
        let robot = two_link_on_base(&DiffDrive::default(), &arm);
        let g = robot.gravity;
        let o = Oracle::new(&robot);
        let q_f = [0.4, -1.0, theta, 0.7, -0.2, q1, q2];
        let qd_f = [0.0, 0.0, 0.0, 0.0, 0.0, qd1, qd2];
        let ([m1, m2], [l1, _], [lc1, lc2], [i1, i2]) = (arm.m, arm.l, arm.lc, arm.i);
        let c2 = q2.cos();
        let m11 = m1 * lc1 * lc1 + m2 * (l1 * l1 + lc2 * lc2 + 2.0 * l1 * lc2 * c2) + i1 + i2;
        let m12 = m2 * (lc2 * lc2 + l1 * lc2 * c2) + i2;
        let m22 = m2 * lc2 * lc2 + i2;
        let h = -m2 * l1 * lc2 * q2.sin();
        let c_spong = mat(2, 2, &[h * qd2, h * (qd1 + qd2), -h * qd1, 0.0]);
        let g1 = (m1 * lc1 + m2 * l1) * g * q1.cos() + m2 * lc2 * g * (q1 + q2).cos();
        let g2 = m2 * lc2 * g * (q1 + q2).cos();
        let m_arm = o.mass_full(&q_f).view((5, 5), (2, 2)).into_owned();
        let c_arm = o.coriolis_full(&q_f, &qd_f).view((5, 5), (2, 2)).into_owned();
        let g_f = o.gravity_full(&q_f);
        let e_m = rel(&m_arm, &mat(2, 2, &[m11, m12, m12, m22]));
        let e_c = rel(&c_arm, &c_spong);
        let e_g = relv(&g_f.rows(5, 2).into_owned(), &DVector::from_column_slice(&[g1, g2]));
        // Gravity does no work on planar base motion or on wheel spin.
        let e_g0 = g_f.rows(0, 5).norm();
        prop_assert!(e_m < 1e-13 && e_c < 1e-10 && e_g < 1e-13 && e_g0 < 1e-12, "M {e_m:e} C {e_c:e} G {e_g:e} {e_g0:e}");
    }
}

proptest! {
    #![proptest_config(cases(48))]

    /// Two independent mass-matrix algorithms agree; M_f is symmetric positive definite; RNEA is M_f-linear
    /// in qdd; and RNEA's bias minus gravity equals the Christoffel C_f qd from finite differences of M_f.
    #[test]
    fn rnea_crba_christoffel_agree(seed in any::<u64>()) {
        let o = Oracle::new(&spatial_arm());
        let mut rng = Rng(seed);
        let n = o.nq() + 2;
        let (q, qd, qdd) = (rng.vec(n, 3.0), rng.vec(n, 2.0), rng.vec(n, 2.0));
        let m = o.mass_full(&q);
        let e_jac = rel(&m, &o.mass_full_by_jacobians(&q));
        prop_assert!(m.clone().cholesky().is_some(), "M_f not positive definite");
        let e_sym = rel(&m, &m.transpose());
        let lin = o.inverse_dynamics_full(&q, &qd, &qdd) - o.bias_full(&q, &qd);
        let e_lin = relv(&lin, &(&m * DVector::from_column_slice(&qdd)));
        let coriolis = o.bias_full(&q, &qd) - o.gravity_full(&q);
        let christoffel = o.coriolis_full(&q, &qd) * DVector::from_column_slice(&qd);
        let e_chr = relv(&coriolis, &christoffel);
        prop_assert!(e_jac < 1e-13 && e_sym == 0.0 && e_lin < 1e-13 && e_chr < 1e-8,
                     "jacobian {e_jac:e} sym {e_sym:e} linear {e_lin:e} christoffel {e_chr:e}");
    }
}

/// The exact yaw derivatives of T and S (premise: they depend on q only through theta, as a first harmonic)
/// agree with generic extrapolated finite differences along directions that move every coordinate.
#[test]
fn yaw_derivatives_match_finite_differences() {
    let o = Oracle::new(&spatial_arm());
    let mut rng = Rng(3);
    let mut worst = 0.0f64;
    for _ in 0..32 {
        let (q, qd, nu) = (
            rng.vec(o.nq(), 3.0),
            rng.vec(o.nq(), 2.0),
            rng.vec(o.nv(), 2.0),
        );
        worst = worst.max(rel(&o.fold_dot(&q, &qd), &o.fold_dot_fd(&q, &qd)));
        worst = worst.max(rel(&o.s_dot(&q, &nu), &o.s_dot_fd(&q, &nu)));
    }
    eprintln!("yaw derivative vs finite differences {worst:e}");
    assert!(worst < 1e-11, "{worst:e}");
}

/// With neither input nor gravity the full tree conserves kinetic energy 1/2 qd^T M_f qd and the momenta of
/// the cyclic coordinates x and y; RK4 with dt = 4e-3 over 2 s from random states.
#[test]
fn free_full_tree_conserves_energy() {
    let mut robot = spatial_arm();
    robot.gravity = 0.0;
    let o = Oracle::new(&robot);
    let n = o.nq() + 2;
    let mut ws = o.workspace();
    let mut mass = DMatrix::zeros(n, n);
    let mut bias = DVector::zeros(n);
    let mut accel = |q: &DVector<f64>, qd: &DVector<f64>| {
        o.mass_full_into(q.as_slice(), &mut ws, &mut mass);
        o.bias_full_into(q.as_slice(), qd.as_slice(), &mut ws, &mut bias);
        mass.clone()
            .cholesky()
            .expect("M_f positive definite")
            .solve(&(-&bias))
    };
    let mut worst = (0.0f64, 0.0f64);
    for seed in 0..2 {
        let mut rng = Rng(seed);
        let (mut q, mut qd) = (
            DVector::from_vec(rng.vec(n, 2.0)),
            DVector::from_vec(rng.vec(n, 1.0)),
        );
        let energy =
            |q: &DVector<f64>, qd: &DVector<f64>| 0.5 * qd.dot(&(o.mass_full(q.as_slice()) * qd));
        let momentum = |q: &DVector<f64>, qd: &DVector<f64>| {
            (o.mass_full(q.as_slice()) * qd).rows(0, 2).into_owned()
        };
        let (e0, p0) = (energy(&q, &qd), momentum(&q, &qd));
        let dt = 4e-3;
        for _ in 0..500 {
            let k1 = (qd.clone(), accel(&q, &qd));
            let k2 = (
                &qd + &k1.1 * (dt / 2.0),
                accel(&(&q + &k1.0 * (dt / 2.0)), &(&qd + &k1.1 * (dt / 2.0))),
            );
            let k3 = (
                &qd + &k2.1 * (dt / 2.0),
                accel(&(&q + &k2.0 * (dt / 2.0)), &(&qd + &k2.1 * (dt / 2.0))),
            );
            let k4 = (
                &qd + &k3.1 * dt,
                accel(&(&q + &k3.0 * dt), &(&qd + &k3.1 * dt)),
            );
            q += (k1.0 + k2.0 * 2.0 + k3.0 * 2.0 + k4.0) * (dt / 6.0);
            qd += (k1.1 + k2.1 * 2.0 + k3.1 * 2.0 + k4.1) * (dt / 6.0);
            let drift = (energy(&q, &qd) - e0).abs() / e0;
            let p_drift = (momentum(&q, &qd) - &p0).norm() / p0.norm().max(e0.sqrt());
            worst = (worst.0.max(drift), worst.1.max(p_drift));
        }
    }
    eprintln!("energy drift {:e}, momentum drift {:e}", worst.0, worst.1);
    assert!(
        worst.0 < 1e-8 && worst.1 < 1e-8,
        "energy drift {:e}, momentum drift {:e}",
        worst.0,
        worst.1
    );
}

/// The reduced model (nudot = Mbar^-1 (Bbar tau - Cbar nu - Gbar), qdd = S nudot + Sdot nu, wheel rates by T)
/// reproduces the constrained full tree solved with Lagrange multipliers, and satisfies Properties 1 and 3.
#[test]
fn reduced_model_matches_lagrange_full_tree() {
    let robots = [
        spatial_arm(),
        diff_drive(&DiffDrive {
            a_y: 0.05,
            left_axis_negative: true,
            m_wheel: 0.5,
            ..DiffDrive::default()
        }),
    ];
    let mut worst = [0.0f64; 4];
    for robot in &robots {
        let o = Oracle::new(robot);
        let (nq, nv) = (o.nq(), o.nv());
        let mut rng = Rng(7);
        for _ in 0..16 {
            let (q, nu, tau) = (
                rng.vec(nq, 3.0),
                DVector::from_vec(rng.vec(nv, 1.5)),
                DVector::from_vec(rng.vec(nv, 5.0)),
            );
            let s = o.s(&q);
            let qd = &s * &nu;
            let t = o.fold(&q);
            let qd_f = &t * &qd;
            let rhs = o.bbar(&q) * &tau - o.cbar(&q, nu.as_slice()) * &nu - o.gbar(&q);
            let nudot = o
                .mbar(&q)
                .cholesky()
                .expect("Mbar positive definite")
                .solve(&rhs);
            let qdd = &s * nudot + o.s_dot(&q, nu.as_slice()) * &nu;
            let qdd_f = &t * &qdd + o.fold_dot(&q, qd.as_slice()) * &qd;
            let q_f = o.full_coords(&q);
            let lagrange = o
                .constrained_acceleration_full(&q_f, qd_f.as_slice(), tau.as_slice())
                .expect("KKT solvable");
            worst[0] = worst[0].max(relv(&qdd_f, &lagrange));
            // Property 1 (Mdot - 2C skew) and Property 3 (d/dt Mbar - 2 Cbar skew), Mdot by finite differences.
            let n1 = directional(|q| o.m(q), &q, qd.as_slice()) - o.c(&q, qd.as_slice()) * 2.0;
            worst[1] = worst[1].max((&n1 + n1.transpose()).norm() / o.m(&q).norm());
            let n3 =
                directional(|q| o.mbar(q), &q, qd.as_slice()) - o.cbar(&q, nu.as_slice()) * 2.0;
            worst[2] = worst[2].max((&n3 + n3.transpose()).norm() / o.mbar(&q).norm());
            worst[3] = worst[3].max((o.a(&q) * &s).norm());
        }
    }
    eprintln!(
        "reduced vs lagrange {:e}, skew(Mdot-2C) {:e}, skew(Mbardot-2Cbar) {:e}, |AS| {:e}",
        worst[0], worst[1], worst[2], worst[3]
    );
    assert!(
        worst[0] < 1e-8 && worst[1] < 1e-9 && worst[2] < 1e-9 && worst[3] < 1e-13,
        "{worst:?}"
    );
}

/// Overrides by field name take effect (checked against the classic closed form) and bad names are errors.
#[test]
fn parameter_overrides() {
    let p = DiffDrive::default();
    let robot = diff_drive(&p);
    let overrides = BTreeMap::from([
        ("m_base_link".to_owned(), 12.5),
        ("r".to_owned(), 0.08),
        ("iyy_wheel_r".to_owned(), 0.25),
        ("iyy_wheel_l".to_owned(), 0.25),
    ]);
    let o = Oracle::with_params(&robot, &overrides);
    let q = [0.0, 0.0, 0.6];
    let changed = DiffDrive {
        m_base: 12.5,
        r: 0.08,
        i_spin: 0.25,
        ..p
    };
    assert!(rel(&o.m(&q), &classic_m(&changed, 0.6)) < 1e-13);
    assert_eq!(o.parameters()["m_base_link"], 12.5);
    assert_eq!(o.parameters().len(), 1 + 10 * 3);
    let err = Oracle::try_with_params(&robot, &BTreeMap::from([("m_nowhere".to_owned(), 1.0)]))
        .unwrap_err();
    assert_eq!(
        err.to_string(),
        "oracle: parameter 'm_nowhere': no such parameter (expected r or <m|cx|..|izz>_<link>)"
    );
    let err =
        Oracle::try_with_params(&robot, &BTreeMap::from([("r".to_owned(), f64::NAN)])).unwrap_err();
    assert_eq!(
        err.to_string(),
        "oracle: parameter 'r': value NaN is not finite"
    );
}

/// Loads a description from the repository (paths relative to the workspace root).
fn load(relative: &str) -> codegen::description::Robot {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join(relative);
    codegen::description::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// tests/robots/diffdrive (YAML only) against the classic closed form with the numbers its header states.
#[test]
fn loaded_diffdrive_reproduces_classic_model() {
    let o = Oracle::new(&load("tests/robots/diffdrive/robot.yaml"));
    let p = DiffDrive {
        m_base: 4.0,
        i_base: 0.3,
        d: 0.1,
        l: 0.15,
        r: 0.05,
        m_wheel: 0.3,
        i_spin: 0.002,
        i_transverse: 0.001,
        ..DiffDrive::default()
    };
    let mut worst = 0.0f64;
    for theta in [-2.5f64, -0.4, 0.0, 0.9, 2.2] {
        let q = [0.7, -0.3, theta];
        let (s, c) = theta.sin_cos();
        worst = worst.max(rel(&o.m(&q), &classic_m(&p, theta)));
        worst = worst.max(rel(&o.b(&q), &(mat(3, 2, &[c, c, s, s, p.l, -p.l]) / p.r)));
        worst = worst.max(rel(&o.a(&q), &mat(1, 3, &[-s, c, -p.d])));
    }
    eprintln!("loaded diffdrive vs classic {worst:e}");
    assert!(worst < 1e-13, "{worst:e}");
}

/// tests/robots/planar2 (URDF) against Spong's M and G with the numbers its header states.
#[test]
fn loaded_planar2_reproduces_spong() {
    let o = Oracle::new(&load("tests/robots/planar2/robot.yaml"));
    let (m1, m2, l1, lc1, lc2, i1, i2, g) = (2.0, 1.5, 0.5, 0.25, 0.2, 0.05, 0.03, 9.81);
    let mut worst = 0.0f64;
    for (q1, q2) in [(0.3, -1.2), (2.0, 0.4), (-0.7, 2.9)] {
        let q_f = [0.1, 0.2, 0.3, 0.0, 0.0, q1, q2];
        let c2 = f64::cos(q2);
        let m11 = m1 * lc1 * lc1 + m2 * (l1 * l1 + lc2 * lc2 + 2.0 * l1 * lc2 * c2) + i1 + i2;
        let m12 = m2 * (lc2 * lc2 + l1 * lc2 * c2) + i2;
        let m_arm = o.mass_full(&q_f).view((5, 5), (2, 2)).into_owned();
        worst = worst.max(rel(
            &m_arm,
            &mat(2, 2, &[m11, m12, m12, m2 * lc2 * lc2 + i2]),
        ));
        let g1 = (m1 * lc1 + m2 * l1) * g * q1.cos() + m2 * lc2 * g * (q1 + q2).cos();
        let g_arm = o.gravity_full(&q_f).rows(5, 2).into_owned();
        worst = worst.max(relv(
            &g_arm,
            &DVector::from_column_slice(&[g1, m2 * lc2 * g * (q1 + q2).cos()]),
        ));
    }
    eprintln!("loaded planar2 vs spong {worst:e}");
    assert!(worst < 1e-13, "{worst:e}");
}

/// Every robot in the repository: CRBA = Jacobian route, RNEA = Christoffel, reduced = Lagrange full tree.
#[test]
fn loaded_robots_are_consistent() {
    let files = [
        "tests/robots/diffdrive/robot.yaml",
        "tests/robots/diffdrive_nowheel/robot.yaml",
        "tests/robots/planar2/robot.yaml",
        "model/robots/paper/robot.yaml",
        "model/robots/offset_base/robot.yaml",
        "model/robots/arm7/robot.yaml",
    ];
    for file in files {
        let o = Oracle::new(&load(file));
        let (nq, nv) = (o.nq(), o.nv());
        let mut rng = Rng(11);
        let mut worst = [0.0f64; 3];
        for _ in 0..3 {
            let (q_f, qd_f) = (rng.vec(nq + 2, 2.0), rng.vec(nq + 2, 1.0));
            worst[0] = worst[0].max(rel(&o.mass_full(&q_f), &o.mass_full_by_jacobians(&q_f)));
            let christoffel = o.coriolis_full(&q_f, &qd_f) * DVector::from_column_slice(&qd_f);
            worst[1] = worst[1].max(relv(
                &(o.bias_full(&q_f, &qd_f) - o.gravity_full(&q_f)),
                &christoffel,
            ));
            let (q, nu, tau) = (
                rng.vec(nq, 2.0),
                DVector::from_vec(rng.vec(nv, 1.0)),
                DVector::from_vec(rng.vec(nv, 2.0)),
            );
            let (s, t) = (o.s(&q), o.fold(&q));
            let qd = &s * &nu;
            let rhs = o.bbar(&q) * &tau - o.cbar(&q, nu.as_slice()) * &nu - o.gbar(&q);
            let nudot = o.mbar(&q).lu().solve(&rhs).expect("Mbar invertible");
            let qdd = &s * nudot + o.s_dot(&q, nu.as_slice()) * &nu;
            let qdd_f = &t * &qdd + o.fold_dot(&q, qd.as_slice()) * &qd;
            let qd_f = &t * &qd;
            let lagrange = o
                .constrained_acceleration_full(&o.full_coords(&q), qd_f.as_slice(), tau.as_slice())
                .expect("KKT");
            worst[2] = worst[2].max(relv(&qdd_f, &lagrange));
        }
        eprintln!(
            "{file}: jacobian {:e} christoffel {:e} reduced {:e}",
            worst[0], worst[1], worst[2]
        );
        assert!(
            worst[0] < 1e-12 && worst[1] < 1e-8 && worst[2] < 1e-8,
            "{file}: {worst:?}"
        );
    }
}

/// Inconsistent robots are errors naming the element, not panics.
#[test]
fn inconsistent_robots_are_errors() {
    let mut crossed = diff_drive(&DiffDrive::default());
    crossed.joints[1].axis = nalgebra::Vector3::x();
    let err = Oracle::try_new(&crossed).unwrap_err().to_string();
    assert_eq!(
        err,
        "oracle: wheels: rolling constraints have rank 4 leaving 2 no-slip constraints, expected 3 \
         and 1 (coaxial differential drive)"
    );
    let mut unordered = spatial_arm();
    unordered.joints.swap(2, 3);
    let err = Oracle::try_new(&unordered).unwrap_err().to_string();
    assert_eq!(
        err,
        "oracle: joint 'arm_joint2': parent link not reached before this joint"
    );
}

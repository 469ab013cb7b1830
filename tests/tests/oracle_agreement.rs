//! The symbolic derivation agrees with the independent numeric oracle.
//!
//! For `paper`, `arm7` and `offset_base`, with perturbed parameters (so the symbolic
//! parameter dependence is exercised, not only the defaults), the derived M, C, G, A, S,
//! B and Mbar, Cbar, Gbar, Bbar, evaluated with `expr::eval::Evaluator`, match
//! `tests::oracle::Oracle` at 100 random states to 1e-9 relative. The reduced model also
//! equals the numeric projection of the full tree (wheels as joints) with S_f = T S:
//! Mbar = S_f^T M_f S_f, Gbar = S_f^T G_f, Bbar = S_f^T E and, through RNEA (C_f without
//! differentiating M_f), Cbar nu + Gbar = S_f^T (M_f Sdot_f nu + bias_f(q_f, S_f nu)).
//! Relative errors are taken against each quantity's natural scale: its own largest entry,
//! or |M| |qd| for the velocity-linear C, Cbar (whose entries can cancel to near zero).

use codegen::derive::sample::Sampler;
use codegen::derive::{Derived, derive};
use codegen::description::{ParamMode, load};
use codegen::expr::eval::Evaluator;
use codegen::expr::{Id, Matrix};
use nalgebra::{DMatrix, DVector};
use std::collections::BTreeMap;
use std::path::PathBuf;
use tests::oracle::Oracle;
use tests::{QUANTITIES, error_floor};

const TOL: f64 = 1e-9;

/// Worst relative error max|x - y| / max(max|y|, floor), `floor` the natural scale of the quantity.
fn rel(got: &DMatrix<f64>, want: &DMatrix<f64>, floor: f64) -> f64 {
    assert_eq!(got.shape(), want.shape());
    (got - want).amax() / want.amax().max(floor)
}

/// Deterministic parameter perturbation: masses and inertias (whole tensors, so they stay
/// positive semidefinite) scaled by 0.8..1.2, centres of mass shifted by up to 1 cm, r by up to 10 %.
/// Wheel centres of mass stay on the spin axis: the model assumes axisymmetric wheels.
fn perturbed(d: &Derived) -> BTreeMap<String, f64> {
    let r = &d.robot;
    let wheels: Vec<String> = [r.right_wheel, r.left_wheel]
        .iter()
        .map(|&j| tests::oracle::params::sanitize(&r.links[r.joints[j].child].name))
        .collect();
    d.params
        .iter()
        .enumerate()
        .map(|(k, p)| {
            let u = (1.7 * k as f64 + 0.3).sin();
            let f = p.field.as_str();
            let link = f.split_once('_').map(|x| x.1).unwrap_or("");
            let w = (1.3 * link.len() as f64 + link.bytes().map(f64::from).sum::<f64>()).sin();
            let v = if f == "r" {
                p.default * (1.0 + 0.1 * u)
            } else if f.starts_with('c') && wheels.iter().any(|w| w == link) {
                p.default
            } else if f.starts_with('c') {
                p.default + 0.01 * u
            } else if f.starts_with('i') {
                p.default * (1.0 + 0.2 * w)
            } else {
                p.default * (1.0 + 0.2 * u)
            };
            (p.field.clone(), v)
        })
        .collect()
}

struct Eval<'a> {
    d: &'a Derived,
    ev: Evaluator,
    mats: Vec<&'a Matrix>,
}

impl<'a> Eval<'a> {
    fn new(d: &'a Derived) -> Self {
        let mats = vec![
            &d.m, &d.c, &d.g, &d.a, &d.s, &d.b, &d.mbar, &d.cbar, &d.gbar, &d.bbar,
        ];
        let outs: Vec<Id> = mats.iter().flat_map(|m| m.data.iter().copied()).collect();
        Eval {
            d,
            ev: Evaluator::new(&d.arena, &outs),
            mats,
        }
    }

    fn at(&self, env: &BTreeMap<Id, f64>) -> Vec<DMatrix<f64>> {
        let v = self.ev.eval_map(env).unwrap_or_else(|e| panic!("{e}"));
        let mut off = 0;
        self.mats
            .iter()
            .map(|m| {
                let x = DMatrix::from_row_slice(m.rows, m.cols, &v[off..off + m.data.len()]);
                off += m.data.len();
                x
            })
            .collect()
    }

    fn values(&self, env: &BTreeMap<Id, f64>, syms: &[Id]) -> Vec<f64> {
        let _ = self.d;
        syms.iter().map(|s| env[s]).collect()
    }
}

fn check(rel_path: &str, mode: ParamMode, states: usize) {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join(rel_path);
    let mut robot = load(&path).unwrap_or_else(|e| panic!("{e}"));
    robot.parameters = mode;
    let d = derive(&robot).unwrap_or_else(|e| panic!("{e}"));
    let overrides = perturbed(&d);
    let oracle = Oracle::with_params(&robot, &overrides);
    let e = Eval::new(&d);
    let mut sampler = Sampler::new(&d, 7);
    let names = QUANTITIES;
    let mut worst = [0.0f64; 14];
    for _ in 0..states {
        let mut env = sampler.next_state();
        for p in &d.params {
            env.insert(p.symbol, overrides[&p.field]);
        }
        let (q, qd, nu) = (
            e.values(&env, &d.q),
            e.values(&env, &d.qd),
            e.values(&env, &d.nu),
        );
        let got = e.at(&env);
        let col = DMatrix::from_column_slice;
        let g = oracle.g(&q);
        let gb = oracle.gbar(&q);
        let want = [
            oracle.m(&q),
            oracle.c(&q, &qd),
            col(g.len(), 1, g.as_slice()),
            oracle.a(&q),
            oracle.s(&q),
            oracle.b(&q),
            oracle.mbar(&q),
            oracle.cbar(&q, &nu),
            col(gb.len(), 1, gb.as_slice()),
            oracle.bbar(&q),
        ];
        let qd_max = qd.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let nu_max = nu.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for (k, (x, y)) in got.iter().zip(&want).enumerate() {
            let floor = error_floor(names[k], want[0].amax(), want[6].amax(), qd_max, nu_max);
            let r = rel(x, y, floor);
            worst[k] = worst[k].max(r);
            assert!(
                r < TOL,
                "{rel_path} {mode:?}: {} differs from the oracle by {r:e} at q = {q:?}",
                names[k]
            );
        }
        // The numeric projection of the full tree with S_f = T S.
        let (t, s) = (oracle.fold(&q), oracle.s(&q));
        let sf = &t * &s;
        let q_f = oracle.full_coords(&q);
        let nuv = DVector::from_column_slice(&nu);
        let qd_q = &s * &nuv;
        let sf_dot = oracle.fold_dot(&q, qd_q.as_slice()) * &s + &t * oracle.s_dot(&q, &nu);
        let mf = oracle.mass_full(&q_f);
        let qd_f = &sf * &nuv;
        let bias = oracle.bias_full(&q_f, qd_f.as_slice());
        let nf = q_f.len();
        let ef = DMatrix::from_fn(nf, nf - 3, |i, j| if i == j + 3 { 1.0 } else { 0.0 });
        let gf = oracle.gravity_full(&q_f);
        let proj = [
            (6, sf.transpose() * &mf * &sf),
            (8, col(nu.len(), 1, (sf.transpose() * &gf).as_slice())),
            (9, sf.transpose() * ef),
        ];
        for (i, (k, y)) in proj.iter().enumerate() {
            let floor = error_floor(names[*k], want[0].amax(), want[6].amax(), qd_max, nu_max);
            let r = rel(&got[*k], y, floor);
            worst[10 + i] = worst[10 + i].max(r);
            assert!(
                r < TOL,
                "{rel_path} {mode:?}: {} differs from S_f projection by {r:e}",
                names[*k]
            );
        }
        let lhs = &got[7] * &nuv + &got[8];
        let rhs = sf.transpose() * (&mf * &sf_dot * &nuv + bias);
        // Sdot_f comes from the oracle's finite differences; the natural scale of these
        // velocity-product forces is |Mbar| |nu|^2 (plus gravity).
        let scale = rhs
            .amax()
            .max(want[6].amax() * nu_max * nu_max + want[8].amax());
        let r = (&lhs - &rhs).amax() / scale;
        worst[13] = worst[13].max(r);
        assert!(
            r < TOL,
            "{rel_path} {mode:?}: Cbar nu + Gbar differs from the RNEA projection by {r:e}"
        );
    }
    eprintln!("{rel_path} {mode:?}: worst relative error over {states} states:");
    for (k, w) in worst.iter().enumerate() {
        let name = match k {
            0..10 => names[k].to_owned(),
            10 => "Mbar vs S_f^T M_f S_f".into(),
            11 => "Gbar vs S_f^T G_f".into(),
            12 => "Bbar vs S_f^T E".into(),
            _ => "Cbar nu + Gbar vs RNEA".into(),
        };
        eprintln!("  {name}: {w:.2e}");
    }
}

#[test]
fn paper_matches_oracle() {
    check("model/robots/paper/robot.yaml", ParamMode::Symbolic, 100);
    // Numeric mode bakes the same numbers in; fewer states keep the debug-mode oracle affordable.
    check("model/robots/paper/robot.yaml", ParamMode::Numeric, 25);
}

#[test]
fn arm7_matches_oracle() {
    check("model/robots/arm7/robot.yaml", ParamMode::Symbolic, 100);
}

#[test]
fn offset_base_matches_oracle() {
    check(
        "model/robots/offset_base/robot.yaml",
        ParamMode::Symbolic,
        100,
    );
    check(
        "model/robots/offset_base/robot.yaml",
        ParamMode::Numeric,
        25,
    );
}

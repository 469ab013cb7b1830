//! Bench harness crate of robot `__ROBOT__`: its generated module, instantiated in f64 and timed
//! here next to the independent numeric oracle (written by `cargo xtask bench`; do not edit).
//!
//! The generated module refers to `crate::Dynamics`, `crate::ReducedTerms`, `crate::ForwardTerms`, `crate::MassFactor`, `crate::ResidualPartials`,
//! `crate::ArmJoint`, `crate::JointKind` and `crate::trig`, hence the re-exports.

pub use model::{ArmJoint, Dynamics, ForwardTerms, Identification, JointKind, MassFactor, ReducedTerms, ResidualPartials, body_of_standard, standard_of_body, trig};

#[allow(clippy::all, unused)]
pub mod __ROBOT__;

use __ROBOT__ as m;
use bench_kit::{Config, Rng, median_ns, rel_err};
use nalgebra::{DMatrix, DVector, SMatrix, SVector};
use std::hint::black_box;

/// One random state: q, qd = S(q) nu folded or not, nu, and the full-tree q_f, qd_f of the oracle.
struct State {
    q: SVector<f64, { m::NQ }>,
    qd: SVector<f64, { m::NQ }>,
    nu: SVector<f64, { m::NV }>,
    /// Mbar(q), the input of the factorisation timed alone.
    mbar: SMatrix<f64, { m::NV }, { m::NV }>,
    q_f: Vec<f64>,
    qd_f: Vec<f64>,
}

/// Times every generated function and the oracle's CRBA and RNEA on `samples` random states;
/// returns one JSON object (medians in ns) or the reason it could not.
pub fn run(yaml: &str, cfg: &Config) -> Result<serde_json::Value, String> {
    let robot =
        codegen::description::load(std::path::Path::new(yaml)).map_err(|e| e.to_string())?;
    let oracle = tests::oracle::Oracle::try_new(&robot).map_err(|e| e.to_string())?;
    let p = m::Params::<f64>::default();
    let k = m::coefficients(&p);
    let nqf = m::NQ + 2;
    let mut rng = Rng::new(cfg.seed);
    let states: Vec<State> = (0..cfg.samples.max(1))
        .map(|_| {
            let mut q = SVector::<f64, { m::NQ }>::zeros();
            for i in 0..m::NQ {
                q[i] = match i {
                    0 | 1 => rng.uniform(-3.0, 3.0),
                    2 => rng.uniform(-3.1, 3.1),
                    _ => rng.uniform(-1.5, 1.5),
                };
            }
            let nu = SVector::<f64, { m::NV }>::from_fn(|_, _| rng.uniform(-1.0, 1.0));
            let qd = m::null_space(&p, &k, &q) * nu;
            let mut q_f = oracle.full_coords(q.as_slice());
            q_f[3] = rng.uniform(-3.1, 3.1);
            q_f[4] = rng.uniform(-3.1, 3.1);
            let qd_f = (0..nqf).map(|_| rng.uniform(-1.0, 1.0)).collect();
            State {
                q,
                qd,
                nu,
                mbar: m::reduced_mass_matrix(&p, &k, &q),
                q_f,
                qd_f,
            }
        })
        .collect();

    // The generated code and the oracle must compute the same quantities, or the comparison is void.
    let s0 = &states[0];
    let m_gen = m::mass_matrix(&p, &k, &s0.q);
    let m_ref = oracle.m(s0.q.as_slice());
    let g_gen = m::gravity_vector(&p, &k, &s0.q);
    let g_ref = oracle.g(s0.q.as_slice());
    let cqd_gen = m::coriolis_matrix(&p, &k, &s0.q, &s0.qd) * s0.qd;
    let cqd_ref =
        oracle.c(s0.q.as_slice(), s0.qd.as_slice()) * DVector::from_column_slice(s0.qd.as_slice());

    let mut ws = oracle.workspace();
    let mut m_out = DMatrix::<f64>::zeros(nqf, nqf);
    let mut b_out = DVector::<f64>::zeros(nqf);
    let zeros = vec![0.0; nqf];
    let mut t = serde_json::Map::new();
    let mut put = |k: &str, v: f64| {
        t.insert(k.to_owned(), serde_json::json!(v));
    };
    put(
        "mass_matrix_ns",
        median_ns(cfg, &states, |s| m::mass_matrix(&p, &k, &s.q)),
    );
    put(
        "coriolis_matrix_ns",
        median_ns(cfg, &states, |s| m::coriolis_matrix(&p, &k, &s.q, &s.qd)),
    );
    put(
        "coriolis_times_qd_ns",
        median_ns(cfg, &states, |s| m::coriolis_matrix(&p, &k, &s.q, &s.qd) * s.qd),
    );
    put(
        "bias_ns",
        median_ns(cfg, &states, |s| m::bias(&p, &k, &s.q, &s.qd)),
    );
    put(
        "gravity_vector_ns",
        median_ns(cfg, &states, |s| m::gravity_vector(&p, &k, &s.q)),
    );
    put(
        "constraint_matrix_ns",
        median_ns(cfg, &states, |s| m::constraint_matrix(&p, &k, &s.q)),
    );
    put(
        "null_space_ns",
        median_ns(cfg, &states, |s| m::null_space(&p, &k, &s.q)),
    );
    put(
        "input_matrix_ns",
        median_ns(cfg, &states, |s| m::input_matrix(&p, &k, &s.q)),
    );
    put(
        "reduced_mass_matrix_ns",
        median_ns(cfg, &states, |s| m::reduced_mass_matrix(&p, &k, &s.q)),
    );
    put(
        "reduced_coriolis_matrix_ns",
        median_ns(cfg, &states, |s| {
            m::reduced_coriolis_matrix(&p, &k, &s.q, &s.nu)
        }),
    );
    put(
        "reduced_gravity_vector_ns",
        median_ns(cfg, &states, |s| m::reduced_gravity_vector(&p, &k, &s.q)),
    );
    put(
        "reduced_input_matrix_ns",
        median_ns(cfg, &states, |s| m::reduced_input_matrix(&p, &k, &s.q)),
    );
    // Forward dynamics: the generated sparse L^T D L against the fused terms solved by nalgebra's
    // dense Cholesky (the plant's former path), the factorisation alone, and the inverse dynamics.
    let tau = SVector::<f64, { m::NU }>::from_fn(|i, _| 0.1 * (i as f64 + 1.0));
    put(
        "reduced_forward_terms_ns",
        median_ns(cfg, &states, |s| m::reduced_forward_terms(&p, &k, &s.q, &s.nu)),
    );
    put(
        "mass_factor_ns",
        median_ns(cfg, &states, |s| m::factor_reduced_mass(&s.mbar)),
    );
    put(
        "forward_dynamics_ns",
        median_ns(cfg, &states, |s| {
            m::reduced_forward_dynamics(&p, &k, &s.q, &s.nu, &tau)
        }),
    );
    put(
        "forward_cholesky_ns",
        median_ns(cfg, &states, |s| {
            let model::ForwardTerms { mbar, bias: h, bbar, .. } = m::reduced_forward_terms(&p, &k, &s.q, &s.nu);
            mbar.cholesky().map(|c| c.solve(&(bbar * tau - h)))
        }),
    );
    put(
        "inverse_dynamics_ns",
        median_ns(cfg, &states, |s| {
            m::inverse_dynamics(&p, &k, &s.q, &s.nu, &s.nu)
        }),
    );
    // Derivatives: the generated residual partials alone, and one whole derivative evaluation
    // (forward terms, one factorisation, the partials at a = nudot, the solves); forward dynamics
    // itself is timed above. tau is drawn from the state.
    let model = m::Model::new(p);
    let tau_of = |s: &State| SVector::<f64, { m::NU }>::from_fn(|i, _| 3.0 * s.nu[i % m::NV]);
    put(
        "residual_partials_ns",
        median_ns(cfg, &states, |s| {
            m::reduced_dynamics_partials(&p, &k, &s.q, &s.nu, &s.nu, &tau_of(s))
        }),
    );
    put(
        "forward_dynamics_derivatives_ns",
        median_ns(cfg, &states, |s| {
            model.reduced_forward_dynamics_derivatives(&s.q, &s.nu, &tau_of(s))
        }),
    );
    put(
        "oracle_crba_ns",
        median_ns(cfg, &states, |s| {
            oracle.mass_full_into(&s.q_f, &mut ws, &mut m_out);
            black_box(&m_out);
        }),
    );
    put(
        "oracle_rnea_bias_ns",
        median_ns(cfg, &states, |s| {
            oracle.bias_full_into(&s.q_f, &s.qd_f, &mut ws, &mut b_out);
            black_box(&b_out);
        }),
    );
    put(
        "oracle_rnea_gravity_ns",
        median_ns(cfg, &states, |s| {
            oracle.bias_full_into(&s.q_f, &zeros, &mut ws, &mut b_out);
            black_box(&b_out);
        }),
    );
    put(
        "check_mass_rel",
        rel_err(m_gen.as_slice(), m_ref.as_slice()),
    );
    put(
        "check_gravity_rel",
        rel_err(g_gen.as_slice(), g_ref.as_slice()),
    );
    put(
        "check_coriolis_qd_rel",
        rel_err(cqd_gen.as_slice(), cqd_ref.as_slice()),
    );
    t.insert("robot".to_owned(), serde_json::json!("__ROBOT__"));
    t.insert("nq".to_owned(), serde_json::json!(m::NQ));
    Ok(serde_json::Value::Object(t))
}

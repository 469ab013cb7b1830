//! The generated partials of forward dynamics and kinematics against two independent routes.
//!
//! For every robot under `model/robots/`, at seeded random states (q, nu) and inputs tau:
//!
//! - finite differences of the numeric oracle: its forward dynamics nudot = Mbar^-1 (Bbar tau - h)
//!   is assembled from the full tree (CRBA M_f, RNEA bias, S_f = T S, Sdot_f exact), and
//!   differentiated by fourth-order central differences (Richardson extrapolation of two steps),
//!   with the step per coordinate: 1e-3 rad for angles, 1e-3 of the joint's range (or 1 mm) for
//!   prismatic joints and the base position, 1e-2 (1 + |nu_j|) for velocities, 1e-2 (1 + |tau_j|)
//!   for inputs (nudot is quadratic in nu and linear in tau, so those differences are exact up
//!   to rounding);
//! - the symbolic model evaluated by the engine's interpreter: each derived matrix (Mbar, Cbar,
//!   Gbar, Bbar, S) differentiated entry by entry with respect to each coordinate and velocity,
//!   evaluated, and contracted with (a, nu, tau) numerically. This shares the derivation and the
//!   differentiation rules with the generator but not its contraction before differentiation,
//!   the structural-zero shortcut, common-subexpression elimination, the normal-form rewrite or
//!   the emitted code.
//!
//! Errors are relative to each matrix's own largest entry, or to the differentiated quantity's own size
//! when that is larger (the robot's scale for that partial).

use codegen::derive::Derived;
use codegen::description::JointKind;
use codegen::expr::{Evaluator, Id, Matrix};
use model::Dynamics;
use nalgebra::{DMatrix, DVector, SMatrix, SVector};
use std::collections::BTreeMap;
use tests::oracle::Oracle;

/// Seed of this file's random states.
const SEED: u64 = 0x6A09_E667_F3BC_C909;

/// States per robot.
const STATES: usize = 8;

/// Acceptance bound against the oracle's finite differences (issue 17).
const FD_TOL: f64 = 1e-6;

/// Bound against the interpreted symbolic derivatives: the same mathematics, rounding only.
const SYM_TOL: f64 = 1e-10;

/// max |got - want| / max(max |want|, floor): `floor` is the scale of the differentiated quantity
/// itself (|nudot| or |qd| per unit step), which keeps a partial that is zero for this robot (a
/// model that does not depend on q at all) from being compared against the rounding noise of the
/// differences.
fn rel<const R: usize, const C: usize>(
    got: &SMatrix<f64, R, C>,
    want: &DMatrix<f64>,
    floor: f64,
) -> f64 {
    let want = SMatrix::<f64, R, C>::from_fn(|i, j| want[(i, j)]);
    (got - want).amax() / want.amax().max(floor).max(f64::MIN_POSITIVE)
}

/// The oracle's forward dynamics and kinematics of one robot.
struct Reference {
    oracle: Oracle,
    /// Step of each coordinate's difference.
    q_steps: Vec<f64>,
}

impl Reference {
    fn new(d: &Derived) -> Reference {
        let oracle = Oracle::new(&d.robot);
        let r = &d.robot;
        let mut q_steps = vec![1e-3, 1e-3, 1e-3];
        for &j in &r.arm_joints {
            let joint = &r.joints[j];
            let range = joint.limit.map_or(0.0, |l| l.upper - l.lower);
            let step = match joint.kind {
                JointKind::Prismatic if range.is_finite() && range > 0.0 => 1e-3 * range,
                _ => 1e-3,
            };
            q_steps.push(step);
        }
        Reference { oracle, q_steps }
    }

    /// nudot = Mbar^-1 (Bbar tau - Sf^T (M_f Sdot_f nu + bias_f(q_f, S_f nu))).
    fn forward(&self, q: &[f64], nu: &[f64], tau: &[f64]) -> DVector<f64> {
        let o = &self.oracle;
        let (t, s) = (o.fold(q), o.s(q));
        let sf = &t * &s;
        let nuv = DVector::from_column_slice(nu);
        let qd = &s * &nuv;
        let sf_dot = o.fold_dot(q, qd.as_slice()) * &s + &t * o.s_dot(q, nu);
        let q_f = o.full_coords(q);
        let mf = o.mass_full(&q_f);
        let qd_f = &sf * &nuv;
        let bias = o.bias_full(&q_f, qd_f.as_slice());
        let nf = q_f.len();
        let ef = DMatrix::from_fn(nf, nf - 3, |i, j| if i == j + 3 { 1.0 } else { 0.0 });
        let mbar = sf.transpose() * &mf * &sf;
        let h = sf.transpose() * (&mf * &sf_dot * &nuv + bias);
        let rhs = sf.transpose() * ef * DVector::from_column_slice(tau) - h;
        mbar.cholesky()
            .expect("oracle Mbar positive definite")
            .solve(&rhs)
    }

    /// qd = S(q) nu.
    fn kinematics(&self, q: &[f64], nu: &[f64]) -> DVector<f64> {
        self.oracle.s(q) * DVector::from_column_slice(nu)
    }
}

/// Jacobian of `f` at `x` by fourth-order central differences with step `steps[j]` in x_j:
/// (8 (f(x + h) - f(x - h)) - (f(x + 2h) - f(x - 2h))) / (12 h).
fn jacobian_fd(x: &[f64], steps: &[f64], f: impl Fn(&[f64]) -> DVector<f64>) -> DMatrix<f64> {
    let n = f(x).len();
    let mut jac = DMatrix::zeros(n, x.len());
    for j in 0..x.len() {
        let at = |k: f64| {
            let mut y = x.to_vec();
            y[j] += k * steps[j];
            f(&y)
        };
        let col = ((at(1.0) - at(-1.0)) * 8.0 - (at(2.0) - at(-2.0))) / (12.0 * steps[j]);
        jac.set_column(j, &col);
    }
    jac
}

/// The interpreted symbolic route: every derived matrix differentiated entry by entry.
struct Symbolic {
    d: Derived,
    /// Per coordinate: evaluator of (dMbar, dCbar, dGbar, dBbar, dS)/dq_k entries.
    by_q: Vec<Evaluator>,
    /// Per velocity: evaluator of dCbar/dnu_k entries.
    by_nu: Vec<Evaluator>,
    /// Cbar's entries.
    cbar: Evaluator,
}

impl Symbolic {
    fn new(mut d: Derived) -> Symbolic {
        let mats: Vec<Matrix> = vec![
            d.mbar.clone(),
            d.cbar.clone(),
            d.gbar.clone(),
            d.bbar.clone(),
            d.s.clone(),
        ];
        let entries: Vec<Id> = mats.iter().flat_map(|m| m.data.iter().copied()).collect();
        let by_q = (0..d.q.len())
            .map(|k| {
                let x = d.q[k];
                let de = d.arena.diff_many(&entries, x);
                Evaluator::new(&d.arena, &de)
            })
            .collect();
        let by_nu = (0..d.nu.len())
            .map(|k| {
                let x = d.nu[k];
                let de = d.arena.diff_many(&d.cbar.data, x);
                Evaluator::new(&d.arena, &de)
            })
            .collect();
        let cbar = Evaluator::new(&d.arena, &d.cbar.data);
        Symbolic {
            d,
            by_q,
            by_nu,
            cbar,
        }
    }

    /// (dr/dq, dr/dnu, d(S nu)/dq) at (q, nu, a, tau) with the description's parameters.
    fn partials(
        &self,
        q: &[f64],
        nu: &[f64],
        a: &[f64],
        tau: &[f64],
    ) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
        let d = &self.d;
        let (nq, nv, nu_len) = (d.q.len(), d.nu.len(), tau.len());
        let mut env: BTreeMap<Id, f64> = d.params.iter().map(|p| (p.symbol, p.default)).collect();
        env.extend(d.q.iter().copied().zip(q.iter().copied()));
        env.extend(d.nu.iter().copied().zip(nu.iter().copied()));
        let (av, nuv, tauv) = (
            DVector::from_column_slice(a),
            DVector::from_column_slice(nu),
            DVector::from_column_slice(tau),
        );
        let mut dr_dq = DMatrix::zeros(nv, nq);
        let mut dqd_dq = DMatrix::zeros(nq, nq);
        for (k, ev) in self.by_q.iter().enumerate() {
            let v = ev.eval_map(&env).unwrap_or_else(|e| panic!("{e}"));
            let mut at = 0;
            let mut take = |rows: usize, cols: usize| {
                let m = DMatrix::from_row_slice(rows, cols, &v[at..at + rows * cols]);
                at += rows * cols;
                m
            };
            let (dm, dc, dg, db, ds) = (
                take(nv, nv),
                take(nv, nv),
                take(nv, 1),
                take(nv, nu_len),
                take(nq, nv),
            );
            let col = &dm * &av + &dc * &nuv + dg.column(0) - &db * &tauv;
            dr_dq.set_column(k, &col);
            dqd_dq.set_column(k, &(&ds * &nuv));
        }
        let cbar = DMatrix::from_row_slice(
            nv,
            nv,
            &self.cbar.eval_map(&env).unwrap_or_else(|e| panic!("{e}")),
        );
        let mut dr_dnu = DMatrix::zeros(nv, nv);
        for (k, ev) in self.by_nu.iter().enumerate() {
            let v = ev.eval_map(&env).unwrap_or_else(|e| panic!("{e}"));
            let dc = DMatrix::from_row_slice(nv, nv, &v);
            dr_dnu.set_column(k, &(&dc * &nuv + cbar.column(k)));
        }
        (dr_dq, dr_dnu, dqd_dq)
    }
}

/// Checks the generated partials of model `m` of robot `name` at seeded states.
fn check<D, const NQ: usize, const NV: usize, const NU: usize, const NC: usize>(name: &str, m: &D)
where
    D: Dynamics<f64, NQ, NV, NU, NC>,
{
    let (_, yaml) = tests::robots()
        .into_iter()
        .find(|(n, _)| n == name)
        .expect("robot directory");
    let d = codegen::generate::derive_only(&yaml).unwrap_or_else(|e| panic!("{e}"));
    let reference = Reference::new(&d);
    let symbolic = Symbolic::new(d);
    let mut worst = [0.0f64; 8];
    let states = tests::random_states::<NQ, NV>(SEED, STATES);
    let inputs = tests::random_states::<NU, NU>(SEED ^ 0xFFFF, STATES);
    for ((q, nu), (tau, _)) in states.iter().zip(&inputs) {
        let got = m
            .reduced_forward_dynamics_derivatives(q, nu, tau)
            .unwrap_or_else(|| panic!("{name}: no derivatives at q = {q:?}"));
        let (qs, nus, taus) = (q.as_slice(), nu.as_slice(), tau.as_slice());
        // The oracle's forward dynamics itself first: the partials are only as good as f.
        let f = reference.forward(qs, nus, taus);
        let nu_steps: Vec<f64> = nus.iter().map(|x| 1e-2 * (1.0 + x.abs())).collect();
        let tau_steps: Vec<f64> = taus.iter().map(|x| 1e-2 * (1.0 + x.abs())).collect();
        let want = [
            DMatrix::from_column_slice(NV, 1, f.as_slice()),
            jacobian_fd(qs, &reference.q_steps, |x| reference.forward(x, nus, taus)),
            jacobian_fd(nus, &nu_steps, |x| reference.forward(qs, x, taus)),
            jacobian_fd(taus, &tau_steps, |x| reference.forward(qs, nus, x)),
            jacobian_fd(qs, &reference.q_steps, |x| reference.kinematics(x, nus)),
        ];
        let (f_scale, qd_scale) = (want[0].amax(), reference.kinematics(qs, nus).amax());
        let errors = [
            rel(&got.nudot, &want[0], 0.0),
            rel(&got.dnudot_dq, &want[1], f_scale),
            rel(&got.dnudot_dnu, &want[2], f_scale),
            rel(&got.dnudot_dtau, &want[3], f_scale),
            rel(&got.dqd_dq, &want[4], qd_scale),
        ];
        let labels = [
            "nudot",
            "dnudot/dq",
            "dnudot/dnu",
            "dnudot/dtau",
            "d(S nu)/dq",
        ];
        for (k, e) in errors.iter().enumerate() {
            worst[k] = worst[k].max(*e);
            assert!(
                *e < FD_TOL,
                "{name}: {} differs from the oracle's finite differences by {e:e} (relative) at q = {q:?}, nu = {nu:?}, tau = {tau:?}",
                labels[k]
            );
        }
        // The generated residual partials at a = nudot against the interpreted symbolic ones.
        let p = m.reduced_dynamics_partials(q, nu, &got.nudot, tau);
        let (dr_dq, dr_dnu, dqd_dq) = symbolic.partials(qs, nus, got.nudot.as_slice(), taus);
        let r_scale = (m.reduced_mass_matrix(q) * got.nudot).amax();
        let sym = [
            rel(&p.dr_dq, &dr_dq, r_scale),
            rel(&p.dr_dnu, &dr_dnu, r_scale),
            rel(&p.dqd_dq, &dqd_dq, qd_scale),
        ];
        for (k, e) in sym.iter().enumerate() {
            worst[5 + k] = worst[5 + k].max(*e);
            assert!(
                *e < SYM_TOL,
                "{name}: generated {} differs from the interpreted symbolic derivative by {e:e}",
                ["dr/dq", "dr/dnu", "d(S nu)/dq"][k]
            );
        }
        // df/dq's base-position columns are zero (the dynamics do not depend on x, y, theta).
        for j in 0..3 {
            assert!(
                got.dnudot_dq.column(j).iter().all(|x| *x == 0.0),
                "{name}: column {j}"
            );
        }
    }
    eprintln!(
        "{name}: worst relative error over {STATES} states against the oracle's finite differences: \
         nudot {:.1e}, dnudot/dq {:.1e}, dnudot/dnu {:.1e}, dnudot/dtau {:.1e}, d(S nu)/dq {:.1e}; \
         against the interpreted symbolic partials: dr/dq {:.1e}, dr/dnu {:.1e}, d(S nu)/dq {:.1e}",
        worst[0], worst[1], worst[2], worst[3], worst[4], worst[5], worst[6], worst[7]
    );
}

#[test]
fn partials_match_the_oracle_and_the_interpreted_model_on_every_robot() {
    for (name, _) in tests::robots() {
        model::dispatch!(name.as_str(), r => check(&name, &r::Model::<f64>::default()), _ => panic!("{name}: robot directory without a generated module"));
    }
}

/// The paper model behind only the required methods of the trait, so every derivative method
/// runs its default; `flip` negates Mbar (a model whose Mbar is not positive definite).
struct Plain {
    inner: model::paper::Model<f64>,
    flip: bool,
}

mod plain {
    use super::Plain;
    use model::Dynamics;
    use model::paper::{NC, NQ, NU, NV};
    use nalgebra::{SMatrix, SVector};

    impl Dynamics<f64, NQ, NV, NU, NC> for Plain {
        const NAME: &'static str = "plain";
        const COORDINATES: [&'static str; NQ] = model::paper::COORDINATES;
        const VELOCITIES: [&'static str; NV] = model::paper::VELOCITIES;
        const INPUTS: [&'static str; NU] = model::paper::INPUTS;
        const ARM_JOINTS: &'static [model::ArmJoint] = &model::paper::ARM_JOINTS;
        const WHEEL_JOINTS: [model::ArmJoint; 2] = model::paper::WHEEL_JOINTS;
        const PARAM_NAMES: &'static [&'static str] = &[];
        fn wheel_radius(&self) -> f64 {
            self.inner.wheel_radius()
        }
        fn axle_half_length(&self) -> f64 {
            self.inner.axle_half_length()
        }
        fn axle_offset(&self) -> [f64; 2] {
            self.inner.axle_offset()
        }
        fn wheel_signs(&self) -> [f64; 2] {
            self.inner.wheel_signs()
        }
        fn mass_matrix(&self, q: &SVector<f64, NQ>) -> SMatrix<f64, NQ, NQ> {
            self.inner.mass_matrix(q)
        }
        fn coriolis_matrix(
            &self,
            q: &SVector<f64, NQ>,
            qd: &SVector<f64, NQ>,
        ) -> SMatrix<f64, NQ, NQ> {
            self.inner.coriolis_matrix(q, qd)
        }
        fn gravity_vector(&self, q: &SVector<f64, NQ>) -> SVector<f64, NQ> {
            self.inner.gravity_vector(q)
        }
        fn constraint_matrix(&self, q: &SVector<f64, NQ>) -> SMatrix<f64, NC, NQ> {
            self.inner.constraint_matrix(q)
        }
        fn null_space(&self, q: &SVector<f64, NQ>) -> SMatrix<f64, NQ, NV> {
            self.inner.null_space(q)
        }
        fn input_matrix(&self, q: &SVector<f64, NQ>) -> SMatrix<f64, NQ, NU> {
            self.inner.input_matrix(q)
        }
        fn reduced_mass_matrix(&self, q: &SVector<f64, NQ>) -> SMatrix<f64, NV, NV> {
            let m = self.inner.reduced_mass_matrix(q);
            if self.flip { -m } else { m }
        }
        fn reduced_coriolis_matrix(
            &self,
            q: &SVector<f64, NQ>,
            nu: &SVector<f64, NV>,
        ) -> SMatrix<f64, NV, NV> {
            self.inner.reduced_coriolis_matrix(q, nu)
        }
        fn reduced_gravity_vector(&self, q: &SVector<f64, NQ>) -> SVector<f64, NV> {
            self.inner.reduced_gravity_vector(q)
        }
        fn reduced_input_matrix(&self, q: &SVector<f64, NQ>) -> SMatrix<f64, NV, NU> {
            self.inner.reduced_input_matrix(q)
        }
    }
}

#[test]
fn the_default_derivatives_agree_with_the_generated_ones() {
    // A hand-written model gets the residual partials by central differences of its own terms:
    // they must agree with the generated symbolic ones to the differences' accuracy (about
    // eps^(2/3) relative), and the forward-dynamics derivatives built on them likewise.
    use model::paper::{NQ, NU, NV};
    let generated = model::paper::Model::<f64>::default();
    let plain = Plain {
        inner: generated,
        flip: false,
    };
    let inputs = tests::random_states::<NU, NU>(SEED ^ 0xABCD, 20);
    for ((q, nu), (tau, a)) in tests::random_states::<NQ, NV>(SEED, 20).iter().zip(&inputs) {
        let (g, p) = (
            generated.reduced_dynamics_partials(q, nu, a, tau),
            plain.reduced_dynamics_partials(q, nu, a, tau),
        );
        let to_d = |m: &[f64], r: usize, c: usize| DMatrix::from_column_slice(r, c, m);
        for (e, what) in [
            (
                rel(&p.dr_dq, &to_d(g.dr_dq.as_slice(), NV, NQ), 0.0),
                "dr/dq",
            ),
            (
                rel(&p.dr_dnu, &to_d(g.dr_dnu.as_slice(), NV, NV), 0.0),
                "dr/dnu",
            ),
            (
                rel(&p.dqd_dq, &to_d(g.dqd_dq.as_slice(), NQ, NQ), 0.0),
                "d(S nu)/dq",
            ),
        ] {
            assert!(
                e < 1e-7,
                "default {what} differs from the generated one by {e:e}"
            );
        }
        let (g, p) = (
            generated
                .reduced_forward_dynamics_derivatives(q, nu, tau)
                .expect("generated"),
            plain
                .reduced_forward_dynamics_derivatives(q, nu, tau)
                .expect("default"),
        );
        let e = rel(
            &p.dnudot_dq,
            &to_d(g.dnudot_dq.as_slice(), NV, NQ),
            g.nudot.amax(),
        );
        assert!(
            e < 1e-7,
            "default dnudot/dq differs from the generated one by {e:e}"
        );
        let e = rel(
            &p.dnudot_dnu,
            &to_d(g.dnudot_dnu.as_slice(), NV, NV),
            g.nudot.amax(),
        );
        assert!(
            e < 1e-7,
            "default dnudot/dnu differs from the generated one by {e:e}"
        );
    }
}

#[test]
fn no_derivatives_without_a_positive_definite_mbar_or_at_a_non_finite_state() {
    use model::paper::{NQ, NU, NV};
    let generated = model::paper::Model::<f64>::default();
    let flipped = Plain {
        inner: generated,
        flip: true,
    };
    let (q, nu) = tests::random_states::<NQ, NV>(SEED, 1)[0];
    let tau = SVector::<f64, NU>::repeat(1.0);
    assert!(
        generated
            .reduced_forward_dynamics_derivatives(&q, &nu, &tau)
            .is_some()
    );
    assert!(
        flipped
            .reduced_forward_dynamics_derivatives(&q, &nu, &tau)
            .is_none()
    );
    let mut bad = q;
    bad[3] = f64::NAN;
    assert!(
        generated
            .reduced_forward_dynamics_derivatives(&bad, &nu, &tau)
            .is_none()
    );
    let mut bad_tau = tau;
    bad_tau[0] = f64::INFINITY;
    assert!(
        generated
            .reduced_forward_dynamics_derivatives(&q, &nu, &bad_tau)
            .is_none()
    );
}

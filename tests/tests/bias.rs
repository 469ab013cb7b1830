//! The generated contracted terms equal the matrices they contract, at random states of every robot,
//! and the full-coordinate bias C qd + G equals the independent oracle's recursive Newton-Euler.
//!
//! `reduced_bias` must equal Cbar(q, nu) nu + Gbar(q) and `reduced_forward_terms` must equal
//! (Mbar, Cbar nu + Gbar, Bbar, S nu), each formed from the separately generated functions (which the
//! oracle tests check against the numeric rigid-body model). The tolerance is relative to the size of
//! the terms summed in each entry, sum_j |Cbar_ij nu_j| + |Gbar_i|, so it scales with the robot.

use model::Dynamics;
use nalgebra::{DVector, SVector};

/// Seed of this file's random states.
const SEED: u64 = 0x2545_F491_4F6C_DD1D;

/// Relative rounding allowance of one entry against its scale.
const REL: f64 = 1e-12;

fn check<D, const NQ: usize, const NV: usize, const NU: usize, const NC: usize>(m: &D)
where
    D: Dynamics<f64, NQ, NV, NU, NC>,
{
    for (q, nu) in tests::random_states::<NQ, NV>(SEED, 50) {
        let cbar = m.reduced_coriolis_matrix(&q, &nu);
        let gbar = m.reduced_gravity_vector(&q);
        let expected = cbar * nu + gbar;
        let scale: SVector<f64, NV> = SVector::from_fn(|i, _| {
            (0..NV).map(|j| (cbar[(i, j)] * nu[j]).abs()).sum::<f64>() + gbar[i].abs()
        });
        let bias = m.reduced_bias(&q, &nu);
        let f = m.reduced_forward_terms(&q, &nu);
        for i in 0..NV {
            let tol = REL * (1.0 + scale[i]);
            assert!(
                (bias[i] - expected[i]).abs() <= tol,
                "{}: reduced_bias[{i}] = {} but Cbar nu + Gbar = {} at q = {q:?}, nu = {nu:?}",
                D::NAME,
                bias[i],
                expected[i]
            );
            assert!(
                (f.bias[i] - expected[i]).abs() <= tol,
                "{}: forward-terms bias[{i}] = {} but Cbar nu + Gbar = {}",
                D::NAME,
                f.bias[i],
                expected[i]
            );
        }
        let close = |a: f64, b: f64| (a - b).abs() <= REL * (1.0 + a.abs().max(b.abs()));
        let mbar = m.reduced_mass_matrix(&q);
        assert!(
            f.mbar.iter().zip(mbar.iter()).all(|(a, b)| close(*a, *b)),
            "{}: Mbar",
            D::NAME
        );
        let bbar = m.reduced_input_matrix(&q);
        assert!(
            f.bbar.iter().zip(bbar.iter()).all(|(a, b)| close(*a, *b)),
            "{}: Bbar",
            D::NAME
        );
        let qd = m.null_space(&q) * nu;
        assert!(
            f.qd.iter().zip(qd.iter()).all(|(a, b)| close(*a, *b)),
            "{}: S nu",
            D::NAME
        );
    }
}

#[test]
fn reduced_bias_equals_cbar_nu_plus_gbar_on_the_small_robots() {
    check(&model::paper::Model::<f64>::default());
    check(&model::offset_base::Model::<f64>::default());
}

#[test]
fn reduced_bias_equals_cbar_nu_plus_gbar_on_the_arms() {
    // A 10-coordinate and a 13-coordinate robot: the contraction must hold beyond the paper's robot.
    check(&model::arm7::Model::<f64>::default());
    check(&model::big13::Model::<f64>::default());
}

#[test]
fn the_default_reduced_bias_equals_the_generated_one() {
    // The trait's default (Cbar formed, then multiplied) on a wrapper that overrides nothing must agree
    // with the generated contraction, so a hand-written model gets the same physics.
    use model::paper::{NC, NQ, NU, NV};
    struct Plain(model::paper::Model<f64>);
    // Only the required methods are forwarded; `reduced_bias` and `reduced_forward_terms` use the defaults.
    impl Dynamics<f64, NQ, NV, NU, NC> for Plain {
        const NAME: &'static str = "plain";
        const COORDINATES: [&'static str; NQ] = model::paper::COORDINATES;
        const VELOCITIES: [&'static str; NV] = model::paper::VELOCITIES;
        const INPUTS: [&'static str; NU] = model::paper::INPUTS;
        const ARM_JOINTS: &'static [model::ArmJoint] = &model::paper::ARM_JOINTS;
        const WHEEL_JOINTS: [model::ArmJoint; 2] = model::paper::WHEEL_JOINTS;
        const PARAM_NAMES: &'static [&'static str] = &[];
        fn wheel_radius(&self) -> f64 {
            self.0.wheel_radius()
        }
        fn axle_half_length(&self) -> f64 {
            self.0.axle_half_length()
        }
        fn axle_offset(&self) -> [f64; 2] {
            self.0.axle_offset()
        }
        fn wheel_signs(&self) -> [f64; 2] {
            self.0.wheel_signs()
        }
        fn mass_matrix(&self, q: &SVector<f64, NQ>) -> nalgebra::SMatrix<f64, NQ, NQ> {
            self.0.mass_matrix(q)
        }
        fn coriolis_matrix(
            &self,
            q: &SVector<f64, NQ>,
            qd: &SVector<f64, NQ>,
        ) -> nalgebra::SMatrix<f64, NQ, NQ> {
            self.0.coriolis_matrix(q, qd)
        }
        fn gravity_vector(&self, q: &SVector<f64, NQ>) -> SVector<f64, NQ> {
            self.0.gravity_vector(q)
        }
        fn constraint_matrix(&self, q: &SVector<f64, NQ>) -> nalgebra::SMatrix<f64, NC, NQ> {
            self.0.constraint_matrix(q)
        }
        fn null_space(&self, q: &SVector<f64, NQ>) -> nalgebra::SMatrix<f64, NQ, NV> {
            self.0.null_space(q)
        }
        fn input_matrix(&self, q: &SVector<f64, NQ>) -> nalgebra::SMatrix<f64, NQ, NU> {
            self.0.input_matrix(q)
        }
        fn reduced_mass_matrix(&self, q: &SVector<f64, NQ>) -> nalgebra::SMatrix<f64, NV, NV> {
            self.0.reduced_mass_matrix(q)
        }
        fn reduced_coriolis_matrix(
            &self,
            q: &SVector<f64, NQ>,
            nu: &SVector<f64, NV>,
        ) -> nalgebra::SMatrix<f64, NV, NV> {
            self.0.reduced_coriolis_matrix(q, nu)
        }
        fn reduced_gravity_vector(&self, q: &SVector<f64, NQ>) -> SVector<f64, NV> {
            self.0.reduced_gravity_vector(q)
        }
        fn reduced_input_matrix(&self, q: &SVector<f64, NQ>) -> nalgebra::SMatrix<f64, NV, NU> {
            self.0.reduced_input_matrix(q)
        }
    }
    let generated = model::paper::Model::<f64>::default();
    let plain = Plain(generated);
    for (q, nu) in tests::random_states::<NQ, NV>(SEED, 20) {
        let a = generated.reduced_bias(&q, &nu);
        let b = plain.reduced_bias(&q, &nu);
        let c = plain.reduced_forward_terms(&q, &nu);
        for i in 0..NV {
            let tol = REL * (1.0 + a[i].abs().max(b[i].abs()));
            assert!(
                (a[i] - b[i]).abs() <= tol && (a[i] - c.bias[i]).abs() <= tol,
                "entry {i}: {a} vs {b}"
            );
        }
    }
}

/// `bias(q, qd)` against the oracle: C qd + G = T^T (RNEA_f(q_f, T qd, 0) + M_f Tdot qd), where
/// RNEA_f(q_f, qd_f, 0) = C_f qd_f + G_f is the full tree's recursive Newton-Euler pass (exact, no
/// finite differences) and T, Tdot the numeric wheel folding. The velocities are arbitrary (not on the
/// constraint), since C qd + G is defined for every qd. The tolerance is relative to the robot's own
/// scale |M_f| |qd_f|^2 + |G|; the generated `bias` must also equal its own C qd + G to rounding.
fn check_full_bias<D, const NQ: usize, const NV: usize, const NU: usize, const NC: usize>(
    m: &D,
    robot: &str,
) -> f64
where
    D: Dynamics<f64, NQ, NV, NU, NC>,
{
    let yaml = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../model/robots")
        .join(robot)
        .join("robot.yaml");
    let desc = codegen::description::load(&yaml).expect("checked-in description loads");
    let oracle = tests::oracle::Oracle::new(&desc);
    let mut worst = 0.0_f64;
    for (q, qd) in tests::random_states::<NQ, NQ>(SEED ^ 0x9E37_79B9, 30) {
        let (q_s, qd_s) = (q.as_slice(), qd.as_slice());
        let q_f = oracle.full_coords(q_s);
        let t = oracle.fold(q_s);
        let qd_v = DVector::from_column_slice(qd_s);
        let qd_f = &t * &qd_v;
        let m_f = oracle.mass_full(&q_f);
        let rnea = oracle.bias_full(&q_f, qd_f.as_slice());
        let expected = t.transpose() * (&rnea + &m_f * (oracle.fold_dot(q_s, qd_s) * &qd_v));
        let g = oracle.g(q_s);
        let scale = m_f.amax() * qd_f.amax().powi(2) + g.amax() + 1e-12;
        let bias = m.bias(&q, &qd);
        let formed = m.coriolis_matrix(&q, &qd) * qd + m.gravity_vector(&q);
        for i in 0..NQ {
            let err = (bias[i] - expected[i]).abs() / scale;
            worst = worst.max(err);
            assert!(
                err <= 1e-10,
                "{}: bias[{i}] = {} but the oracle's T^T (RNEA + M_f Tdot qd) = {} (relative {err:e}) at q = {q:?}, qd = {qd:?}",
                D::NAME,
                bias[i],
                expected[i]
            );
            assert!(
                (bias[i] - formed[i]).abs() <= REL * scale,
                "{}: bias[{i}] = {} but its own C qd + G = {}",
                D::NAME,
                bias[i],
                formed[i]
            );
        }
    }
    worst
}

#[test]
fn full_bias_equals_the_oracle_rnea_on_every_robot() {
    let worst = [
        check_full_bias(&model::paper::Model::<f64>::default(), "paper"),
        check_full_bias(&model::offset_base::Model::<f64>::default(), "offset_base"),
        check_full_bias(&model::arm7::Model::<f64>::default(), "arm7"),
        check_full_bias(&model::big13::Model::<f64>::default(), "big13"),
    ];
    eprintln!(
        "largest relative difference from the oracle (paper, offset_base, arm7, big13): {worst:?}"
    );
}

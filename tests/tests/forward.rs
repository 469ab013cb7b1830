//! The generated forward dynamics, inverse dynamics and sparse factorisation of Mbar, for every robot in
//! model/robots, against the independent numeric oracle and against what the kinematic tree predicts.
//!
//! - `reduced_forward_dynamics(q, nu, tau)` against the oracle twice: the full tree's constrained
//!   acceleration (wheels as joints, rolling constraints by Lagrange multipliers, RNEA bias) mapped to
//!   nudot = S_f^+ (qdd_f - Sdot_f nu), and the oracle's own reduced terms solved,
//!   Mbar^-1 (Bbar tau - Cbar nu - Gbar); both relative to the size of the accelerations.
//! - `inverse_dynamics(q, nu, forward(q, nu, tau)) = tau` (Bbar has full column rank for every robot).
//! - `reduced_mass_factor`: L unit lower triangular, D positive, L^T D L = Mbar to rounding relative to
//!   max |Mbar|; L_kj exactly zero unless coordinate j is an ancestor of coordinate k in the reduced tree
//!   (v, then omega, then the arm joints as the description chains them).

use codegen::description::{Robot, load};
use model::Dynamics;
use nalgebra::{DMatrix, DVector, SVector};
use tests::oracle::Oracle;

/// Seed of this file's random states.
const SEED: u64 = 0x9E37_79B9_7F4A_7C15;
/// States per robot.
const STATES: usize = 12;

/// Worst relative difference max|x - y| / max(max|y|, floor).
fn rel(got: &[f64], want: &[f64], floor: f64) -> f64 {
    let err = got
        .iter()
        .zip(want)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    let scale = want.iter().fold(floor, |m, b| m.max(b.abs()));
    err / scale
}

/// `anc[k][j]`: whether velocity coordinate j is an ancestor of k in the reduced tree. v (0) is the root,
/// omega (1) its child, every arm joint whose chain reaches the base a descendant of omega, and an arm
/// joint a descendant of the arm joints between it and the base, read from the description's joints.
fn ancestors(robot: &Robot) -> Vec<Vec<bool>> {
    let nv = robot.arm_joints.len() + 2;
    let mut anc = vec![vec![false; nv]; nv];
    anc[1][0] = true;
    for (a, &j) in robot.arm_joints.iter().enumerate() {
        let k = a + 2;
        anc[k][0] = true;
        anc[k][1] = true;
        // Walk up from the joint's parent link through the joints whose child it is.
        let mut link = robot.joints[j].parent;
        while link != robot.base_link {
            let Some(up) = robot.joints.iter().position(|x| x.child == link) else {
                break;
            };
            if let Some(b) = robot.arm_joints.iter().position(|&x| x == up) {
                anc[k][b + 2] = true;
            }
            link = robot.joints[up].parent;
        }
    }
    anc
}

/// nudot from the oracle's full-tree KKT system: qdd_f = S_f nudot + Sdot_f nu with S_f = T S.
fn oracle_kkt(o: &Oracle, q: &[f64], nu: &[f64], tau: &[f64]) -> DVector<f64> {
    let nu_v = DVector::from_column_slice(nu);
    let (t, s) = (o.fold(q), o.s(q));
    let qd = &s * &nu_v;
    let s_f = &t * &s;
    let sdot_f = o.fold_dot(q, qd.as_slice()) * &s + &t * o.s_dot(q, nu);
    let q_f = o.full_coords(q);
    let qd_f = &s_f * &nu_v;
    let qdd_f = o
        .constrained_acceleration_full(&q_f, qd_f.as_slice(), tau)
        .expect("KKT system is regular");
    let rhs = qdd_f - sdot_f * &nu_v;
    // S_f has full column rank: the least-squares solution is the exact one.
    (s_f.transpose() * &s_f)
        .cholesky()
        .expect("S_f has full column rank")
        .solve(&(s_f.transpose() * rhs))
}

/// nudot from the oracle's reduced terms: Mbar^-1 (Bbar tau - Cbar nu - Gbar).
fn oracle_reduced(o: &Oracle, q: &[f64], nu: &[f64], tau: &[f64]) -> DVector<f64> {
    let rhs = o.bbar(q) * DVector::from_column_slice(tau)
        - o.cbar(q, nu) * DVector::from_column_slice(nu)
        - o.gbar(q);
    o.mbar(q)
        .cholesky()
        .expect("Mbar is positive definite")
        .solve(&rhs)
}

/// Every check of this file on robot `m` described by `robot`.
fn check<D, const NQ: usize, const NV: usize, const NU: usize, const NC: usize>(
    m: &D,
    robot: &Robot,
    nonzeros: usize,
) where
    D: Dynamics<f64, NQ, NV, NU, NC>,
{
    let name = D::NAME;
    let o = Oracle::new(robot);
    let anc = ancestors(robot);
    let taus = tests::random_states::<NU, NU>(SEED ^ 0xA5A5, STATES);
    let (mut worst_kkt, mut worst_red, mut worst_inv, mut worst_fac) =
        (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for ((q, nu), (tau, _)) in tests::random_states::<NQ, NV>(SEED, STATES)
        .into_iter()
        .zip(taus)
    {
        let got = m
            .reduced_forward_dynamics(&q, &nu, &tau)
            .unwrap_or_else(|| panic!("{name}: forward dynamics failed at q = {q:?}"));
        let kkt = oracle_kkt(&o, q.as_slice(), nu.as_slice(), tau.as_slice());
        let red = oracle_reduced(&o, q.as_slice(), nu.as_slice(), tau.as_slice());
        // The accelerations' own scale; the floor keeps a state with nearly balanced forces meaningful.
        let r_kkt = rel(got.as_slice(), kkt.as_slice(), 1e-3 * (1.0 + kkt.amax()));
        let r_red = rel(got.as_slice(), red.as_slice(), 1e-3 * (1.0 + red.amax()));
        assert!(
            r_kkt < 1e-9,
            "{name}: forward dynamics {got:?} differs from the oracle's full-tree KKT {kkt:?} by {r_kkt:e} (relative) at q = {q:?}, nu = {nu:?}"
        );
        assert!(
            r_red < 1e-9,
            "{name}: forward dynamics differs from the oracle's reduced solve by {r_red:e} at q = {q:?}"
        );
        worst_kkt = worst_kkt.max(r_kkt);
        worst_red = worst_red.max(r_red);

        let back = m
            .inverse_dynamics(&q, &nu, &got)
            .unwrap_or_else(|| panic!("{name}: inverse dynamics failed"));
        // Against the torques and the bias torques the inverse had to cancel.
        let bias = m
            .inverse_dynamics(&q, &nu, &SVector::zeros())
            .unwrap_or_else(|| panic!("{name}: inverse dynamics failed"));
        let floor = tau.amax().max(bias.amax());
        let r_inv = rel(back.as_slice(), tau.as_slice(), floor);
        assert!(
            r_inv < 1e-12,
            "{name}: inverse(forward(tau)) = {back:?}, tau = {tau:?}: {r_inv:e}"
        );
        worst_inv = worst_inv.max(r_inv);

        let mbar = m.reduced_mass_matrix(&q);
        let f = m
            .reduced_mass_factor(&q)
            .unwrap_or_else(|| panic!("{name}: Mbar not factored"));
        assert!(f.d.iter().all(|x| *x > 0.0), "{name}: D = {:?}", f.d);
        for (k, row) in anc.iter().enumerate() {
            assert_eq!(f.l[(k, k)], 1.0, "{name}: L[{k}][{k}]");
            for j in k + 1..NV {
                assert_eq!(f.l[(k, j)], 0.0, "{name}: L[{k}][{j}] above the diagonal");
            }
            for (j, is_ancestor) in row.iter().enumerate().take(k) {
                if !is_ancestor {
                    assert_eq!(
                        f.l[(k, j)],
                        0.0,
                        "{name}: L[{k}][{j}] = {} but {} is not an ancestor of {}",
                        f.l[(k, j)],
                        D::VELOCITIES[j],
                        D::VELOCITIES[k]
                    );
                }
            }
        }
        let r_fac = (f.product() - mbar).amax() / mbar.amax();
        assert!(
            r_fac < 1e-13,
            "{name}: L^T D L - Mbar = {r_fac:e} of max |Mbar|"
        );
        worst_fac = worst_fac.max(r_fac);
        // The solve inverts Mbar.
        let x = m.solve_reduced_mass(&f, &tau.fixed_rows::<NV>(0).into_owned());
        let r_sol = rel((mbar * x).as_slice(), &tau.as_slice()[..NV], 1e-12);
        assert!(r_sol < 1e-12, "{name}: Mbar solve residual {r_sol:e}");
    }
    let tree: usize = (0..NV)
        .map(|k| anc[k][..k].iter().filter(|a| **a).count())
        .sum();
    assert!(
        nonzeros <= tree,
        "{name}: L has {nonzeros} structural nonzeros, the tree allows {tree}"
    );
    println!(
        "{name}: forward vs KKT {worst_kkt:.1e}, vs reduced oracle {worst_red:.1e}, inverse {worst_inv:.1e}, \
         L^T D L {worst_fac:.1e}; L nonzeros {nonzeros} (tree {tree}, dense {})",
        NV * (NV - 1) / 2
    );
}

#[test]
fn forward_inverse_and_factor_of_every_robot() {
    for (name, yaml) in tests::robots() {
        let robot = load(&yaml).unwrap_or_else(|e| panic!("{e}"));
        model::dispatch!(name.as_str(), m => {
            check::<_, { m::NQ }, { m::NV }, { m::NU }, { m::NC }>(
                &m::Model::<f64>::default(),
                &robot,
                m::MASS_FACTOR_NONZEROS,
            );
        }, _ => panic!("{name} is in model/robots but not generated"));
    }
}

/// The branching robot's factor is sparse where its tree branches: the head (pan, tilt) and the arm
/// share only the torso and the base, so L has zeros between them and fewer nonzeros than a dense
/// factor.
#[test]
fn branching_robot_factor_is_sparse() {
    use model::big13 as m;
    let dense = m::NV * (m::NV - 1) / 2;
    assert!(
        m::MASS_FACTOR_NONZEROS < dense,
        "{} of {dense}",
        m::MASS_FACTOR_NONZEROS
    );
    let model = m::Model::<f64>::default();
    let (q, _) = tests::random_states::<{ m::NQ }, { m::NV }>(SEED, 1)[0];
    let f = model.reduced_mass_factor(&q).expect("factor");
    let nonzero = (0..m::NV)
        .map(|k| (0..k).filter(|&j| f.l[(k, j)] != 0.0).count())
        .sum::<usize>();
    assert_eq!(
        nonzero,
        m::MASS_FACTOR_NONZEROS,
        "every structural nonzero is nonzero at a random state"
    );
}

/// A matrix that is not positive definite, or whose pivots are not finite, is refused, by the
/// generated factor and by the default.
#[test]
fn non_positive_pivot_is_none_not_nan() {
    use model::big13 as m;
    let model = m::Model::<f64>::default();
    let (q, _) = tests::random_states::<{ m::NQ }, { m::NV }>(SEED, 1)[0];
    let mut bad = model.reduced_mass_matrix(&q);
    bad[(11, 11)] = -1.0;
    assert!(model.factor_reduced_mass(&bad).is_none());
    assert!(model::MassFactor::dense(&bad).is_none());
    let mut nan = model.reduced_mass_matrix(&q);
    nan[(0, 0)] = f64::NAN;
    assert!(model.factor_reduced_mass(&nan).is_none());
    // An infinite pivot is positive but not finite: the last pivot is the entry itself, the first
    // is an infinity reached through the elimination.
    for k in [11, 0] {
        let mut inf = model.reduced_mass_matrix(&q);
        inf[(k, k)] = f64::INFINITY;
        assert!(model.factor_reduced_mass(&inf).is_none(), "pivot {k}");
    }
    // The dense default agrees with the generated sparse factor.
    let good = model.reduced_mass_matrix(&q);
    let (a, b) = (
        model.factor_reduced_mass(&good).expect("sparse"),
        model::MassFactor::dense(&good).expect("dense"),
    );
    let diff = DMatrix::from_column_slice(m::NV, m::NV, (a.l - b.l).as_slice()).amax();
    assert!(diff < 1e-12, "sparse and dense L differ by {diff:e}");
}

/// A model whose Mbar is not positive definite (every mass and moment of inertia negated) makes the
/// forward dynamics `None` and the simulator's plant report an error instead of integrating NaN.
#[test]
fn plant_reports_a_mass_matrix_that_is_not_positive_definite() {
    use model::paper as m;
    let mut p = m::Params::<f64>::default();
    for name in m::Params::<f64>::NAMES {
        if name.starts_with("m_")
            || name.starts_with("ixx_")
            || name.starts_with("iyy_")
            || name.starts_with("izz_")
        {
            let v = p.get_mut(name).expect("listed field");
            *v = -*v;
        }
    }
    let model = m::Model::new(p);
    let q = SVector::<f64, { m::NQ }>::from([0.1, 0.2, 0.3, 0.4, 0.5]);
    let zero = SVector::<f64, { m::NV }>::zeros();
    assert!(model.reduced_forward_dynamics(&q, &zero, &zero).is_none());
    assert!(model.reduced_mass_factor(&q).is_none());
    let mut plant = controller::sim::Plant::<_, 5, 4, 4, 1>::new(model, q).expect("dimensions");
    let err = plant
        .step(&SVector::zeros(), 1e-3)
        .expect_err("the plant refuses an indefinite Mbar");
    assert!(err.to_string().contains("not positive definite"), "{err}");
    assert_eq!(plant.state().q, q, "the state was not advanced");
}

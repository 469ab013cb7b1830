//! Rolling constraints from the wheel geometry, their rank, the wheel folding T(q), A(q) and S(q), numerically.
//!
//! Nothing here is written for one robot: each wheel's contact point (r below its centre, world z up) is a
//! point of the wheel body, and rolling without slip says its horizontal velocity, J_c(q_f) qd_f, vanishes.
//! Projected on the wheel's longitudinal and lateral directions this gives two rows per wheel; the stack
//! K(q_f) qd_f = 0 (4 x NQf) has its rank found by SVD.

use super::kinematics::Tree;
use nalgebra::{DMatrix, Matrix3, Vector3};

/// Exact derivative along a yaw rate of a quantity that depends on the configuration only through the base
/// yaw theta, as a first harmonic a + b cos theta + c sin theta: f'(theta) = (f(theta + pi/2) - f(theta - pi/2)) / 2.
///
/// T, S, A and K are such quantities (base-frame constants turned by the yaw: the wheels hang on the base and
/// the ground is flat), so this is exact to rounding, whereas a finite difference loses ~eps/h; with the
/// paper robot's 800 kg of apparent wheel inertia that loss alone would be visible in Cbar. Returns
/// thetadot * f'(theta); `index` is theta's position in `q`. The self-checks confirm the premise against
/// extrapolated finite differences along arbitrary directions.
pub fn yaw_derivative<F: Fn(&[f64]) -> DMatrix<f64>>(
    f: F,
    q: &[f64],
    index: usize,
    theta_rate: f64,
) -> DMatrix<f64> {
    let mut ahead = q.to_vec();
    let mut behind = q.to_vec();
    ahead[index] += std::f64::consts::FRAC_PI_2;
    behind[index] -= std::f64::consts::FRAC_PI_2;
    (f(&ahead) - f(&behind)) * (theta_rate / 2.0)
}

/// Relative singular-value threshold for numerical rank.
pub const RANK_TOL: f64 = 1e-9;

/// Axle geometry measured from the tree at q_f = 0 (base frame = world frame there).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Geometry {
    /// Axle midpoint (a_x, a_y) in the base frame, m.
    pub axle_offset: [f64; 2],
    /// Half the distance between the wheel centres l, m.
    pub axle_half_length: f64,
    /// s_R, s_L: +1 when the wheel joint axis points along +y of the base frame, -1 along -y.
    pub wheel_signs: [f64; 2],
    /// Wheel radius r, m.
    pub wheel_radius: f64,
}

impl Geometry {
    /// Measures the axle of `tree` with wheel radius `r`.
    pub fn measure(tree: &Tree, r: f64) -> Geometry {
        let poses = tree.poses(&vec![0.0; tree.nqf]);
        let [cr, cl] = tree.wheels.map(|w| poses[w].origin);
        let mid = (cr + cl) / 2.0;
        Geometry {
            axle_offset: [mid.x, mid.y],
            axle_half_length: (cr - cl).xy().norm() / 2.0,
            wheel_signs: tree.wheels.map(|w| poses[w].axis.y.signum()),
            wheel_radius: r,
        }
    }
}

/// Rolling constraint matrix K(q_f) (4 x NQf): for each wheel (right, left) the longitudinal and the lateral
/// velocity of the wheel's material point at the contact c_w - r z, i.e. rows d^T J_v(contact) for the two
/// horizontal directions d perpendicular and parallel to the wheel axis.
pub fn rolling(tree: &Tree, q_f: &[f64], r: f64) -> DMatrix<f64> {
    let poses = tree.poses(q_f);
    let mut k = DMatrix::zeros(4, tree.nqf);
    for (w, &body) in tree.wheels.iter().enumerate() {
        let contact = poses[body].origin - Vector3::z() * r;
        let (jv, _) = tree.point_jacobian(&poses, body, &contact);
        let axis = poses[body].axis;
        let lateral = Vector3::new(axis.x, axis.y, 0.0).normalize();
        let longitudinal = lateral.cross(&Vector3::z());
        for (row, d) in [longitudinal, lateral].iter().enumerate() {
            let d = DMatrix::from_column_slice(1, 3, d.as_slice());
            k.set_row(2 * w + row, &(d * &jv).row(0));
        }
    }
    k
}

/// Numerical rank of a matrix: singular values above RANK_TOL times the largest.
pub fn rank(m: &DMatrix<f64>) -> usize {
    let sv = m.singular_values();
    let max = sv.max();
    sv.iter().filter(|&&s| s > RANK_TOL * max).count()
}

/// Index in q_f of coordinate i of q (wheels sit at 3 and 4).
pub fn full_index(i: usize) -> usize {
    if i < 3 { i } else { i + 2 }
}

/// Wheel folding T(q) ((NQ+2) x NQ) with qd_f = T qd: identity on (x, y, theta, q_r), and the wheel rows
/// W = -K_phi^+ K_q, the least-squares solution of the rolling rows K_phi phidot + K_q qd = 0
/// (exact for the longitudinal rows, on which alone phidot acts).
pub fn fold(tree: &Tree, q_f: &[f64], r: f64) -> DMatrix<f64> {
    let nq = tree.nqf - 2;
    let k = rolling(tree, q_f, r);
    let k_phi = k.columns(3, 2).into_owned();
    let k_q = DMatrix::from_fn(4, nq, |i, j| k[(i, full_index(j))]);
    let w = k_phi
        .svd(true, true)
        .solve(&(-k_q), RANK_TOL)
        .expect("svd with u and v computed");
    let mut t = DMatrix::zeros(tree.nqf, nq);
    for j in 0..nq {
        t[(full_index(j), j)] = 1.0;
    }
    t.rows_mut(3, 2).copy_from(&w);
    t
}

/// The no-slip constraints left on q after folding: an orthonormal basis of the row space of K T (NC x NQ),
/// found by SVD. For NC = 1 it is normalised as docs/design.md does, A = [-sin theta, cos theta, a_x, 0...]:
/// unit (x, y) part, signed so that it points along the base frame's +y axis.
pub fn no_slip(tree: &Tree, q_f: &[f64], r: f64) -> DMatrix<f64> {
    let kt = rolling(tree, q_f, r) * fold(tree, q_f, r);
    let svd = kt.svd(false, true);
    let v_t = svd.v_t.expect("v_t computed");
    let max = svd.singular_values.max();
    let rows: Vec<usize> = (0..svd.singular_values.len())
        .filter(|&i| svd.singular_values[i] > RANK_TOL * max)
        .collect();
    let mut a = DMatrix::from_fn(rows.len(), v_t.ncols(), |i, j| v_t[(rows[i], j)]);
    if rows.len() == 1 {
        let theta = q_f[2];
        let along_y = -theta.sin() * a[(0, 0)] + theta.cos() * a[(0, 1)];
        let planar = (a[(0, 0)].powi(2) + a[(0, 1)].powi(2)).sqrt();
        a *= along_y.signum() / planar;
    }
    a
}

/// S(q) (NQ x NV) spanning the null space of A in the coordinates nu = (v, omega, qd_r): S_v solves
/// [A_v; V_v; e_theta] S_v = [0 0; 1 0; 0 1], where V_v qd gives v, the forward speed (along the base x axis)
/// of the axle midpoint, and e_theta qd = omega; S = blockdiag(S_v, I_n). Requires NC = 1.
pub fn null_space(tree: &Tree, q_f: &[f64], r: f64, geometry: &Geometry) -> DMatrix<f64> {
    let nq = tree.nqf - 2;
    let a = no_slip(tree, q_f, r);
    let poses = tree.poses(q_f);
    let base = &poses[tree.base];
    let [ax, ay] = geometry.axle_offset;
    let mid = base.origin + base.rotation * Vector3::new(ax, ay, 0.0);
    let (jv, _) = tree.point_jacobian(&poses, tree.base, &mid);
    let forward = base.rotation * Vector3::x();
    let mut n = Matrix3::zeros();
    for j in 0..3 {
        n[(0, j)] = a[(0, j)];
        n[(1, j)] = forward.dot(&jv.column(j).fixed_rows::<3>(0).into_owned());
    }
    n[(2, 2)] = 1.0;
    let rhs = nalgebra::Matrix3x2::new(0.0, 0.0, 1.0, 0.0, 0.0, 1.0);
    let s_v = n
        .lu()
        .solve(&rhs)
        .expect("A, v and omega are independent for a differential drive");
    let mut s = DMatrix::zeros(nq, nq - 1);
    for i in 0..3 {
        for j in 0..2 {
            s[(i, j)] = s_v[(i, j)];
        }
    }
    for k in 3..nq {
        s[(k, k - 1)] = 1.0;
    }
    s
}

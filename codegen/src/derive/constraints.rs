//! Rolling and no-slip constraints from the wheel geometry: rank, T, A and S.
//!
//! Each wheel w touches the ground at rho_w = c_w - r z (base frame). With the base
//! velocity u = R_z(theta)^T (xd, yd) and omega = thetadot, the contact point moves with
//! u + omega z x rho_w + phidot_w k_w x (-r z); its two horizontal components must vanish.
//! Stacking both wheels gives four rows in (u_x, u_y, omega, phidot_R, phidot_L): their
//! rank minus the two rolling rows (solved for phidot, which defines T) is the number of
//! no-slip constraints NC, whose rows form A. S spans the null space of A with
//! nu = (v, omega, qd_r), v the forward speed of the axle midpoint a.

use super::Geometry;
use super::kinematics::TreeKin;
use crate::Error;
use crate::description::Robot;
use crate::expr::{Arena, Id, Matrix};
use nalgebra::{DMatrix, Vector3};

/// Geometric tolerance (m, or unit-vector components) for the wheel layout checks.
const TOL: f64 = 1e-6;

/// T (NF x NQ), A (NC x NQ), S (NQ x NV) and the axle geometry.
#[derive(Clone, Debug)]
pub struct Constraints {
    /// Wheel folding: qd_f = T(q) qd.
    pub t: Matrix,
    /// No-slip constraint: A(q) qd = 0.
    pub a: Matrix,
    /// Null-space basis: qd = S(q) nu.
    pub s: Matrix,
    /// Axle geometry.
    pub geometry: Geometry,
}

fn invalid(robot: &Robot, joint: usize, problem: String) -> Error {
    Error::Invalid {
        path: robot.source.clone(),
        element: format!("joint '{}'", robot.joints[joint].name),
        problem,
    }
}

/// Numeric rank of `m` relative to its largest singular value.
fn rank(m: DMatrix<f64>) -> usize {
    let sv = m.singular_values();
    let top = sv.iter().cloned().fold(0.0, f64::max);
    sv.iter().filter(|&&x| x > TOL * top.max(1.0)).count()
}

/// Derives T, A, S from the wheel joints' geometry; `theta` is the yaw symbol, `r` the radius.
pub fn derive(
    ar: &mut Arena,
    robot: &Robot,
    kin: &TreeKin,
    theta: Id,
    r: Id,
) -> Result<Constraints, Error> {
    let n = robot.arm_joints.len();
    let (nq, nf) = (3 + n, 5 + n);
    let wheels = [robot.right_wheel, robot.left_wheel];
    let (c, k): (&[Vector3<f64>; 2], &[Vector3<f64>; 2]) = (&kin.wheel_centres, &kin.wheel_axes);
    let mut signs = [0.0; 2];
    for w in 0..2 {
        let axis = k[w].normalize();
        if axis.z.abs() > TOL || axis.x.abs() > TOL {
            return Err(invalid(
                robot,
                wheels[w],
                format!(
                    "wheel axis in the base frame is ({:.6}, {:.6}, {:.6}); it must lie along +y or -y",
                    axis.x, axis.y, axis.z
                ),
            ));
        }
        signs[w] = axis.y.signum();
    }
    if (c[0].z - c[1].z).abs() > TOL {
        return Err(invalid(
            robot,
            wheels[1],
            format!(
                "wheel centres at different heights ({} m and {} m)",
                c[0].z, c[1].z
            ),
        ));
    }
    // Stack the contact-velocity rows numerically (default radius) and find their rank.
    let r0 = robot.wheel_radius;
    let mut stack = DMatrix::zeros(4, 5);
    for w in 0..2 {
        let rho = c[w] - Vector3::z() * r0;
        let spin = k[w].normalize().cross(&(-Vector3::z() * r0));
        stack[(2 * w, 0)] = 1.0;
        stack[(2 * w, 2)] = -rho.y;
        stack[(2 * w, 3 + w)] = spin.x;
        stack[(2 * w + 1, 1)] = 1.0;
        stack[(2 * w + 1, 2)] = rho.x;
        stack[(2 * w + 1, 3 + w)] = spin.y;
    }
    let rolling = rank(stack.columns(3, 2).into_owned());
    let total = rank(stack.clone());
    if rolling != 2 || total != 3 {
        return Err(invalid(
            robot,
            wheels[1],
            format!(
                "the wheels' contact constraints have rank {total} (rolling part {rolling}); \
                 a differential drive needs two rolling and one no-slip constraint, \
                 i.e. both wheel centres on one axle (x = {} m and {} m)",
                c[0].x, c[1].x
            ),
        ));
    }
    let (cos, sin) = (ar.cos(theta), ar.sin(theta));
    let one = ar.num(1.0);
    // Rolling rows, solved for phidot_w: phidot_w = s_w (u_x - omega c_wy) / r,
    // u_x = cos(theta) xd + sin(theta) yd.
    let mut t = Matrix::zeros(ar, nf, nq);
    for i in 0..3 {
        t.set(i, i, one);
    }
    for j in 0..n {
        t.set(5 + j, 3 + j, one);
    }
    let rinv = ar.pow(r, -1);
    for w in 0..2 {
        let f = ar.num(signs[w]);
        let coef = ar.mul(&[f, rinv]);
        let row = [ar.mul(&[coef, cos]), ar.mul(&[coef, sin]), {
            let cy = ar.num(-c[w].y);
            ar.mul(&[coef, cy])
        }];
        for (col, v) in row.into_iter().enumerate() {
            t.set(3 + w, col, v);
        }
    }
    // The no-slip rows u_y + omega c_wx = 0 coincide (rank 1): keep the axle midpoint's.
    let ax = 0.5 * (c[0].x + c[1].x);
    let ay = 0.5 * (c[0].y + c[1].y);
    let mut a = Matrix::zeros(ar, 1, nq);
    let ns = ar.neg(sin);
    let axn = ar.num(ax);
    a.set(0, 0, ns);
    a.set(0, 1, cos);
    a.set(0, 2, axn);
    // qd = S nu: the midpoint moves with (v, 0) in the base frame, so the reference point
    // moves with u = (v + omega a_y, -omega a_x); rotate by R_z(theta).
    let mut s = Matrix::zeros(ar, nq, 2 + n);
    let (ayn, axneg) = (ar.num(ay), ar.num(-ax));
    let s01 = {
        let p = ar.mul(&[ayn, cos]);
        let q = ar.mul(&[axn, sin]);
        ar.add(&[p, q])
    };
    let s11 = {
        let p = ar.mul(&[ayn, sin]);
        let q = ar.mul(&[axneg, cos]);
        ar.add(&[p, q])
    };
    s.set(0, 0, cos);
    s.set(0, 1, s01);
    s.set(1, 0, sin);
    s.set(1, 1, s11);
    s.set(2, 1, one);
    for j in 0..n {
        s.set(3 + j, 2 + j, one);
    }
    let geometry = Geometry {
        wheel_radius: r,
        axle_half_length: 0.5 * (c[1].y - c[0].y),
        axle_offset: [ax, ay],
        wheel_signs: signs,
    };
    Ok(Constraints { t, a, s, geometry })
}

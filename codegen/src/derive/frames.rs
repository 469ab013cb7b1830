//! Joint frames for the recursion in [`super::crba`]: z along each joint axis, x along the common
//! normal to the next joint's axis where there is a choice.
//!
//! Link L's frame is F(L) = (link frame) Q_L with Q_L e_z = the axis of the joint moving L, so
//! the joint's own rotation is Rz(q). Any Q_L Rz(alpha) serves as well, and the choice decides how
//! sparse the constant part K = Q_P^T R_o Q_C of each joint transform E = K Rz(q) is. Writing K in
//! z-x-z angles, K = Rz(gamma) Rx(a) Rz(delta): the parent's twist alpha_P = gamma removes the left
//! factor (for one child per link, the first arm joint hanging from it), and the right one is a
//! constant offset of the joint angle, Rz(delta) Rz(q) = Rz(q + delta), whose cosine and sine cost
//! four products per joint. What is left, K = Rx(a), rotates a vector with four products instead
//! of nine, and the frame changes of a URDF with arbitrary `rpy` cost what those of an
//! axis-aligned one do (the Denavit-Hartenberg idea, found from the description). Axis-aligned
//! descriptions keep exact signed permutations and no offsets.

use super::kinematics::ARM0;
use crate::description::{JointKind, Robot};
use nalgebra::{Matrix3, Vector3};

/// A constant joint transform's parts: E = k Rz(q + offset), offset as (cos, sin), or None.
#[derive(Clone, Copy, Debug)]
pub struct JointFrame {
    /// The constant rotation K from the child's frame to the parent's (before the joint angle).
    pub k: Matrix3<f64>,
    /// A constant added to the joint angle, as its (cos, sin); None for zero or no rotation.
    pub offset: Option<(f64, f64)>,
}

/// A constant rotation Q whose third column is the unit axis k: exact signed permutations for
/// axes along +-x, +-y, +-z (the first column is the basis vector least aligned with k, made
/// orthogonal to it; the second is k x that).
pub fn axis_frame(k: &Vector3<f64>) -> Matrix3<f64> {
    let j = (0..3)
        .min_by(|&u, &v| k[u].abs().total_cmp(&k[v].abs()))
        .unwrap_or(0);
    let mut e = Vector3::zeros();
    e[j] = 1.0;
    let u = (e - k * k[j]).normalize();
    let v = k.cross(&u);
    Matrix3::from_columns(&[u, v, *k])
}

/// Rz from a cosine and a sine.
fn rz(c: f64, s: f64) -> Matrix3<f64> {
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

/// The outer angles of K = Rz(gamma) Rx(a) Rz(delta) as ((cos, sin) of gamma, of delta); gamma = 0
/// when the z axes are parallel (a = 0 or pi), where only gamma + delta is defined. Read from the
/// entries, so signed permutations give exact 0 and +-1.
fn zxz_outer(k: &Matrix3<f64>) -> ((f64, f64), (f64, f64)) {
    // sin a takes the sign that makes cos gamma >= 0, so that a twist about -x is not read as
    // a half turn about z on either side.
    let sa = k[(0, 2)].hypot(k[(1, 2)]);
    let sa = if k[(1, 2)] > 0.0 { -sa } else { sa };
    if sa.abs() > 1e-12 {
        (
            (-k[(1, 2)] / sa, k[(0, 2)] / sa),
            (k[(2, 1)] / sa, k[(2, 0)] / sa),
        )
    } else if k[(2, 2)] > 0.0 {
        ((1.0, 0.0), (k[(0, 0)], k[(1, 0)]))
    } else {
        ((1.0, 0.0), (k[(0, 0)], -k[(1, 0)]))
    }
}

/// Entries within rounding of 0 or +-1 made exact (products of the decomposition's rotations leave
/// residues of order 1e-17 where the result is a signed permutation or a twist about x).
fn snap(m: Matrix3<f64>) -> Matrix3<f64> {
    m.map(|v| {
        if v.abs() < 1e-14 {
            0.0
        } else if (v.abs() - 1.0).abs() < 1e-14 {
            v.signum()
        } else {
            v
        }
    })
}

/// Every link's Q_L (the base's is the identity: theta turns about its z and the world x, y rows
/// read its axes) and every joint's [`JointFrame`], in [`Robot::joints`] order; `coords` are the
/// joints' q_f indices.
pub fn joint_frames(robot: &Robot, coords: &[usize]) -> (Vec<Matrix3<f64>>, Vec<JointFrame>) {
    let nl = robot.links.len();
    let mut q0 = vec![Matrix3::identity(); nl];
    for j in &robot.joints {
        q0[j.child] = axis_frame(&j.axis.normalize());
    }
    let rotates = |i: usize| coords[i] >= ARM0 && robot.joints[i].kind != JointKind::Prismatic;
    // Each link's twist: gamma of its first rotating arm child, computed before any twist (the
    // child's own twist only multiplies K on the right).
    let mut frame = q0.clone();
    let mut twisted = vec![false; nl];
    for (i, j) in robot.joints.iter().enumerate() {
        let p = j.parent;
        if p == robot.base_link || twisted[p] || !rotates(i) {
            continue;
        }
        twisted[p] = true;
        let kpre = q0[p].transpose() * j.origin_rotation * q0[j.child];
        let ((cg, sg), _) = zxz_outer(&kpre);
        frame[p] = q0[p] * rz(cg, sg);
    }
    let joints = robot
        .joints
        .iter()
        .enumerate()
        .map(|(i, j)| {
            let k = frame[j.parent].transpose() * j.origin_rotation * frame[j.child];
            if !rotates(i) {
                return JointFrame {
                    k: snap(k),
                    offset: None,
                };
            }
            let (_, (cd, sd)) = zxz_outer(&k);
            let k = snap(k * rz(cd, sd).transpose());
            let offset = (!(cd == 1.0 && sd == 0.0)).then_some((cd, sd));
            JointFrame { k, offset }
        })
        .collect();
    (frame, joints)
}

#[cfg(test)]
mod tests {
    use super::{axis_frame, rz, snap, zxz_outer};
    use nalgebra::{Matrix3, Rotation3, Vector3};

    #[test]
    fn axis_frames_are_rotations_onto_the_axis() {
        let axes = [
            Vector3::new(0.3, -0.4, 0.866),
            Vector3::new(-1.0, 2.0, 0.5),
            Vector3::new(0.0, 0.0, -1.0),
        ];
        for k in axes.map(|v| v.normalize()) {
            let q = axis_frame(&k);
            assert!(
                (q.transpose() * q - Matrix3::identity()).norm() < 1e-15,
                "{q}"
            );
            assert!((q.determinant() - 1.0).abs() < 1e-15);
            assert!((q.column(2) - k).norm() < 1e-15);
        }
    }

    #[test]
    fn coordinate_axes_give_exact_signed_permutations() {
        for c in 0..3 {
            for sign in [1.0, -1.0] {
                let mut k = Vector3::zeros();
                k[c] = sign;
                let q = axis_frame(&k);
                assert!(q.iter().all(|&v| v == 0.0 || v.abs() == 1.0), "{q}");
                assert_eq!(q.determinant(), 1.0);
                assert_eq!(q.column(2).into_owned(), k);
            }
        }
    }

    #[test]
    fn zxz_outer_angles_leave_a_twist_about_x() {
        let rx = |a: f64| Rotation3::from_axis_angle(&Vector3::x_axis(), a).into_inner();
        let rzf = |a: f64| rz(a.cos(), a.sin());
        for (g, a, d) in [
            (0.3, 1.1, -0.7),
            (-2.0, 0.0, 0.4),
            (1.0, std::f64::consts::PI, 0.2),
        ] {
            let k = rzf(g) * rx(a) * rzf(d);
            let ((cg, sg), (cd, sd)) = zxz_outer(&k);
            let twist = rz(cg, sg).transpose() * k * rz(cd, sd).transpose();
            assert!((twist - rx(a)).norm() < 1e-14, "{twist}");
        }
        // A signed permutation stays exact.
        let k = Matrix3::new(0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0);
        let ((cg, sg), (cd, sd)) = zxz_outer(&k);
        let twist = rz(cg, sg).transpose() * k * rz(cd, sd).transpose();
        assert_eq!(snap(twist), twist);
        assert!(twist.iter().all(|&v| v == 0.0 || v.abs() == 1.0), "{twist}");
    }
}

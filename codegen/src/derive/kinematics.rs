//! Symbolic forward kinematics and Jacobians of the full tree, in the base frame.
//!
//! Everything is expressed in the base link frame, which only yaws in the
//! world: the mass matrix is invariant under that yaw, so the world-frame
//! rotation R_z(theta) enters only the coupling of (x, y) with the rest (see
//! [`check::lagrange`](super::check::lagrange)). World rotations and positions are built once per link
//! by the recursion R_C = R_P R_o Rot(axis, q), p_C = p_P + R_P p_o (+ z q for a
//! prismatic joint), and reused by every descendant, so Jacobians never need a
//! symbolic differentiation.

use super::params::ParamSet;
use crate::Error;
use crate::description::{JointKind, Robot};
use crate::expr::{Arena, Id, Matrix};

/// A 3-vector of expressions.
pub type V3 = [Id; 3];

/// Index of theta in q_f = (x, y, theta, phi_R, phi_L, q_r).
pub const THETA: usize = 2;
/// Index of the first arm coordinate in q_f.
pub const ARM0: usize = 5;

/// A joint on some body's path to the base, theta included as a revolute joint about base z.
#[derive(Clone, Debug)]
pub struct PathJoint {
    /// Index of its coordinate in q_f.
    pub coord: usize,
    /// Revolute (or continuous) rather than prismatic.
    pub revolute: bool,
    /// Unit axis in the base frame.
    pub axis: V3,
    /// A point on the axis (the joint frame origin) in the base frame.
    pub origin: V3,
}

/// Kinematics of one lumped body.
#[derive(Clone, Debug)]
pub struct BodyKin {
    /// Index in [`Robot::links`].
    pub link: usize,
    /// Columns of the base-frame centre-of-mass velocity Jacobian for q_f[2..] (coordinate, column).
    pub jv: Vec<(usize, V3)>,
    /// Columns of the body-frame angular velocity Jacobian (coordinate, column).
    pub jw: Vec<(usize, V3)>,
    /// Rotation of the link frame in the base frame (3 x 3).
    pub rot: Matrix,
    /// Centre of mass in the base frame.
    pub com: V3,
    /// Indices into [`TreeKin::joints`] of the joints from the base to this body (theta first).
    pub path: Vec<usize>,
}

/// The full tree's kinematics: one entry per link reachable from the base.
#[derive(Clone, Debug)]
pub struct TreeKin {
    /// Per body, in topological order (base first).
    pub bodies: Vec<BodyKin>,
    /// Every movable joint in the base frame, theta (about base z through the origin) first.
    pub joints: Vec<PathJoint>,
    /// Base-frame centre of each wheel joint (right, left).
    pub wheel_centres: [nalgebra::Vector3<f64>; 2],
    /// Base-frame unit spin axis of each wheel joint (right, left).
    pub wheel_axes: [nalgebra::Vector3<f64>; 2],
}

/// `m * v` for a 3 x 3 expression matrix.
pub fn mat_vec(a: &mut Arena, m: &Matrix, v: &V3) -> V3 {
    let mut out = [v[0]; 3];
    for (i, o) in out.iter_mut().enumerate() {
        let mut terms = Vec::with_capacity(3);
        for (k, &vk) in v.iter().enumerate() {
            let mik = m.get(i, k);
            if a.as_num(mik) != Some(0.0) && a.as_num(vk) != Some(0.0) {
                terms.push(a.mul(&[mik, vk]));
            }
        }
        *o = a.add(&terms);
    }
    out
}

/// `m^T * v` for a 3 x 3 expression matrix.
pub fn mat_t_vec(a: &mut Arena, m: &Matrix, v: &V3) -> V3 {
    mat_vec(a, &m.transpose(), v)
}

/// The cross product `u x v`.
pub fn cross(a: &mut Arena, u: &V3, v: &V3) -> V3 {
    let term = |a: &mut Arena, i: usize, j: usize| {
        let p = a.mul(&[u[i], v[j]]);
        let q = a.mul(&[u[j], v[i]]);
        a.sub(p, q)
    };
    [term(a, 1, 2), term(a, 2, 0), term(a, 0, 1)]
}

/// `u - v`.
pub fn sub(a: &mut Arena, u: &V3, v: &V3) -> V3 {
    [a.sub(u[0], v[0]), a.sub(u[1], v[1]), a.sub(u[2], v[2])]
}

/// `u + v`.
pub fn add(a: &mut Arena, u: &V3, v: &V3) -> V3 {
    [
        a.add(&[u[0], v[0]]),
        a.add(&[u[1], v[1]]),
        a.add(&[u[2], v[2]]),
    ]
}

/// The dot product `u . v`.
pub fn dot(a: &mut Arena, u: &V3, v: &V3) -> Id {
    let terms: Vec<Id> = (0..3).map(|k| a.mul(&[u[k], v[k]])).collect();
    a.add(&terms)
}

/// R_2(theta) (x, y) = (c x - s y, s x + c y) with c = cos theta, s = sin theta: how a base-frame
/// planar vector enters the world (x, y) rows of M_f and C_f.
pub fn yaw_rotate(a: &mut Arena, c: Id, s: Id, x: Id, y: Id) -> (Id, Id) {
    let (cx, sy, sx, cy) = (
        a.mul(&[c, x]),
        a.mul(&[s, y]),
        a.mul(&[s, x]),
        a.mul(&[c, y]),
    );
    (a.sub(cx, sy), a.add(&[sx, cy]))
}

/// A numeric vector as expressions.
pub fn num_v3(a: &mut Arena, v: &nalgebra::Vector3<f64>) -> V3 {
    [a.num(v[0]), a.num(v[1]), a.num(v[2])]
}

/// A numeric 3 x 3 matrix as expressions.
pub fn num_m3(a: &mut Arena, m: &nalgebra::Matrix3<f64>) -> Matrix {
    let mut out = Matrix::zeros(a, 3, 3);
    for i in 0..3 {
        for j in 0..3 {
            let v = a.num(m[(i, j)]);
            out.set(i, j, v);
        }
    }
    out
}

/// Rodrigues' rotation about the unit axis `k` by angle `q`:
/// R = cos q I + (1 - cos q) k k^T + sin q \[k\]x (3 x 3).
pub fn axis_rotation(a: &mut Arena, k: &nalgebra::Vector3<f64>, q: Id) -> Matrix {
    let (c, s) = (a.cos(q), a.sin(q));
    let skew = nalgebra::Matrix3::new(0.0, -k.z, k.y, k.z, 0.0, -k.x, -k.y, k.x, 0.0);
    let mut r = Matrix::zeros(a, 3, 3);
    for i in 0..3 {
        for j in 0..3 {
            let kk = k[i] * k[j];
            let delta = if i == j { 1.0 } else { 0.0 };
            let (t0, t1, t2) = (a.num(delta - kk), a.num(kk), a.num(skew[(i, j)]));
            let terms = [a.mul(&[c, t0]), t1, a.mul(&[s, t2])];
            let e = a.add(&terms);
            r.set(i, j, e);
        }
    }
    r
}

/// The q_f index of every movable joint, or an error naming a joint that is neither wheel nor arm.
pub fn joint_coords(robot: &Robot) -> Result<Vec<usize>, Error> {
    let mut coords = vec![usize::MAX; robot.joints.len()];
    coords[robot.right_wheel] = 3;
    coords[robot.left_wheel] = 4;
    for (k, &j) in robot.arm_joints.iter().enumerate() {
        coords[j] = ARM0 + k;
    }
    if let Some(j) = coords.iter().position(|&c| c == usize::MAX) {
        return Err(Error::Invalid {
            path: robot.source.clone(),
            element: format!("joint '{}'", robot.joints[j].name),
            problem: "movable joint is neither a driven wheel nor listed in `joints`".to_owned(),
        });
    }
    Ok(coords)
}

/// Forward kinematics of the tree with the wheel angles at zero (the wheels are
/// axisymmetric, so nothing depends on them); `q_arm` holds the symbols of q_f[5..].
pub fn tree(a: &mut Arena, robot: &Robot, p: &ParamSet, q_arm: &[Id]) -> Result<TreeKin, Error> {
    let coords = joint_coords(robot)?;
    let nl = robot.links.len();
    let mut rot: Vec<Option<Matrix>> = vec![None; nl];
    let mut pos: Vec<V3> = vec![[a.num(0.0); 3]; nl];
    let mut path: Vec<Vec<usize>> = vec![Vec::new(); nl];
    let mut waxes: Vec<Vec<(usize, V3)>> = vec![Vec::new(); nl];
    let mut joints: Vec<PathJoint> = Vec::new();
    let (zero, one) = (a.num(0.0), a.num(1.0));
    let b = robot.base_link;
    rot[b] = Some(Matrix::identity(a, 3));
    joints.push(PathJoint {
        coord: THETA,
        revolute: true,
        axis: [zero, zero, one],
        origin: [zero; 3],
    });
    path[b] = vec![0];
    waxes[b] = vec![(THETA, [zero, zero, one])];
    let mut order = vec![b];
    let mut wheel_centres = [nalgebra::Vector3::zeros(); 2];
    let mut wheel_axes = [nalgebra::Vector3::zeros(); 2];
    for (ji, joint) in robot.joints.iter().enumerate() {
        let (pa, ch) = (joint.parent, joint.child);
        let rp = rot[pa].clone().ok_or_else(|| Error::Invalid {
            path: robot.source.clone(),
            element: format!("joint '{}'", joint.name),
            problem: "parent link is not reached from the base before this joint".to_owned(),
        })?;
        let axis = joint.axis.normalize();
        let coord = coords[ji];
        let ro = num_m3(a, &joint.origin_rotation);
        let po = num_v3(a, &joint.origin_translation);
        let axis_parent = num_v3(a, &(joint.origin_rotation * axis));
        let z = mat_vec(a, &rp, &axis_parent);
        let rpo = mat_vec(a, &rp, &po);
        let o = add(a, &pos[pa], &rpo);
        if coord == 3 || coord == 4 {
            wheel_centres[coord - 3] = joint.origin_translation;
            wheel_axes[coord - 3] = joint.origin_rotation * axis;
        }
        let revolute = joint.kind != JointKind::Prismatic;
        // Wheels sit at phi = 0: their rotation is then the identity.
        let rel = if coord >= ARM0 && revolute {
            let r = axis_rotation(a, &axis, q_arm[coord - ARM0]);
            ro.mul(a, &r)
        } else {
            ro
        };
        rot[ch] = Some(rp.mul(a, &rel));
        pos[ch] = if revolute || coord < ARM0 {
            o
        } else {
            let zq: V3 = [0, 1, 2].map(|k| a.mul(&[z[k], q_arm[coord - ARM0]]));
            add(a, &o, &zq)
        };
        let mut wa: Vec<(usize, V3)> = waxes[pa]
            .clone()
            .into_iter()
            .map(|(c, w)| (c, mat_t_vec(a, &rel, &w)))
            .collect();
        if revolute {
            wa.push((coord, num_v3(a, &axis)));
        }
        waxes[ch] = wa;
        joints.push(PathJoint {
            coord,
            revolute,
            axis: z,
            origin: o,
        });
        let mut pth = path[pa].clone();
        pth.push(joints.len() - 1);
        path[ch] = pth;
        order.push(ch);
    }
    let mut bodies = Vec::with_capacity(order.len());
    for &l in &order {
        let r = rot[l].clone().expect("reached links have rotations");
        let com = mat_vec(a, &r, &p.bodies[l].com);
        let rc = add(a, &pos[l], &com);
        let mut jv = Vec::with_capacity(path[l].len());
        for &pj in &path[l] {
            let j = &joints[pj];
            let col = if j.revolute {
                let lever = sub(a, &rc, &j.origin);
                cross(a, &j.axis, &lever)
            } else {
                j.axis
            };
            jv.push((j.coord, col));
        }
        bodies.push(BodyKin {
            link: l,
            jv,
            jw: std::mem::take(&mut waxes[l]),
            rot: r,
            com: rc,
            path: path[l].clone(),
        });
    }
    Ok(TreeKin {
        bodies,
        joints,
        wheel_centres,
        wheel_axes,
    })
}

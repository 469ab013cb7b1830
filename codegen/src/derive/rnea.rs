//! The full-coordinate bias b = C qd + G by a symbolic recursive Newton-Euler pass, in joint frames.
//!
//! With qd_f = T qd and qdd_f = T qdd + Tdot qd, the folded equations M qdd + C qd + G are
//! T^T (M_f qdd_f + C_f qd_f + G_f) (docs/design.md), so at qdd = 0
//!
//! ```text
//! b(q, qd) = T^T RNEA_f(q_f, qd_f = T qd, qdd_f = Tdot qd),
//! ```
//!
//! where RNEA_f(q_f, qd_f, qdd_f) = M_f qdd_f + C_f qd_f + G_f is one forward pass of velocities and
//! accelerations (a_child = X a_parent + S qdd + v x S qd, gravity as the base's acceleration +g e_z)
//! and one backward pass of forces (f = I a + v x* I v, in the form of [`body_force`], carried up and
//! projected on each S). Its cost grows with the number of links, not with their square as C does. The joint frames, transforms and
//! inertias are the CRBA's ([`Recursion`]), so this is the same model as M_f, C_f and G_f.

use super::crba::{Recursion, Spatial, body_force, motion_cross};
use super::kinematics::{V3, yaw_rotate};
use crate::expr::{Arena, Id, Matrix};
use std::collections::BTreeMap;

/// x + y componentwise.
fn add(a: &mut Arena, x: &Spatial, y: &Spatial) -> Spatial {
    (
        [0, 1, 2].map(|k| a.add_grouped(&[x.0[k], y.0[k]])),
        [0, 1, 2].map(|k| a.add_grouped(&[x.1[k], y.1[k]])),
    )
}

/// A joint's motion S scaled by a rate: (e_z r; 0) for a revolute joint, (0; e_z r) otherwise.
fn along_z(zero: Id, revolute: bool, rate: Id) -> Spatial {
    let ez: V3 = [zero, zero, rate];
    if revolute {
        (ez, [zero; 3])
    } else {
        ([zero; 3], ez)
    }
}

/// RNEA_f(q_f, qd_f, qdd_f) (NF entries) with `qd_f` the full tree's rates as expressions in qd and
/// `qdd_f` its accelerations; `gravity` is g > 0 along -z.
fn rnea_full(
    a: &mut Arena,
    rec: &Recursion,
    theta: Id,
    qd_f: &[Id],
    qdd_f: &[Id],
    gravity: f64,
) -> Vec<Id> {
    let zero = a.num(0.0);
    let nl = rec.comp.len();
    let (cs, sn) = (a.cos(theta), a.sin(theta));
    // The base: w = (0, 0, thetadot), v = R(theta)^T (xdot, ydot, 0) in its frame. Its acceleration
    // with xdd = ydd = thetadd = 0 is the planar chain's v x S thetadot = (0; v_y thetadot,
    // -v_x thetadot, 0), plus +g e_z for gravity (the base's frame is horizontal).
    let (cx, sy) = (a.mul(&[cs, qd_f[0]]), a.mul(&[sn, qd_f[1]]));
    let (sx, cy) = (a.mul(&[sn, qd_f[0]]), a.mul(&[cs, qd_f[1]]));
    let diff = {
        let neg = a.neg(sx);
        a.add_grouped(&[cy, neg])
    };
    let base_v = [a.add_grouped(&[cx, sy]), diff, zero];
    let td = qd_f[2];
    let mut vel: Vec<Spatial> = vec![([zero; 3], [zero; 3]); nl];
    let mut acc: Vec<Spatial> = vec![([zero; 3], [zero; 3]); nl];
    vel[rec.base] = ([zero, zero, td], base_v);
    let ax = a.mul(&[base_v[1], td]);
    let ay = {
        let p = a.mul(&[base_v[0], td]);
        a.neg(p)
    };
    acc[rec.base] = ([zero; 3], [ax, ay, a.num(gravity)]);
    for l in &rec.links {
        let rate = qd_f[l.coord];
        let vc = l.velocity_down(a, &vel[l.parent], rate);
        let down = l.motion_down(a, &acc[l.parent]);
        let sqd = along_z(zero, l.revolute, rate);
        let vxs = motion_cross(a, &vc, &sqd);
        let sqdd = along_z(zero, l.revolute, qdd_f[l.coord]);
        let ac = add(a, &down, &vxs);
        acc[l.child] = add(a, &ac, &sqdd);
        vel[l.child] = vc;
    }
    // Backward pass: each link's force I a + v x* I v, plus its children's carried up.
    let mut parts: Vec<Vec<Spatial>> = (0..nl)
        .map(|k| vec![body_force(a, &rec.body[k], &vel[k], &acc[k])])
        .collect();
    let sum = |a: &mut Arena, xs: &[Spatial]| -> Spatial {
        let n: V3 =
            [0, 1, 2].map(|k| a.add_grouped(&xs.iter().map(|x| x.0[k]).collect::<Vec<_>>()));
        let f: V3 =
            [0, 1, 2].map(|k| a.add_grouped(&xs.iter().map(|x| x.1[k]).collect::<Vec<_>>()));
        (n, f)
    };
    let mut tau = vec![zero; qd_f.len()];
    for l in rec.links.iter().rev() {
        let f = sum(a, &parts[l.child]);
        tau[l.coord] = l.along(&f);
        let up = l.force_up(a, &f);
        parts[l.parent].push(up);
    }
    let (n, f) = sum(a, &parts[rec.base]);
    // The planar joints: theta is the base frame's z moment, x and y the force turned into the world.
    tau[2] = n[2];
    let (fx, fy) = yaw_rotate(a, cs, sn, f[0], f[1]);
    tau[0] = fx;
    tau[1] = fy;
    tau
}

/// b(q, qd) = C qd + G = T^T RNEA_f(q_f, T qd, Tdot qd) (NQ x 1); `t` is the folding T (NF x NQ),
/// `qd_f` = T qd and `rates` maps each q symbol to its qd symbol (so Tdot qd is the time derivative
/// of qd_f at qdd = 0).
pub(super) fn bias(
    a: &mut Arena,
    rec: &Recursion,
    theta: Id,
    t: &Matrix,
    qd_f: &[Id],
    rates: &BTreeMap<Id, Id>,
    gravity: f64,
) -> Matrix {
    let qdd_f = a.time_derivative(qd_f, rates);
    let b_f = rnea_full(a, rec, theta, qd_f, &qdd_f, gravity);
    t.transpose().mul(a, &Matrix::column(b_f))
}

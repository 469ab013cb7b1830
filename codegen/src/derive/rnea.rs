//! The full-coordinate bias b = C qd + G by a symbolic recursive Newton-Euler pass, in joint frames.
//!
//! With qd_f = T qd and qdd_f = T qdd + Tdot qd, the folded equations M qdd + C qd + G are
//! T^T (M_f qdd_f + C_f qd_f + G_f) (docs/design.md), so at qdd = 0
//!
//! ```text
//! b(q, qd) = T^T RNEA_f(q_f, qd_f = T qd, qdd_f = Tdot qd),
//! ```
//!
//! where RNEA_f(q_f, qd_f, qdd_f) = M_f qdd_f + C_f qd_f + G_f is one forward pass of angular
//! velocities, angular accelerations and the classical accelerations of the frames' origins (gravity
//! as the base's acceleration +g e_z; `Link::classical_down`), which is all the bodies' forces
//! need, and one backward pass of forces (f = I a + v x* I v in the form of [`body_force`], carried
//! up and projected on each S). Its cost grows with the number of links, not with their square as C
//! does. The joint frames, transforms and inertias are the CRBA's ([`Recursion`]), so this is the
//! same model as M_f, C_f and G_f.

use super::crba::{Recursion, Spatial, body_force};
use super::kinematics::{V3, yaw_rotate};
use crate::expr::{Arena, Id, Matrix};
use std::collections::BTreeMap;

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
    // Forward pass in classical terms (angular velocity, angular acceleration, linear acceleration
    // of each frame's origin): the bodies' forces need no linear velocity. The base turns at
    // thetadot; at xdd = ydd = thetadd = 0 its origin does not accelerate, so its acceleration is
    // gravity's +g e_z alone (the base's frame is horizontal).
    let td = qd_f[2];
    let mut omega: Vec<V3> = vec![[zero; 3]; nl];
    let mut omega_dot: Vec<V3> = vec![[zero; 3]; nl];
    let mut acc: Vec<V3> = vec![[zero; 3]; nl];
    omega[rec.base] = [zero, zero, td];
    acc[rec.base] = [zero, zero, a.num(gravity)];
    for l in &rec.links {
        let (pw, pwd, pacc) = (omega[l.parent], omega_dot[l.parent], acc[l.parent]);
        let (w, wd, ac) = l.classical_down(a, (&pw, &pwd, &pacc), qd_f[l.coord], qdd_f[l.coord]);
        omega[l.child] = w;
        omega_dot[l.child] = wd;
        acc[l.child] = ac;
    }
    // Backward pass: each link's force I a + v x* I v, plus its children's carried up.
    let mut parts: Vec<Vec<Spatial>> = (0..nl)
        .map(|k| {
            vec![body_force(
                a,
                &rec.body[k],
                &omega[k],
                &omega_dot[k],
                &acc[k],
            )]
        })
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

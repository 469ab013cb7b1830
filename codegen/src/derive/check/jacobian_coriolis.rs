//! The Christoffel-consistent Coriolis matrix C_f from the body Jacobians, in O(bodies x depth^2)
//! (the cross-check of [`crate::derive::coriolis_recursive`], which the derivation uses).
//!
//! The Christoffel symbols are linear in M_f, so C_f is the sum of the Christoffel matrices of
//! each body's translational and rotational kinetic energy, and each has a closed form in the
//! Jacobians the mass matrix is built from (no differentiation of M_f, which is what makes
//! [`super::christoffel`] cubic in the coordinates and its emitted code long):
//!
//! - translation, T = 1/2 m |Jv_w qd|^2 with the world centre-of-mass Jacobian Jv_w:
//!   C = m Jv_w^T Jv_w' (Jv_w' = dJv_w/dt; its columns are second partials of the position,
//!   symmetric in the two coordinates, which is the Christoffel condition). With
//!   Jv_w = [e_x, e_y, R_z(theta) J_b] and the base-frame Jacobian J_b(q_r):
//!   Jv_w' = [0, 0, R_z(theta) U] with U = thetadot e_z x J_b + J_b', so the block of the
//!   (x, y) rows is R_2(theta) m U and the rest is m J_b^T U;
//! - rotation, T = 1/2 w^T I w with the angular velocity w = Jw qd in a frame F where the
//!   inertia I is constant: C = Jw^T I Jw' + Jw^T (I \[w_F\] + 1/2 (\[w\] I - I \[w\] - \[I w\])) Jw,
//!   with w_F the angular velocity of F. This is the world-frame factorisation of Echeandia and
//!   Wensing (2021), B = 1/2 (w x I - I w x - (I w) x), moved into F. For an ordinary body F is
//!   the body frame (w_F = w, and the bracket is 1/2 (\[w\] I + I \[w\] - \[I w\])); for a wheel the
//!   kinematics freezes the spin angle, so F is the non-spinning wheel frame and
//!   w_F = w - phidot a, which is exact because the wheel is axisymmetric about a.
//!
//! Checked against the definition (finite-difference Christoffel symbols of the independent
//! oracle in the `tests` crate, and the exact normal form of [`super::christoffel`] on small
//! robots).

use crate::derive::kinematics::{THETA, TreeKin, V3, dot, mat_vec, yaw_rotate};
use crate::derive::params::ParamSet;
use crate::expr::{Arena, Id, Matrix};
use std::collections::BTreeMap;

/// The coordinate index (3 or 4) of each driven wheel's spin joint, by child link.
pub type WheelLinks = [(usize, usize); 2];

/// C_f (NF x NF) on velocities `qd_f` (NF expressions); `rates` maps every q symbol the
/// kinematics depends on to its rate, `wheels` gives (wheel link, spin coordinate).
pub fn coriolis(
    a: &mut Arena,
    kin: &TreeKin,
    p: &ParamSet,
    theta: Id,
    qd_f: &[Id],
    rates: &BTreeMap<Id, Id>,
    wheels: &WheelLinks,
) -> Matrix {
    let nf = qd_f.len();
    let zero = a.num(0.0);
    let mut terms: Vec<Vec<Vec<Id>>> = vec![vec![Vec::new(); nf]; nf];
    // Sum over bodies of m U_j: the (x, y) rows before the yaw rotation.
    let mut h: Vec<[Vec<Id>; 2]> = vec![[Vec::new(), Vec::new()]; nf];
    let thetadot = qd_f[THETA];
    for body in &kin.bodies {
        let bp = &p.bodies[body.link];
        let m = bp.mass;
        if bp.is_void(a) {
            continue;
        }
        if !bp.is_massless(a) {
            translational(
                a,
                body.jv.as_slice(),
                m,
                thetadot,
                rates,
                &mut terms,
                &mut h,
            );
        }
        let spin = wheels
            .iter()
            .find(|(link, _)| *link == body.link)
            .map(|&(_, c)| c);
        rotational(a, &body.jw, &bp.inertia, qd_f, rates, spin, &mut terms);
    }
    let mut c = Matrix::filled(nf, nf, zero);
    let (cs, sn) = (a.cos(theta), a.sin(theta));
    for j in THETA..nf {
        let hx = a.add(&h[j][0]);
        let hy = a.add(&h[j][1]);
        let (r0, r1) = yaw_rotate(a, cs, sn, hx, hy);
        c.set(0, j, r0);
        c.set(1, j, r1);
        for (i, row) in terms.iter().enumerate().skip(THETA) {
            let v = a.add(&row[j]);
            c.set(i, j, v);
        }
    }
    c
}

/// The time derivative of a 3-vector of expressions in q.
fn rate(a: &mut Arena, v: &V3, rates: &BTreeMap<Id, Id>) -> V3 {
    let d = a.time_derivative(v, rates);
    [d[0], d[1], d[2]]
}

/// Adds m J_b^T U to `terms` and m U to `h` for one body; `jv` holds the base-frame
/// centre-of-mass Jacobian columns for q_f[2..].
fn translational(
    a: &mut Arena,
    jv: &[(usize, V3)],
    m: Id,
    thetadot: Id,
    rates: &BTreeMap<Id, Id>,
    terms: &mut [Vec<Vec<Id>>],
    h: &mut [[Vec<Id>; 2]],
) {
    // U_j = thetadot e_z x J_j + J_j' with e_z x (v0, v1, v2) = (-v1, v0, 0).
    let u: Vec<(usize, V3)> = jv
        .iter()
        .map(|(c, col)| {
            let d = rate(a, col, rates);
            let t0 = a.mul(&[thetadot, col[1]]);
            let t1 = a.mul(&[thetadot, col[0]]);
            let u0 = a.sub(d[0], t0);
            let u1 = a.add(&[d[1], t1]);
            (*c, [u0, u1, d[2]])
        })
        .collect();
    for (j, uj) in &u {
        for k in 0..2 {
            let t = a.mul(&[m, uj[k]]);
            h[*j][k].push(t);
        }
        for (i, ji) in jv {
            let d = dot(a, ji, uj);
            let t = a.mul(&[m, d]);
            terms[*i][*j].push(t);
        }
    }
}

/// The skew matrix [v] with [v] x = v x x.
fn skew(a: &mut Arena, v: &V3) -> Matrix {
    let zero = a.num(0.0);
    let mut s = Matrix::filled(3, 3, zero);
    let n: Vec<Id> = v.iter().map(|&x| a.neg(x)).collect();
    s.set(0, 1, n[2]);
    s.set(0, 2, v[1]);
    s.set(1, 0, v[2]);
    s.set(1, 2, n[0]);
    s.set(2, 0, n[1]);
    s.set(2, 1, v[0]);
    s
}

/// Adds Jw^T (I Jw' + K Jw) to `terms` for one body, K = I [w_F] + 1/2 ([w] I - I [w] - [I w]).
fn rotational(
    a: &mut Arena,
    jw: &[(usize, V3)],
    inertia: &Matrix,
    qd_f: &[Id],
    rates: &BTreeMap<Id, Id>,
    spin: Option<usize>,
    terms: &mut [Vec<Vec<Id>>],
) {
    let mut w = [a.num(0.0); 3];
    for (c, col) in jw {
        for k in 0..3 {
            let t = a.mul(&[col[k], qd_f[*c]]);
            w[k] = a.add(&[w[k], t]);
        }
    }
    // w_F: the frozen spin axis's rate is not part of the frame's motion.
    let mut wf = w;
    if let Some(s) = spin
        && let Some((_, axis)) = jw.iter().find(|(c, _)| *c == s)
    {
        for k in 0..3 {
            let t = a.mul(&[axis[k], qd_f[s]]);
            wf[k] = a.sub(wf[k], t);
        }
    }
    let iw = mat_vec(a, inertia, &w);
    let (sw, swf, siw) = (skew(a, &w), skew(a, &wf), skew(a, &iw));
    let swi = sw.mul(a, inertia);
    let isw = inertia.mul(a, &sw);
    let iswf = inertia.mul(a, &swf);
    let half = a.num(0.5);
    let mut k = Matrix::filled(3, 3, half);
    for r in 0..3 {
        for c in 0..3 {
            let inner = [swi.get(r, c), a.neg(isw.get(r, c)), a.neg(siw.get(r, c))];
            let sum = a.add(&inner);
            let b = a.mul(&[half, sum]);
            let v = a.add(&[iswf.get(r, c), b]);
            k.set(r, c, v);
        }
    }
    for (j, col) in jw {
        let d = rate(a, col, rates);
        let id = mat_vec(a, inertia, &d);
        let kc = mat_vec(a, &k, col);
        let pj: V3 = [0, 1, 2].map(|x| a.add(&[id[x], kc[x]]));
        for (i, ci) in jw {
            let t = dot(a, ci, &pj);
            terms[*i][*j].push(t);
        }
    }
}

//! The full-tree mass matrix M_f and gravity vector G_f by the Lagrangian route.
//!
//! With body centre-of-mass velocity Jacobians J_v (base frame) and body-frame
//! angular velocity Jacobians J_w, the kinetic energy T = 1/2 qd_f^T M_f qd_f gives
//! M_f = sum_i m_i J_v,i^T J_v,i + J_w,i^T I_i J_w,i, with the world velocity
//! R_z(theta) (base-frame velocity) + (xd, yd, 0): so M_f[xy, xy] = (sum m) I_2,
//! M_f[xy, k] = R_2(theta) h_k with h_k = sum_i m_i J_v,i[0..2, k], and the rest is
//! yaw-independent. The potential V = g sum_i m_i z_i gives G_f = dV/dq_f = g sum_i m_i J_v,i[2, :]^T.

use crate::derive::kinematics::{THETA, TreeKin, V3, dot, mat_vec, yaw_rotate};
use crate::derive::params::ParamSet;
use crate::expr::{Arena, Id, Matrix};

/// M_f (NF x NF, symmetric by construction) and G_f (NF x 1), NF = NQ + 2.
pub fn mass_and_gravity(
    a: &mut Arena,
    kin: &TreeKin,
    p: &ParamSet,
    theta: Id,
    gravity: f64,
    nf: usize,
) -> (Matrix, Matrix) {
    let mut terms: Vec<Vec<Vec<Id>>> = vec![vec![Vec::new(); nf]; nf];
    let mut h: Vec<[Vec<Id>; 2]> = vec![[Vec::new(), Vec::new()]; nf];
    let mut g_terms: Vec<Vec<Id>> = vec![Vec::new(); nf];
    let mut total_mass = Vec::new();
    for body in &kin.bodies {
        let bp = &p.bodies[body.link];
        let m = bp.mass;
        if bp.is_void(a) {
            continue;
        }
        total_mass.push(m);
        let mut jv: Vec<Option<V3>> = vec![None; nf];
        for (c, col) in &body.jv {
            jv[*c] = Some(*col);
        }
        for i in THETA..nf {
            let Some(ci) = jv[i] else { continue };
            for k in 0..2 {
                h[i][k].push(a.mul(&[m, ci[k]]));
            }
            g_terms[i].push(a.mul(&[m, ci[2]]));
            for j in i..nf {
                let Some(cj) = jv[j] else { continue };
                let d = dot(a, &ci, &cj);
                terms[i][j].push(a.mul(&[m, d]));
            }
        }
        // Rotational part: I w_j once per column, then the dot products.
        let iw: Vec<(usize, V3, V3)> = body
            .jw
            .iter()
            .map(|(c, w)| (*c, *w, mat_vec(a, &bp.inertia, w)))
            .collect();
        for (x, (ci, wi, _)) in iw.iter().enumerate() {
            for (cj, _, iwj) in &iw[x..] {
                let (lo, hi) = if ci <= cj { (*ci, *cj) } else { (*cj, *ci) };
                let d = dot(a, wi, iwj);
                terms[lo][hi].push(d);
            }
        }
    }
    let mut mf = Matrix::zeros(a, nf, nf);
    let mt = a.add(&total_mass);
    mf.set(0, 0, mt);
    mf.set(1, 1, mt);
    let (c, s) = (a.cos(theta), a.sin(theta));
    for k in THETA..nf {
        let hx = a.add(&h[k][0]);
        let hy = a.add(&h[k][1]);
        let (m0, m1) = yaw_rotate(a, c, s, hx, hy);
        for (r, v) in [(0, m0), (1, m1)] {
            mf.set(r, k, v);
            mf.set(k, r, v);
        }
        for (l, t) in terms[k].iter().enumerate().skip(k) {
            let v = a.add(t);
            mf.set(k, l, v);
            mf.set(l, k, v);
        }
    }
    let gv = a.num(gravity);
    let mut gf = Matrix::zeros(a, nf, 1);
    for (k, t) in g_terms.iter().enumerate().skip(THETA) {
        let sum = a.add(t);
        let v = a.mul(&[gv, sum]);
        gf.set(k, 0, v);
    }
    (mf, gf)
}

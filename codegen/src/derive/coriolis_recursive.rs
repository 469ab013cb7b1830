//! C_f by Echeandia and Wensing's composite recursion, in joint frames.
//!
//! The Christoffel-consistent C_f of a tree is sum over bodies of J_k^T (I_k Jdot_k + B_k J_k) with
//! the body Coriolis factor B(I, v) = 1/2 (v x* I - I v x + (I v) xbar), where (f xbar) v = v x* f.
//! For joint i and each joint j on its path to the root (j = i included), with the subtree
//! composites I^C_i and B^C_i = sum B_k and Sdot_i = v_i x S_i:
//!
//! - C_f\[j\]\[i\] = S_j . F1_i with F1_i = I^C_i Sdot_i + B^C_i S_i, a force carried up from the frame
//!   of joint i to that of j as in the CRBA;
//! - C_f\[i\]\[j\] = Sdot_j . F2_i + S_j . F3_i for j above i, with F2_i = I^C_i S_i (the CRBA's
//!   force) and F3_i = (B^C_i)^T S_i, both carried up the same way; entries across branches are 0.
//!
//! B^C_i is never formed. Writing each body's velocity as v_k = v_i + u_k, the sum splits into
//! composites: F1_i = 1/2 (I^C_i (v_i x S_i) + v_i x* (I^C_i S_i) + S_i x* H_i + (d/dt I^C_i) S_i),
//! with H_i = sum I_k v_k the subtree's momentum (a backward pass of forces) and d/dt I^C_i the
//! composite's rate of change in frame i, sum (u_k x* I_k - I_k u_k x), whose product with the
//! constant S_i is the time derivative of the coordinates of F2_i = I^C_i S_i. The world x and y
//! joints head the chain: C_f\[x|y\]\[i\] = R_2(theta) (F1_i linear x, y), and the (x, y) block is 0
//! (M_f does not depend on x or y, and M_f\[x\]\[x\], M_f\[x\]\[y\], M_f\[y\]\[y\] are constant).

use super::crba::{Recursion, Spatial, force_cross, gsub, inertia_times, motion_cross, z_motion};
use super::kinematics::V3;
use super::kinematics::yaw_rotate;
use crate::expr::{Arena, Id, Matrix};
use std::collections::BTreeMap;

/// (F1, F2, F3) for one joint, all in its frame: with t1 = I^C (v x S), t2 = v x* (I^C S),
/// t3 = S x* H and d = d/dt (I^C S), F1 = 1/2 (t2 + d + t1 + t3), F2 = I^C S and
/// F3 = (B^C)^T S = 1/2 (t2 + d - t1 - t3) (B^T S = B S - S x* (I v) for each body).
fn forces(
    a: &mut Arena,
    ic: &super::crba::Inertia,
    vel: &Spatial,
    s: &Spatial,
    h: &Spatial,
    rates: &BTreeMap<Id, Id>,
) -> [Spatial; 3] {
    let sdot = motion_cross(a, vel, s);
    let t1 = inertia_times(a, ic, &sdot);
    let f2 = inertia_times(a, ic, s);
    let t2 = force_cross(a, vel, &f2);
    let t3 = force_cross(a, s, h);
    let flat: Vec<Id> = f2.0.iter().chain(&f2.1).copied().collect();
    let d = a.time_derivative(&flat, rates);
    let half = a.num(0.5);
    let flat = |x: &Spatial| [x.0[0], x.0[1], x.0[2], x.1[0], x.1[1], x.1[2]];
    let (t1, t2, t3) = (flat(&t1), flat(&t2), flat(&t3));
    let mut pairs = [(half, half); 6];
    for (k, pair) in pairs.iter_mut().enumerate() {
        let p = a.add_grouped(&[t2[k], d[k]]);
        let q = a.add_grouped(&[t1[k], t3[k]]);
        let (sum, diff) = (a.add_grouped(&[p, q]), gsub(a, p, q));
        *pair = (a.mul(&[half, sum]), a.mul(&[half, diff]));
    }
    let f1 = (
        [pairs[0].0, pairs[1].0, pairs[2].0],
        [pairs[3].0, pairs[4].0, pairs[5].0],
    );
    let f3 = (
        [pairs[0].1, pairs[1].1, pairs[2].1],
        [pairs[3].1, pairs[4].1, pairs[5].1],
    );
    [f1, f2, f3]
}

/// Sdot . F2 + S . F3 for a joint with motion subspace S and link velocity v (Sdot = v x S).
fn lower_entry(a: &mut Arena, vel: &Spatial, s: &Spatial, f2: &Spatial, f3: &Spatial) -> Id {
    let sdot = motion_cross(a, vel, s);
    let mut terms = Vec::with_capacity(12);
    for k in 0..3 {
        terms.push(a.mul(&[sdot.0[k], f2.0[k]]));
        terms.push(a.mul(&[sdot.1[k], f2.1[k]]));
        terms.push(a.mul(&[s.0[k], f3.0[k]]));
        terms.push(a.mul(&[s.1[k], f3.1[k]]));
    }
    a.add_grouped(&terms)
}

/// C_f (NF x NF) from the recursion; `qd_f` are the full tree's rates (the wheel
/// rates as expressions in qd) and `rates` maps each q symbol to its qd symbol.
pub(super) fn coriolis(
    a: &mut Arena,
    rec: &Recursion,
    theta: Id,
    qd_f: &[Id],
    rates: &BTreeMap<Id, Id>,
) -> Matrix {
    let nf = qd_f.len();
    let zero = a.num(0.0);
    let nl = rec.comp.len();
    let (cs, sn) = (a.cos(theta), a.sin(theta));
    // Forward pass: each link's spatial velocity in its frame. The base's: w = (0, 0, thetadot),
    // v = R(theta)^T (xdot, ydot, 0).
    let mut vel: Vec<Spatial> = vec![([zero; 3], [zero; 3]); nl];
    let base_v = {
        let (cx, sy) = (a.mul(&[cs, qd_f[0]]), a.mul(&[sn, qd_f[1]]));
        let (sx, cy) = (a.mul(&[sn, qd_f[0]]), a.mul(&[cs, qd_f[1]]));
        [a.add_grouped(&[cx, sy]), gsub(a, cy, sx), zero]
    };
    vel[rec.base] = ([zero, zero, qd_f[2]], base_v);
    for l in &rec.links {
        vel[l.child] = l.velocity_down(a, &vel[l.parent], qd_f[l.coord]);
    }
    // Backward pass: the momentum of every subtree in the frame of its root link.
    let mut parts: Vec<Vec<Spatial>> = (0..nl)
        .map(|k| vec![inertia_times(a, &rec.body[k], &vel[k])])
        .collect();
    let sum = |a: &mut Arena, xs: &[Spatial]| -> Spatial {
        let n: V3 =
            [0, 1, 2].map(|k| a.add_grouped(&xs.iter().map(|x| x.0[k]).collect::<Vec<_>>()));
        let f: V3 =
            [0, 1, 2].map(|k| a.add_grouped(&xs.iter().map(|x| x.1[k]).collect::<Vec<_>>()));
        (n, f)
    };
    let mut mom: Vec<Spatial> = vec![([zero; 3], [zero; 3]); nl];
    for l in rec.links.iter().rev() {
        let h = sum(a, &parts[l.child]);
        mom[l.child] = h;
        let up = l.force_up(a, &h);
        parts[l.parent].push(up);
    }
    mom[rec.base] = sum(a, &parts[rec.base]);

    let mut cf = Matrix::filled(nf, nf, zero);
    let ez = z_motion(a, true);
    let yaw = |a: &mut Arena, f: &V3| yaw_rotate(a, cs, sn, f[0], f[1]);
    // Theta: S = (e_z; 0) at the base origin, the whole robot's composite. The world x and y
    // joints above it have Sdot = 0 (translations), so their lower entries are S . F3 alone.
    let base = rec.base;
    let [t1, _, t3] = forces(a, &rec.comp[base], &vel[base], &ez, &mom[base], rates);
    cf.set(2, 2, t1.0[2]);
    let (ux, uy) = yaw(a, &t1.1);
    let (lx, ly) = yaw(a, &t3.1);
    cf.set(0, 2, ux);
    cf.set(1, 2, uy);
    cf.set(2, 0, lx);
    cf.set(2, 1, ly);
    for (i, l) in rec.links.iter().enumerate() {
        let s = l.subspace(a);
        let [mut f1, mut f2, mut f3] = forces(
            a,
            &rec.comp[l.child],
            &vel[l.child],
            &s,
            &mom[l.child],
            rates,
        );
        cf.set(l.coord, l.coord, l.along(&f1));
        for (at, reached) in rec.walk_up(i) {
            let lk = &rec.links[at];
            f1 = lk.force_up(a, &f1);
            f2 = lk.force_up(a, &f2);
            f3 = lk.force_up(a, &f3);
            match reached {
                Some(j) => {
                    let lj = &rec.links[j];
                    let sj = lj.subspace(a);
                    cf.set(lj.coord, l.coord, lj.along(&f1));
                    let low = lower_entry(a, &vel[lj.child], &sj, &f2, &f3);
                    cf.set(l.coord, lj.coord, low);
                }
                None => {
                    cf.set(2, l.coord, f1.0[2]);
                    let low = lower_entry(a, &vel[base], &ez, &f2, &f3);
                    cf.set(l.coord, 2, low);
                    let (ux, uy) = yaw(a, &f1.1);
                    let (lx, ly) = yaw(a, &f3.1);
                    cf.set(0, l.coord, ux);
                    cf.set(1, l.coord, uy);
                    cf.set(l.coord, 0, lx);
                    cf.set(l.coord, 1, ly);
                }
            }
        }
    }
    cf
}

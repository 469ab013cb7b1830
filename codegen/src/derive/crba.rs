//! The full-tree mass matrix M_f by the composite-rigid-body algorithm, in the base frame.
//!
//! Spatial vectors are (angular; linear) at the base origin in base-frame coordinates. Body k
//! with mass m, centre of mass c (base frame) and rotation R has the spatial inertia about the
//! origin given by (m, h = m c, Ibar = R I_c R^T + m [c]x^T [c]x). A joint's motion vector is
//! S = (z; o x z) for a revolute joint with unit axis z through o, (0; z) for a prismatic one,
//! and theta is (e_z; 0). With the composite inertia I^C_i of every body the joint moves,
//! F_i = I^C_i S_i = (Ibar a + h x b; m b - h x a) for S_i = (a; b), and
//! M_f[i][j] = M_f[j][i] = S_j . F_i for every joint j on the path to joint i (0 across branches).
//! The world (x, y) rows: M_f[x|y][i] = R_2(theta) (F_i linear x, y), M_f[x][x] = M_f[y][y] = the
//! total mass, M_f[x][y] = 0. This costs one 6-vector dot product per joint pair instead of the
//! per-body Jacobian products of [`super::lagrange`] (kept as a cross-check).

use super::kinematics::{TreeKin, V3, cross, dot, mat_vec, yaw_rotate};
use super::params::ParamSet;
use crate::expr::{Arena, Id, Matrix};

/// A body's spatial inertia about the base origin: mass, first moment h, rotational Ibar (3 x 3).
struct SpatialInertia {
    m: Vec<Id>,
    h: [Vec<Id>; 3],
    ibar: Vec<Vec<Id>>,
}

/// M_f (NF x NF, symmetric by construction), NF = NQ + 2.
pub fn mass_matrix(a: &mut Arena, kin: &TreeKin, p: &ParamSet, theta: Id, nf: usize) -> Matrix {
    let zero = a.num(0.0);
    // Composite inertia of every joint, as lists of terms summed once at the end.
    let mut comp: Vec<SpatialInertia> = (0..kin.joints.len())
        .map(|_| SpatialInertia {
            m: Vec::new(),
            h: [Vec::new(), Vec::new(), Vec::new()],
            ibar: vec![Vec::new(); 9],
        })
        .collect();
    for body in &kin.bodies {
        let bp = &p.bodies[body.link];
        let m = bp.mass;
        if bp.is_void(a) {
            continue;
        }
        let c = body.com;
        let h: V3 = [0, 1, 2].map(|k| a.mul(&[m, c[k]]));
        // R I_c R^T + m ((c . c) 1 - c c^T), symmetric: the upper triangle, mirrored.
        let ri = body.rot.mul(a, &bp.inertia);
        let rirt = ri.mul(a, &body.rot.transpose());
        let cc = dot(a, &c, &c);
        let mut ibar = [zero; 9];
        for r in 0..3 {
            for s in r..3 {
                let ccs = a.mul(&[c[r], c[s]]);
                let par = if r == s { a.sub(cc, ccs) } else { a.neg(ccs) };
                let mpar = a.mul(&[m, par]);
                let v = a.add(&[rirt.get(r, s), mpar]);
                ibar[3 * r + s] = v;
                ibar[3 * s + r] = v;
            }
        }
        for &j in &body.path {
            let cj = &mut comp[j];
            cj.m.push(m);
            for (terms, &hk) in cj.h.iter_mut().zip(&h) {
                terms.push(hk);
            }
            for (x, &v) in ibar.iter().enumerate() {
                cj.ibar[x].push(v);
            }
        }
    }
    // Motion vectors S = (a; b) and F = I^C S per joint.
    let mut s_vec: Vec<(V3, V3)> = Vec::with_capacity(kin.joints.len());
    let mut f_vec: Vec<(V3, V3)> = Vec::with_capacity(kin.joints.len());
    for (j, joint) in kin.joints.iter().enumerate() {
        let (ang, lin) = if joint.revolute {
            (joint.axis, cross(a, &joint.origin, &joint.axis))
        } else {
            ([zero; 3], joint.axis)
        };
        let cj = &comp[j];
        let mc = a.add(&cj.m);
        let hc: V3 = [0, 1, 2].map(|k| a.add(&cj.h[k]));
        let mut ic = Matrix::filled(3, 3, zero);
        for (x, terms) in cj.ibar.iter().enumerate() {
            let v = a.add(terms);
            ic.data[x] = v;
        }
        let ia = mat_vec(a, &ic, &ang);
        let hb = cross(a, &hc, &lin);
        let n: V3 = [0, 1, 2].map(|k| a.add(&[ia[k], hb[k]]));
        let ha = cross(a, &hc, &ang);
        let f: V3 = [0, 1, 2].map(|k| {
            let mb = a.mul(&[mc, lin[k]]);
            a.sub(mb, ha[k])
        });
        s_vec.push((ang, lin));
        f_vec.push((n, f));
    }
    let mut mf = Matrix::filled(nf, nf, zero);
    let masses: Vec<Id> = kin.bodies.iter().map(|b| p.bodies[b.link].mass).collect();
    let total = a.add(&masses);
    mf.set(0, 0, total);
    mf.set(1, 1, total);
    let (cs, sn) = (a.cos(theta), a.sin(theta));
    // Each body's path lists the joints from theta to it, so the pairs (ancestor, joint) are the
    // prefixes of the paths; a joint is visited once, as the last entry of its child's path.
    for body in &kin.bodies {
        let Some((&i, ancestors)) = body.path.split_last() else {
            continue;
        };
        let ci = kin.joints[i].coord;
        let (n, f) = f_vec[i];
        let (m0, m1) = yaw_rotate(a, cs, sn, f[0], f[1]);
        for (r, v) in [(0, m0), (1, m1)] {
            mf.set(r, ci, v);
            mf.set(ci, r, v);
        }
        for &j in ancestors.iter().chain(std::iter::once(&i)) {
            let cj = kin.joints[j].coord;
            let (sa, sb) = s_vec[j];
            let t0 = dot(a, &sa, &n);
            let t1 = dot(a, &sb, &f);
            let v = a.add(&[t0, t1]);
            mf.set(ci, cj, v);
            mf.set(cj, ci, v);
        }
    }
    mf
}

//! Recursive Newton-Euler inverse dynamics of the full tree (Featherstone 2008, table 5.1).
//!
//! tau = M_f(q) qdd + C_f(q, qd) qd + G_f(q); gravity enters as a fictitious upward acceleration of the world
//! (a_0 = -a_g with a_g = (0, 0, 0, 0, 0, -g)), so the bias with qdd = 0 contains G_f.

use super::kinematics::Tree;
use super::spatial::{crf, crm};
use nalgebra::{DVector, Matrix6, Vector6};

/// Per-body scratch space reused between calls, so a benchmark loop does not allocate.
#[derive(Clone, Debug)]
pub struct Workspace {
    pub(crate) x: Vec<Matrix6<f64>>,
    pub(crate) v: Vec<Vector6<f64>>,
    pub(crate) a: Vec<Vector6<f64>>,
    pub(crate) f: Vec<Vector6<f64>>,
    pub(crate) ic: Vec<Matrix6<f64>>,
}

impl Workspace {
    /// Scratch space sized for `tree`.
    pub fn new(tree: &Tree) -> Workspace {
        let n = tree.bodies.len();
        Workspace {
            x: vec![Matrix6::zeros(); n],
            v: vec![Vector6::zeros(); n],
            a: vec![Vector6::zeros(); n],
            f: vec![Vector6::zeros(); n],
            ic: vec![Matrix6::zeros(); n],
        }
    }
}

/// Inverse dynamics: writes tau = M_f qdd + C_f qd + G_f (length NQ+2) into `tau`, `gravity` = g along -z;
/// `qdd = None` means qdd = 0 (the bias), without allocating a zero vector.
///
/// Forward pass: v_i = iX_p v_p + S_i qd_i, a_i = iX_p a_p + S_i qdd_i + v_i x S_i qd_i,
/// f_i = I_i a_i + v_i x* I_i v_i. Backward pass: tau_i = S_i^T f_i, f_p += iX_p^T f_i.
pub fn rnea_into(
    tree: &Tree,
    q: &[f64],
    qd: &[f64],
    qdd: Option<&[f64]>,
    gravity: f64,
    ws: &mut Workspace,
    tau: &mut DVector<f64>,
) {
    let world_acc = Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, gravity);
    for (b, body) in tree.bodies.iter().enumerate() {
        let x = tree.parent_transform(b, q);
        let s = tree.subspace(b);
        let (rate, acc) = body
            .coord
            .map_or((0.0, 0.0), |c| (qd[c], qdd.map_or(0.0, |a| a[c])));
        let (v_parent, a_parent) = body
            .parent
            .map_or((Vector6::zeros(), world_acc), |p| (ws.v[p], ws.a[p]));
        let v = x * v_parent + s * rate;
        let a = x * a_parent + s * acc + crm(&v) * s * rate;
        ws.f[b] = body.spatial * a + crf(&v) * body.spatial * v;
        ws.x[b] = x;
        ws.v[b] = v;
        ws.a[b] = a;
    }
    tau.fill(0.0);
    for b in (0..tree.bodies.len()).rev() {
        let body = &tree.bodies[b];
        if let Some(c) = body.coord {
            tau[c] = tree.subspace(b).dot(&ws.f[b]);
        }
        if let Some(p) = body.parent {
            let transmitted = ws.x[b].transpose() * ws.f[b];
            ws.f[p] += transmitted;
        }
    }
}

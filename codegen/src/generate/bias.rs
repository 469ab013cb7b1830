//! The bias terms: the full-coordinate C qd + G, the reduced Cbar nu + Gbar and qd = S nu.
//!
//! Forming Cbar (NV x NV entries) and multiplying it by nu at run time costs NV^2 entries plus
//! NV^2 multiply-adds; contracting the symbolic Cbar with the velocity symbols nu before common
//! subexpression elimination lets the engine share the products and emit NV entries instead.
//! In the full coordinates the derivation's recursive Newton-Euler pass gives C qd + G directly
//! (`Derived::bias`; contracting the symbolic C instead emits more operations than C itself).
//! The reduced bias has a second form built on that pass: with qd = S nu and nudot = 0,
//!
//! ```text
//! h = Cbar nu + Gbar = S^T (M Sdot nu + C(q, S nu) S nu + G) = S^T (b(q, S nu) + M Sdot nu),
//! ```
//!
//! evaluated at zero yaw as the reduced terms are (they do not depend on it). Its cost grows with
//! the links, not with their square; the form that adds fewer operations to Mbar and Bbar (what
//! `reduced_forward_terms` evaluates beside it) is kept, except on a robot with symbolic
//! parameters, which keeps the contraction (the forms differ for a non-axisymmetric wheel, and the
//! identification regressor is that of the contraction). Every expression is built in the emission
//! arena from the derived matrices, so they are the same mathematics as `coriolis_matrix`,
//! `gravity_vector`, `reduced_coriolis_matrix`, `reduced_gravity_vector` and `null_space`.

use crate::derive::Derived;
use crate::expr::{Arena, Id, Matrix, dag_ops};
use std::collections::BTreeMap;

/// The contracted terms, column vectors in `arena`.
pub(super) struct Contracted {
    /// b(q, qd) = C(q, qd) qd + G(q), NQ x 1.
    pub full_bias: Matrix,
    /// h(q, nu) = Cbar(q, nu) nu + Gbar(q), NV x 1.
    pub bias: Matrix,
    /// qd = S(q) nu, NQ x 1.
    pub qd: Matrix,
}

/// Builds [`Contracted`] for `d` in `arena` (a copy of `d.arena`, so `d`'s ids are valid in it).
pub(super) fn contract(arena: &mut Arena, d: &Derived) -> Contracted {
    let nu = Matrix::column(d.nu.clone());
    let cbar_nu = d.cbar.mul(arena, &nu);
    let contracted = cbar_nu.add(arena, &d.gbar);
    let qd = d.s.mul(arena, &nu);
    let recursive = recursive_reduced_bias(arena, d, &qd);
    // What each form adds to the Mbar and Bbar that `reduced_forward_terms` emits with it.
    let cost = |arena: &Arena, h: &Matrix| {
        let mut roots: Vec<Id> = d.mbar.data.iter().chain(&d.bbar.data).copied().collect();
        roots.extend(h.data.iter().copied());
        dag_ops(arena, &roots).total
    };
    // The two forms agree only for axisymmetric wheels: the Newton-Euler pass sees a spinning
    // wheel's gyroscopic torque at spin angle 0, the Lagrangian form drops the spin angle from M. A
    // robot with symbolic parameters can be given a non-axisymmetric wheel (its regressor's columns
    // are such changes), and its regressor is derived from the Lagrangian form, so it keeps that.
    let bias = if d.params.is_empty() && cost(arena, &recursive) < cost(arena, &contracted) {
        recursive
    } else {
        contracted
    };
    Contracted {
        full_bias: d.bias.clone(),
        bias,
        qd,
    }
}

/// h = S^T (b(q, S nu) + M Sdot nu) at zero yaw (NV x 1), with `qd` = S nu: the reduced bias from
/// the recursive Newton-Euler bias b = C qd + G. Sdot nu is the time derivative of S(q) nu at
/// constant nu along qd = S nu.
fn recursive_reduced_bias(arena: &mut Arena, d: &Derived, qd: &Matrix) -> Matrix {
    let qd_sub: BTreeMap<Id, Id> = d.qd.iter().copied().zip(qd.data.iter().copied()).collect();
    let b_nu = Matrix::column(arena.substitute(&d.bias.data, &qd_sub));
    let q_rates: BTreeMap<Id, Id> = d.q.iter().copied().zip(qd.data.iter().copied()).collect();
    let sdot_nu = Matrix::column(arena.time_derivative(&qd.data, &q_rates));
    let m_sdot_nu = d.m.mul(arena, &sdot_nu);
    let full = b_nu.add(arena, &m_sdot_nu);
    let h = d.s.transpose().mul(arena, &full);
    // The reduced terms do not depend on the yaw (flat ground, vertical gravity); at theta = 0
    // its sines vanish and the rotations into and out of the world frame cancel exactly.
    let zero = arena.num(0.0);
    let at_zero_yaw: BTreeMap<Id, Id> = [(d.q[2], zero)].into_iter().collect();
    Matrix::column(arena.substitute(&h.data, &at_zero_yaw))
}

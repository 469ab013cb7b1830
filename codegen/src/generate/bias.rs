//! The bias terms: the full-coordinate C qd + G, the reduced Cbar nu + Gbar and qd = S nu.
//!
//! Forming Cbar (NV x NV entries) and multiplying it by nu at run time costs NV^2 entries plus
//! NV^2 multiply-adds; contracting the symbolic Cbar with the velocity symbols nu before common
//! subexpression elimination lets the engine share the products and emit NV entries instead.
//! In the full coordinates the derivation's recursive Newton-Euler pass gives C qd + G directly
//! (`Derived::bias`; contracting the symbolic C instead emits more operations than C itself).
//! Every expression is built in the emission arena from the derived matrices, so they are the
//! same mathematics as `coriolis_matrix`, `gravity_vector`, `reduced_coriolis_matrix`,
//! `reduced_gravity_vector` and `null_space`.

use crate::derive::Derived;
use crate::expr::{Arena, Matrix};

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
    let bias = cbar_nu.add(arena, &d.gbar);
    let qd = d.s.mul(arena, &nu);
    Contracted {
        full_bias: d.bias.clone(),
        bias,
        qd,
    }
}

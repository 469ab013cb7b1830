//! The partial derivatives an optimiser needs: of the reduced inverse-dynamics residual and of
//! the kinematics qd = S(q) nu.
//!
//! Forward dynamics f(q, nu, tau) = Mbar^-1 (Bbar tau - Cbar nu - Gbar) has, with the residual
//! r(q, nu, a, tau) = Mbar(q) a + Cbar(q, nu) nu + Gbar(q) - Bbar(q) tau and r(q, nu, f, tau) = 0,
//! the partials df/dq = -Mbar^-1 dr/dq and df/dnu = -Mbar^-1 dr/dnu evaluated at a = f, and
//! df/dtau = Mbar^-1 Bbar (the route Pinocchio takes for the derivatives of ABA). The residual is
//! contracted with the symbols a and tau before it is differentiated, so each derivative is one
//! expression per entry of the NV x NQ and NV x NV results: nothing of size NV^2 x NQ (the
//! derivative of Mbar itself) is ever formed, and the engine's CSE shares the products of the
//! derivatives with those of r.
//!
//! Structural zeros: the reduced terms are emitted at zero yaw and do not read x, y, theta (the
//! verifier proves they do not depend on the base pose), and S(q) reads theta only among the
//! base coordinates, so a column whose coordinate the expressions do not read is zero without
//! differentiating; the derivative pass is run only for the coordinates that are read.

use crate::derive::Derived;
use crate::expr::{Arena, Id, Matrix};

/// The partials, in `arena`, and the new symbols they read.
pub(super) struct Partials {
    /// dr/dq at (q, nu, a, tau), NV x NQ.
    pub dr_dq: Matrix,
    /// dr/dnu at (q, nu, a, tau), NV x NV (a and tau drop out: r is affine in them).
    pub dr_dnu: Matrix,
    /// d(S(q) nu)/dq, NQ x NQ.
    pub dqd_dq: Matrix,
    /// The acceleration symbols a (NV), named `a.<velocity>`.
    pub acc: Vec<Id>,
    /// The input symbols tau (NU), named `tau.<input>`.
    pub tau: Vec<Id>,
}

/// The Jacobian of the column `f` (n x 1) with respect to `vars`: an n x vars.len() matrix whose
/// column j is d f / d vars[j], and zero without a derivative pass when `f` does not read vars[j].
fn jacobian(arena: &mut Arena, f: &Matrix, vars: &[Id]) -> Matrix {
    let read = arena.reachable_symbols(&f.data);
    let mut jac = Matrix::zeros(arena, f.rows, vars.len());
    for (j, &x) in vars.iter().enumerate() {
        if read.binary_search(&x).is_err() {
            continue;
        }
        let col = arena.diff_many(&f.data, x);
        for (i, e) in col.into_iter().enumerate() {
            jac.set(i, j, e);
        }
    }
    jac
}

/// Builds [`Partials`] for `d` in `arena` (a copy of `d.arena`, so `d`'s ids are valid in it);
/// `velocities` and `inputs` name the acceleration and input symbols.
pub(super) fn partials(
    arena: &mut Arena,
    d: &Derived,
    velocities: &[String],
    inputs: &[String],
) -> Partials {
    let acc: Vec<Id> = velocities
        .iter()
        .map(|n| arena.sym(&format!("a.{n}")))
        .collect();
    let tau: Vec<Id> = inputs
        .iter()
        .map(|n| arena.sym(&format!("tau.{n}")))
        .collect();
    let nu = Matrix::column(d.nu.clone());
    // r = Mbar a + Cbar nu + Gbar - Bbar tau, contracted before differentiation.
    let mbar_a = d.mbar.mul(arena, &Matrix::column(acc.clone()));
    let cbar_nu = d.cbar.mul(arena, &nu);
    let bbar_tau = d.bbar.mul(arena, &Matrix::column(tau.clone()));
    let r = mbar_a
        .add(arena, &cbar_nu)
        .add(arena, &d.gbar)
        .sub(arena, &bbar_tau);
    let dr_dq = jacobian(arena, &r, &d.q);
    let dr_dnu = jacobian(arena, &r, &d.nu);
    let qd = d.s.mul(arena, &nu);
    let dqd_dq = jacobian(arena, &qd, &d.q);
    Partials {
        dr_dq,
        dr_dnu,
        dqd_dq,
        acc,
        tau,
    }
}

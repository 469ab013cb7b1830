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
//! The velocity partials use the symmetry of the Christoffel symbols: with B(u, w) = Cbar(q, u) w,
//! column j of dr/dnu is B(e_j, nu) + B(nu, e_j), and where B(e_j, .) = B(., e_j) that is
//! 2 Cbar(q, nu) e_j, entries the residual already computes. C_f is Christoffel-consistent (its
//! symbols are symmetric in the two velocities), and the only other velocity products in Cbar, of
//! M Sdot and of the wheel folding's Tdot, involve the base velocities v and omega only, so the
//! identity holds for every arm velocity. The generator does not rely on that argument alone: a
//! column takes the identity only when it equals the forward-mode derivative at
//! [`CHECK_STATES`] random states (to 1e-9 relative), and keeps the forward-mode derivative otherwise.
//!
//! Structural zeros: the reduced terms are emitted at zero yaw and do not read x, y, theta (the
//! verifier proves they do not depend on the base pose), and S(q) reads theta only among the
//! base coordinates, so a column whose coordinate the expressions do not read is zero without
//! differentiating; the derivative pass is run only for the coordinates that are read.

use crate::derive::Derived;
use crate::derive::sample::Sampler;
use crate::expr::{Arena, Evaluator, Id, Matrix};

/// Random states at which a velocity column by the Christoffel identity must equal the forward-mode
/// derivative before it is used.
pub(super) const CHECK_STATES: usize = 16;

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
    let dr_dnu = velocity_jacobian(arena, d, &r);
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

/// dr/dnu: per column, 2 Cbar(q, nu) e_j where that equals the forward-mode column at every check
/// state (see the module documentation), otherwise the forward-mode column.
fn velocity_jacobian(arena: &mut Arena, d: &Derived, r: &Matrix) -> Matrix {
    let forward = jacobian(arena, r, &d.nu);
    let two = arena.num(2.0);
    let christoffel = d.cbar.scale(arena, two);
    let (n, nv) = (forward.data.len(), d.nu.len());
    let mut roots = forward.data.clone();
    roots.extend_from_slice(&christoffel.data);
    let ev = Evaluator::new(arena, &roots);
    let mut agrees = vec![true; nv];
    let mut sampler = Sampler::new(d, 0x5EED_C0DE);
    for _ in 0..CHECK_STATES {
        // A state the interpreter cannot evaluate (it binds every q, qd, nu and parameter, so
        // this does not happen) counts as a disagreement: the forward-mode columns stay.
        let Ok(v) = ev.eval_map(&sampler.next_state()) else {
            agrees.iter_mut().for_each(|a| *a = false);
            break;
        };
        let (fw, ch) = v.split_at(n);
        for (j, ok) in agrees.iter_mut().enumerate() {
            let (mut scale, mut diff) = (0.0f64, 0.0f64);
            for i in 0..nv {
                let (x, y) = (fw[i * nv + j], ch[i * nv + j]);
                scale = scale.max(x.abs()).max(y.abs());
                diff = diff.max((x - y).abs());
            }
            *ok &= diff <= 1e-9 * (1.0 + scale);
        }
    }
    let mut jac = forward;
    for (j, _) in agrees.iter().enumerate().filter(|(_, ok)| **ok) {
        for i in 0..nv {
            jac.set(i, j, christoffel.get(i, j));
        }
    }
    jac
}

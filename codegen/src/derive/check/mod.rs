//! Cross-checks of the derivation: independent constructions of M_f, G_f and C_f.
//!
//! None of these is used to generate code. Each reaches the same matrix as the pipeline in
//! [`super`] by a different formula, so that the tests (`codegen/tests/derive_routes.rs`) can
//! compare them exactly in the normal form and at random states:
//!
//! - [`lagrange`]: M_f and G_f from the kinetic and potential energies;
//! - [`jacobian_coriolis`]: C_f from the body Jacobians, in closed form;
//! - [`christoffel`]: C_f from the Christoffel symbols of M_f (the textbook definition).

pub mod christoffel;
pub mod jacobian_coriolis;
pub mod lagrange;

use super::{FullTree, Param, full_tree};
use crate::Error;
use crate::description::Robot;
use crate::expr::{Arena, Id, Matrix};

/// Independent routes to each of the full tree's M_f, G_f and C_f, for cross-checks.
///
/// M_f and G_f by the composite-rigid-body recursion in joint frames ([`crba`](super::crba),
/// what [`derive`](super::derive) uses) and from the kinetic and potential energies through
/// the base-frame body Jacobians ([`lagrange`]); C_f by the composite recursion
/// ([`coriolis_recursive`](super::coriolis_recursive), what [`derive`](super::derive) uses),
/// from the body Jacobians ([`jacobian_coriolis`]) and from the Christoffel symbols of M_f
/// ([`christoffel`], the textbook definition). Each is NF x NF in the symbols `q` and `qd`
/// (NQ each; the wheel rates are eliminated through qd_f = T qd).
#[derive(Clone, Debug)]
pub struct Routes {
    /// The expression arena.
    pub arena: Arena,
    /// Symbols of q.
    pub q: Vec<Id>,
    /// Symbols of qd.
    pub qd: Vec<Id>,
    /// M_f by the composite-rigid-body algorithm (joint frames).
    pub mass_crba: Matrix,
    /// M_f from the kinetic energy.
    pub mass_lagrange: Matrix,
    /// G_f from the composites' first moments (joint frames).
    pub gravity_crba: Matrix,
    /// G_f from the potential energy.
    pub gravity_lagrange: Matrix,
    /// C_f by the composite recursion in joint frames.
    pub coriolis_recursive: Matrix,
    /// C_f from the body Jacobians.
    pub coriolis_jacobian: Matrix,
    /// C_f from the Christoffel symbols of M_f (the energy route's).
    pub coriolis_christoffel: Matrix,
    /// Symbolic mode: the parameters and their defaults; numeric mode: empty.
    pub params: Vec<Param>,
}

/// Builds [`Routes`] for `robot`.
pub fn routes(robot: &Robot) -> Result<Routes, Error> {
    let FullTree {
        mut a,
        q,
        qd,
        p,
        kin,
        mf,
        gf,
        qd_f,
        rates,
        cf,
        ..
    } = full_tree(robot)?;
    let nf = qd_f.len();
    let (mf_energy, gf_energy) =
        lagrange::mass_and_gravity(&mut a, &kin, &p, q[2], robot.gravity, nf);
    let wheels = [
        (robot.joints[robot.right_wheel].child, 3),
        (robot.joints[robot.left_wheel].child, 4),
    ];
    let cf_jacobian = jacobian_coriolis::coriolis(&mut a, &kin, &p, q[2], &qd_f, &rates, &wheels);
    let n = robot.arm_joints.len();
    let dep: Vec<(usize, Id)> = std::iter::once((super::kinematics::THETA, q[2]))
        .chain((0..n).map(|k| (5 + k, q[3 + k])))
        .collect();
    let coriolis_christoffel = christoffel::coriolis(&mut a, &mf_energy, &dep, &qd_f);
    let (mass_crba, mass_lagrange) = (mf, mf_energy);
    Ok(Routes {
        arena: a,
        q,
        qd,
        mass_crba,
        mass_lagrange,
        gravity_crba: gf,
        gravity_lagrange: gf_energy,
        coriolis_recursive: cf,
        coriolis_jacobian: cf_jacobian,
        coriolis_christoffel,
        params: p.params,
    })
}

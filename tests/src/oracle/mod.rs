//! The independent numeric oracle: plain f64 rigid-body dynamics of the full tree, then the wheel folding and
//! the projection onto the constraint null space, all numerically, from `codegen::description::Robot` alone.
//!
//! It shares nothing with `codegen::derive`: the mass matrix comes from the composite-rigid-body algorithm
//! (cross-checked by the Jacobian route), the bias from recursive Newton-Euler, C_f from finite differences of
//! M_f, and A, S, T from the stacked rolling constraints of the wheel contact points.
//!
//! Coordinates: q_f = (x, y, theta, phi_R, phi_L, q_r) (NQ + 2), q = (x, y, theta, q_r) (NQ), nu = (v, omega,
//! qd_r) (NV = NQ - 1), tau = (tau_R, tau_L, tau_r) (NU = NQ - 1). Slices in, nalgebra dynamic matrices out.

pub mod christoffel;
pub mod constraints;
pub mod crba;
pub mod fixtures;
pub mod kinematics;
pub mod lagrange;
pub mod params;
mod reduce;
pub mod rnea;
pub mod spatial;

use codegen::description::Robot;
use constraints::Geometry;
use kinematics::Tree;
use nalgebra::{DMatrix, DVector};
use params::Params;
use rnea::Workspace;
use std::collections::BTreeMap;

/// What can be wrong when building an oracle.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The robot description is inconsistent; `element` names the joint, link or field.
    #[error("oracle: {element}: {problem}")]
    Description {
        /// The offending element, e.g. `joint 'wheel_r_joint'`.
        element: String,
        /// What is wrong with it.
        problem: String,
    },
    /// A parameter override is unknown or not finite.
    #[error("oracle: parameter '{name}': {problem}")]
    Parameter {
        /// The parameter's field name.
        name: String,
        /// What is wrong with it.
        problem: String,
    },
}

/// The numeric reference model of one robot.
#[derive(Clone, Debug)]
pub struct Oracle {
    tree: Tree,
    params: Params,
    gravity: f64,
    geometry: Geometry,
}

impl Oracle {
    /// The oracle of `robot` with its own parameters; panics with the error text if the robot is inconsistent
    /// (loader-validated robots never are; use [`Oracle::try_new`] to handle the error).
    pub fn new(robot: &Robot) -> Oracle {
        Oracle::try_new(robot).unwrap_or_else(|e| panic!("{e}"))
    }

    /// The oracle of `robot` with its own parameters.
    pub fn try_new(robot: &Robot) -> Result<Oracle, Error> {
        Oracle::try_with_params(robot, &BTreeMap::new())
    }

    /// The oracle with parameters overridden by field name (`m_<link>`, ..., `r`); panics with the error text
    /// on an unknown name (a test bug), see [`Oracle::try_with_params`].
    pub fn with_params(robot: &Robot, overrides: &BTreeMap<String, f64>) -> Oracle {
        Oracle::try_with_params(robot, overrides).unwrap_or_else(|e| panic!("{e}"))
    }

    /// The oracle with parameters overridden by field name; unknown names and non-finite values are errors.
    pub fn try_with_params(
        robot: &Robot,
        overrides: &BTreeMap<String, f64>,
    ) -> Result<Oracle, Error> {
        let mut params = Params::from_robot(robot);
        params.apply(overrides)?;
        let tree = Tree::new(robot, &params)?;
        let geometry = Geometry::measure(&tree, params.wheel_radius);
        let oracle = Oracle {
            tree,
            params,
            gravity: robot.gravity,
            geometry,
        };
        let q0 = vec![0.0; oracle.nq()];
        let k = constraints::rolling(
            &oracle.tree,
            &oracle.full_coords(&q0),
            oracle.params.wheel_radius,
        );
        let nc = oracle.a(&q0).nrows();
        if constraints::rank(&k) != 3 || nc != 1 {
            return Err(Error::Description {
                element: "wheels".to_owned(),
                problem: format!(
                    "rolling constraints have rank {} leaving {nc} no-slip constraints, expected 3 and 1 \
                     (coaxial differential drive)",
                    constraints::rank(&k)
                ),
            });
        }
        Ok(oracle)
    }

    /// NQ = 3 + n.
    pub fn nq(&self) -> usize {
        self.tree.nqf - 2
    }

    /// NV = NU = 2 + n.
    pub fn nv(&self) -> usize {
        self.tree.nqf - 3
    }

    /// The full tree (bodies, coordinate layout).
    pub fn tree(&self) -> &Tree {
        &self.tree
    }

    /// The axle geometry measured from the tree.
    pub fn geometry(&self) -> &Geometry {
        &self.geometry
    }

    /// Every parameter by field name with the value in use (sorted).
    pub fn parameters(&self) -> BTreeMap<String, f64> {
        self.params.named()
    }

    /// Scratch space for the `_into` entry points.
    pub fn workspace(&self) -> Workspace {
        Workspace::new(&self.tree)
    }

    /// q_f = (x, y, theta, 0, 0, q_r): the full coordinates with the wheel angles at zero.
    pub fn full_coords(&self, q: &[f64]) -> Vec<f64> {
        let mut q_f = vec![0.0; self.tree.nqf];
        for (i, &value) in q.iter().enumerate() {
            q_f[constraints::full_index(i)] = value;
        }
        q_f
    }

    /// M_f(q_f) by CRBA into `out` ((NQ+2) x (NQ+2)), without allocating.
    pub fn mass_full_into(&self, q_f: &[f64], ws: &mut Workspace, out: &mut DMatrix<f64>) {
        crba::crba_into(&self.tree, q_f, ws, out);
    }

    /// C_f qd_f + G_f by RNEA with qdd = 0 into `out` (NQ+2), without allocating.
    pub fn bias_full_into(
        &self,
        q_f: &[f64],
        qd_f: &[f64],
        ws: &mut Workspace,
        out: &mut DVector<f64>,
    ) {
        rnea::rnea_into(&self.tree, q_f, qd_f, None, self.gravity, ws, out);
    }

    /// M_f(q_f), (NQ+2) x (NQ+2), by the composite-rigid-body algorithm.
    pub fn mass_full(&self, q_f: &[f64]) -> DMatrix<f64> {
        let mut out = DMatrix::zeros(self.tree.nqf, self.tree.nqf);
        self.mass_full_into(q_f, &mut self.workspace(), &mut out);
        out
    }

    /// Inverse dynamics tau = M_f qdd_f + C_f qd_f + G_f (NQ+2) by RNEA.
    pub fn inverse_dynamics_full(&self, q_f: &[f64], qd_f: &[f64], qdd_f: &[f64]) -> DVector<f64> {
        let mut out = DVector::zeros(self.tree.nqf);
        rnea::rnea_into(
            &self.tree,
            q_f,
            qd_f,
            Some(qdd_f),
            self.gravity,
            &mut self.workspace(),
            &mut out,
        );
        out
    }

    /// C_f(q_f, qd_f) qd_f + G_f(q_f) (NQ+2) by RNEA with qdd = 0.
    pub fn bias_full(&self, q_f: &[f64], qd_f: &[f64]) -> DVector<f64> {
        let mut out = DVector::zeros(self.tree.nqf);
        self.bias_full_into(q_f, qd_f, &mut self.workspace(), &mut out);
        out
    }

    /// G_f(q_f) (NQ+2) by RNEA with qd = qdd = 0.
    pub fn gravity_full(&self, q_f: &[f64]) -> DVector<f64> {
        self.bias_full(q_f, &vec![0.0; self.tree.nqf])
    }

    /// C_f(q_f, qd_f) ((NQ+2) x (NQ+2)) from the Christoffel symbols of finite-difference derivatives of M_f.
    pub fn coriolis_full(&self, q_f: &[f64], qd_f: &[f64]) -> DMatrix<f64> {
        christoffel::coriolis(|q| self.mass_full(q), q_f, qd_f)
    }

    /// M_f by the Jacobian route sum_b J_b^T M_b J_b, the independent cross-check of [`Oracle::mass_full`].
    pub fn mass_full_by_jacobians(&self, q_f: &[f64]) -> DMatrix<f64> {
        crba::mass_by_jacobians(&self.tree, q_f)
    }

    /// Stacked rolling constraints K(q_f) (4 x (NQ+2)), K qd_f = 0 when both wheels roll without slip.
    pub fn rolling_full(&self, q_f: &[f64]) -> DMatrix<f64> {
        constraints::rolling(&self.tree, q_f, self.params.wheel_radius)
    }
}

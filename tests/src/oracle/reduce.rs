//! Folding the wheels out of the full tree and projecting onto the constraint null space, numerically.
//!
//! With qd_f = T(q) qd (docs/design.md): M = T^T M_f T, C = T^T C_f T + T^T M_f Tdot, G = T^T G_f, B = T^T E;
//! with qd = S(q) nu: Mbar = S^T M S, Cbar = S^T (M Sdot + C S), Gbar = S^T G, Bbar = S^T B. M_f, C_f, G_f are
//! evaluated at phi_R = phi_L = 0, which is exact for axisymmetric wheels (M_f then does not depend on phi);
//! for a wheel that is not axisymmetric these are the values at that wheel angle.

use super::christoffel::directional;
use super::{Oracle, constraints};
use nalgebra::{DMatrix, DVector};

impl Oracle {
    /// T(q) ((NQ+2) x NQ): qd_f = T qd, the wheel rows solved from the rolling constraints.
    pub fn fold(&self, q: &[f64]) -> DMatrix<f64> {
        constraints::fold(&self.tree, &self.full_coords(q), self.params.wheel_radius)
    }

    /// Tdot(q, qd) = sum_k dT/dq_k qd_k = dT/dtheta thetadot ((NQ+2) x NQ), exactly (see
    /// [`constraints::yaw_derivative`]); [`Oracle::fold_dot_fd`] is the finite-difference cross-check.
    pub fn fold_dot(&self, q: &[f64], qd: &[f64]) -> DMatrix<f64> {
        constraints::yaw_derivative(|q| self.fold(q), q, 2, qd[2])
    }

    /// Tdot by extrapolated central differences along qd (no assumption on how T depends on q).
    pub fn fold_dot_fd(&self, q: &[f64], qd: &[f64]) -> DMatrix<f64> {
        directional(|q| self.fold(q), q, qd)
    }

    /// M(q) = T^T M_f T (NQ x NQ).
    pub fn m(&self, q: &[f64]) -> DMatrix<f64> {
        let t = self.fold(q);
        t.transpose() * self.mass_full(&self.full_coords(q)) * t
    }

    /// C(q, qd) = T^T C_f(q_f, T qd) T + T^T M_f Tdot (NQ x NQ).
    pub fn c(&self, q: &[f64], qd: &[f64]) -> DMatrix<f64> {
        let q_f = self.full_coords(q);
        let t = self.fold(q);
        let qd_f = &t * DVector::from_column_slice(qd);
        let c_f = self.coriolis_full(&q_f, qd_f.as_slice());
        t.transpose() * (c_f * &t + self.mass_full(&q_f) * self.fold_dot(q, qd))
    }

    /// G(q) = T^T G_f (NQ).
    pub fn g(&self, q: &[f64]) -> DVector<f64> {
        self.fold(q).transpose() * self.gravity_full(&self.full_coords(q))
    }

    /// B(q) = T^T E (NQ x NU), E ((NQ+2) x NU) selecting (phi_R, phi_L, q_r): wheel torques about each wheel
    /// joint's own axis, then the arm efforts.
    pub fn b(&self, q: &[f64]) -> DMatrix<f64> {
        let nqf = self.tree.nqf;
        let e = DMatrix::from_fn(nqf, self.nv(), |i, j| if i == j + 3 { 1.0 } else { 0.0 });
        self.fold(q).transpose() * e
    }

    /// A(q) (NC x NQ), A qd = 0: the no-slip constraint left after folding, [-sin theta, cos theta, a_x, 0...].
    pub fn a(&self, q: &[f64]) -> DMatrix<f64> {
        constraints::no_slip(&self.tree, &self.full_coords(q), self.params.wheel_radius)
    }

    /// S(q) (NQ x NV) with qd = S nu, nu = (v, omega, qd_r). A S = 0 is asserted: an internal invariant,
    /// violated only by a bug or by non-finite q.
    pub fn s(&self, q: &[f64]) -> DMatrix<f64> {
        let q_f = self.full_coords(q);
        let s = constraints::null_space(&self.tree, &q_f, self.params.wheel_radius, &self.geometry);
        let residual = (self.a(q) * &s).norm();
        assert!(
            residual < 1e-12 * (1.0 + s.norm()),
            "oracle: A S = 0 violated by {residual:e}"
        );
        s
    }

    /// Sdot(q, nu) = sum_k dS/dq_k qd_k along qd = S nu, = dS/dtheta omega (NQ x NV), exactly (see
    /// [`constraints::yaw_derivative`]); [`Oracle::s_dot_fd`] is the finite-difference cross-check.
    pub fn s_dot(&self, q: &[f64], nu: &[f64]) -> DMatrix<f64> {
        let qd = self.s(q) * DVector::from_column_slice(nu);
        constraints::yaw_derivative(|q| self.s(q), q, 2, qd[2])
    }

    /// Sdot by extrapolated central differences along qd = S nu (no assumption on how S depends on q).
    pub fn s_dot_fd(&self, q: &[f64], nu: &[f64]) -> DMatrix<f64> {
        let qd = self.s(q) * DVector::from_column_slice(nu);
        directional(|q| self.s(q), q, qd.as_slice())
    }

    /// Mbar(q) = S^T M S (NV x NV).
    pub fn mbar(&self, q: &[f64]) -> DMatrix<f64> {
        let s = self.s(q);
        s.transpose() * self.m(q) * s
    }

    /// Cbar(q, nu) = S^T (M Sdot + C(q, S nu) S) (NV x NV).
    pub fn cbar(&self, q: &[f64], nu: &[f64]) -> DMatrix<f64> {
        let s = self.s(q);
        let qd = &s * DVector::from_column_slice(nu);
        s.transpose() * (self.m(q) * self.s_dot(q, nu) + self.c(q, qd.as_slice()) * &s)
    }

    /// Gbar(q) = S^T G (NV).
    pub fn gbar(&self, q: &[f64]) -> DVector<f64> {
        self.s(q).transpose() * self.g(q)
    }

    /// Bbar(q) = S^T B (NV x NU).
    pub fn bbar(&self, q: &[f64]) -> DMatrix<f64> {
        self.s(q).transpose() * self.b(q)
    }
}

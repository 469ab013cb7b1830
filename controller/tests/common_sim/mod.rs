//! Test fixture: a closed-form differential-drive base with two decoupled arm rotors (NQ = 5, NV = NU = 4).
//!
//! The base's mass centre is the base frame origin, the axle lies d behind it (a = (-d, 0)), both wheel
//! axes point along +y (s_R = s_L = +1). The arm joints are rotors of inertia j1, j2 that do not couple
//! to the base; joint 2 carries a pendulum term G = ml g sin(q2) so that gravity work can be switched
//! on. Full-order quantities are the textbook closed forms (docs/design.md "Reference models"); the reduced
//! ones are formed from them literally (Mbar = S^T M S, Cbar = S^T (M Sdot + C S)), like generated code.
#![allow(dead_code)]

use model::Dynamics;
use nalgebra::{SMatrix, SVector};

/// Parameters of the fixture.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rig {
    pub m: f64,
    pub inertia: f64,
    pub iw: f64,
    pub r: f64,
    pub l: f64,
    pub d: f64,
    pub j1: f64,
    pub j2: f64,
    pub ml: f64,
    pub g: f64,
}

impl Default for Rig {
    fn default() -> Self {
        Self {
            m: 12.0,
            inertia: 5.0,
            iw: 0.001,
            r: 0.05,
            l: 0.175,
            d: 0.05,
            j1: 1.0,
            j2: 1.0,
            ml: 0.051,
            g: 0.0,
        }
    }
}

impl Rig {
    /// S(q) and Sdot(q, nu) of docs/design.md with a = (-d, 0).
    fn s_and_sdot(
        &self,
        q: &SVector<f64, 5>,
        nu: &SVector<f64, 4>,
    ) -> (SMatrix<f64, 5, 4>, SMatrix<f64, 5, 4>) {
        let (s, c) = q[2].sin_cos();
        let d = self.d;
        let mut sm = SMatrix::<f64, 5, 4>::zeros();
        sm[(0, 0)] = c;
        sm[(0, 1)] = -d * s;
        sm[(1, 0)] = s;
        sm[(1, 1)] = d * c;
        sm[(2, 1)] = 1.0;
        sm[(3, 2)] = 1.0;
        sm[(4, 3)] = 1.0;
        let w = nu[1];
        let mut sd = SMatrix::<f64, 5, 4>::zeros();
        sd[(0, 0)] = -s * w;
        sd[(0, 1)] = -d * c * w;
        sd[(1, 0)] = c * w;
        sd[(1, 1)] = -d * s * w;
        (sm, sd)
    }
}

impl Dynamics<f64, 5, 4, 4, 1> for Rig {
    const NAME: &'static str = "rig";
    const COORDINATES: [&'static str; 5] = ["x", "y", "theta", "j1", "j2"];
    const VELOCITIES: [&'static str; 4] = ["v", "omega", "j1", "j2"];
    const INPUTS: [&'static str; 4] = ["wheel_r", "wheel_l", "j1", "j2"];
    // Continuous joints: the rig's pendulums turn freely, so no end stop takes energy out of the
    // conservation checks.
    const ARM_JOINTS: &'static [model::ArmJoint] = &[
        model::ArmJoint::continuous("j1"),
        model::ArmJoint::continuous("j2"),
    ];
    // Unrated wheels: the limits come from the motor model alone.
    const WHEEL_JOINTS: [model::ArmJoint; 2] = [
        model::ArmJoint::continuous("wheel_r"),
        model::ArmJoint::continuous("wheel_l"),
    ];
    const PARAM_NAMES: &'static [&'static str] = &[];

    fn wheel_radius(&self) -> f64 {
        self.r
    }
    fn axle_half_length(&self) -> f64 {
        self.l
    }
    fn axle_offset(&self) -> [f64; 2] {
        [-self.d, 0.0]
    }
    fn wheel_signs(&self) -> [f64; 2] {
        [1.0, 1.0]
    }
    fn mass_matrix(&self, q: &SVector<f64, 5>) -> SMatrix<f64, 5, 5> {
        let (s, c) = q[2].sin_cos();
        let k = 2.0 * self.iw / (self.r * self.r);
        let mut m = SMatrix::<f64, 5, 5>::zeros();
        m[(0, 0)] = self.m + k * c * c;
        m[(0, 1)] = k * s * c;
        m[(1, 0)] = k * s * c;
        m[(1, 1)] = self.m + k * s * s;
        m[(2, 2)] = self.inertia + k * self.l * self.l;
        m[(3, 3)] = self.j1;
        m[(4, 4)] = self.j2;
        m
    }
    fn coriolis_matrix(&self, q: &SVector<f64, 5>, qd: &SVector<f64, 5>) -> SMatrix<f64, 5, 5> {
        let (s, c) = q[2].sin_cos();
        let kw = 2.0 * self.iw / (self.r * self.r) * qd[2];
        let mut cm = SMatrix::<f64, 5, 5>::zeros();
        cm[(0, 0)] = -kw * c * s;
        cm[(0, 1)] = kw * c * c;
        cm[(1, 0)] = -kw * s * s;
        cm[(1, 1)] = kw * s * c;
        cm
    }
    fn gravity_vector(&self, q: &SVector<f64, 5>) -> SVector<f64, 5> {
        let mut g = SVector::<f64, 5>::zeros();
        g[4] = self.ml * self.g * q[4].sin();
        g
    }
    fn constraint_matrix(&self, q: &SVector<f64, 5>) -> SMatrix<f64, 1, 5> {
        let (s, c) = q[2].sin_cos();
        SMatrix::<f64, 1, 5>::from_row_slice(&[-s, c, -self.d, 0.0, 0.0])
    }
    fn null_space(&self, q: &SVector<f64, 5>) -> SMatrix<f64, 5, 4> {
        self.s_and_sdot(q, &SVector::zeros()).0
    }
    fn input_matrix(&self, q: &SVector<f64, 5>) -> SMatrix<f64, 5, 4> {
        let (s, c) = q[2].sin_cos();
        let (r, l) = (self.r, self.l);
        let mut b = SMatrix::<f64, 5, 4>::zeros();
        b[(0, 0)] = c / r;
        b[(1, 0)] = s / r;
        b[(2, 0)] = l / r;
        b[(0, 1)] = c / r;
        b[(1, 1)] = s / r;
        b[(2, 1)] = -l / r;
        b[(3, 2)] = 1.0;
        b[(4, 3)] = 1.0;
        b
    }
    fn reduced_mass_matrix(&self, q: &SVector<f64, 5>) -> SMatrix<f64, 4, 4> {
        let s = self.null_space(q);
        s.transpose() * self.mass_matrix(q) * s
    }
    fn reduced_coriolis_matrix(
        &self,
        q: &SVector<f64, 5>,
        nu: &SVector<f64, 4>,
    ) -> SMatrix<f64, 4, 4> {
        let (s, sd) = self.s_and_sdot(q, nu);
        let qd = s * nu;
        s.transpose() * (self.mass_matrix(q) * sd + self.coriolis_matrix(q, &qd) * s)
    }
    fn reduced_gravity_vector(&self, q: &SVector<f64, 5>) -> SVector<f64, 4> {
        self.null_space(q).transpose() * self.gravity_vector(q)
    }
    fn reduced_input_matrix(&self, q: &SVector<f64, 5>) -> SMatrix<f64, 4, 4> {
        self.null_space(q).transpose() * self.input_matrix(q)
    }
}

//! Hand-written closed-form model for tests: the classic differential-drive base (docs/design.md, reference
//! point d ahead of the axle, mass centre on the axle) carrying a decoupled planar two-link arm in a
//! vertical plane (Spong, Hutchinson and Vidyasagar, ch. 7). C is built from the Christoffel symbols of
//! the closed-form partial derivatives of M; the reduced quantities follow their definitions.

use model::Dynamics;
use nalgebra::{RealField, SMatrix, SVector};

/// Physical parameters of the fixture.
#[derive(Clone, Copy, Debug)]
pub struct Fixture<T> {
    /// Base mass, kg.
    pub m: T,
    /// Base yaw inertia about the reference point, kg m^2.
    pub i: T,
    /// Wheel spin inertia, kg m^2.
    pub iw: T,
    /// Wheel radius, m.
    pub r: T,
    /// Half axle length, m.
    pub l: T,
    /// Reference point ahead of the axle, m.
    pub d: T,
    /// Arm link masses, lengths, centre-of-mass distances, inertias, gravity.
    pub m1: T,
    pub m2: T,
    pub l1: T,
    pub lc1: T,
    pub lc2: T,
    pub i1: T,
    pub i2: T,
    pub g: T,
}

fn c<T: RealField + Copy>(x: f64) -> T {
    nalgebra::convert(x)
}

impl<T: RealField + Copy> Default for Fixture<T> {
    fn default() -> Self {
        Self {
            m: c(10.0),
            i: c(5.0),
            iw: c(0.01),
            r: c(0.05),
            l: c(0.175),
            d: c(0.1),
            m1: c(1.0),
            m2: c(1.0),
            l1: c(0.3),
            lc1: c(0.15),
            lc2: c(0.15),
            i1: c(0.5),
            i2: c(0.5),
            g: c(9.81),
        }
    }
}

impl<T: RealField + Copy> Fixture<T> {
    /// 2 I_w / r^2, the wheel-spin inertia seen by the base.
    fn kw(&self) -> T {
        c::<T>(2.0) * self.iw / (self.r * self.r)
    }

    /// Partial derivative dM/dq_k in closed form (only theta and q2 enter M).
    pub fn dmass(&self, q: &SVector<T, 5>, k: usize) -> SMatrix<T, 5, 5> {
        let mut dm = SMatrix::<T, 5, 5>::zeros();
        let (s, co) = q[2].sin_cos();
        match k {
            2 => {
                let kw = self.kw();
                let md = self.m * self.d;
                dm[(0, 0)] = -kw * c::<T>(2.0) * s * co;
                dm[(0, 1)] = kw * (co * co - s * s);
                dm[(1, 0)] = dm[(0, 1)];
                dm[(1, 1)] = kw * c::<T>(2.0) * s * co;
                dm[(0, 2)] = md * co;
                dm[(2, 0)] = md * co;
                dm[(1, 2)] = md * s;
                dm[(2, 1)] = md * s;
            }
            4 => {
                let h = self.m2 * self.l1 * self.lc2 * q[4].sin();
                dm[(3, 3)] = -c::<T>(2.0) * h;
                dm[(3, 4)] = -h;
                dm[(4, 3)] = -h;
            }
            _ => {}
        }
        dm
    }

    /// S(q) and dS/dtheta for a = (-d, 0).
    fn s_and_ds(&self, q: &SVector<T, 5>) -> (SMatrix<T, 5, 4>, SMatrix<T, 5, 4>) {
        let (s, co) = q[2].sin_cos();
        let mut sm = SMatrix::<T, 5, 4>::zeros();
        sm[(0, 0)] = co;
        sm[(0, 1)] = -self.d * s;
        sm[(1, 0)] = s;
        sm[(1, 1)] = self.d * co;
        sm[(2, 1)] = T::one();
        sm[(3, 2)] = T::one();
        sm[(4, 3)] = T::one();
        let mut ds = SMatrix::<T, 5, 4>::zeros();
        ds[(0, 0)] = -s;
        ds[(0, 1)] = -self.d * co;
        ds[(1, 0)] = co;
        ds[(1, 1)] = -self.d * s;
        (sm, ds)
    }
}

impl<T: RealField + Copy> Dynamics<T, 5, 4, 4, 1> for Fixture<T> {
    const NAME: &'static str = "fixture";
    const COORDINATES: [&'static str; 5] = ["x", "y", "theta", "q1", "q2"];
    const VELOCITIES: [&'static str; 4] = ["v", "omega", "q1", "q2"];
    const INPUTS: [&'static str; 4] = ["wheel_r", "wheel_l", "q1", "q2"];
    const ARM_JOINTS: &'static [model::ArmJoint] = &[
        model::ArmJoint {
            name: "q1",
            kind: model::JointKind::Revolute,
            lower: -core::f64::consts::PI,
            upper: core::f64::consts::PI,
            effort: f64::INFINITY,
            velocity: f64::INFINITY,
        },
        model::ArmJoint {
            name: "q2",
            kind: model::JointKind::Revolute,
            lower: -core::f64::consts::PI,
            upper: core::f64::consts::PI,
            effort: f64::INFINITY,
            velocity: f64::INFINITY,
        },
    ];
    // Unrated wheels: the limits come from the motor model alone.
    const WHEEL_JOINTS: [model::ArmJoint; 2] = [
        model::ArmJoint::continuous("wheel_r"),
        model::ArmJoint::continuous("wheel_l"),
    ];
    const PARAM_NAMES: &'static [&'static str] = &[];

    fn wheel_radius(&self) -> T {
        self.r
    }
    fn axle_half_length(&self) -> T {
        self.l
    }
    fn axle_offset(&self) -> [T; 2] {
        [-self.d, T::zero()]
    }
    fn wheel_signs(&self) -> [T; 2] {
        [T::one(), T::one()]
    }

    fn mass_matrix(&self, q: &SVector<T, 5>) -> SMatrix<T, 5, 5> {
        let (s, co) = q[2].sin_cos();
        let kw = self.kw();
        let md = self.m * self.d;
        let mut m = SMatrix::<T, 5, 5>::zeros();
        m[(0, 0)] = self.m + kw * co * co;
        m[(0, 1)] = kw * s * co;
        m[(1, 0)] = kw * s * co;
        m[(1, 1)] = self.m + kw * s * s;
        m[(0, 2)] = md * s;
        m[(2, 0)] = md * s;
        m[(1, 2)] = -md * co;
        m[(2, 1)] = -md * co;
        m[(2, 2)] = self.i + kw * self.l * self.l;
        let c2 = q[4].cos();
        let (m2, l1, lc1, lc2) = (self.m2, self.l1, self.lc1, self.lc2);
        m[(3, 3)] = self.m1 * lc1 * lc1
            + m2 * (l1 * l1 + lc2 * lc2 + c::<T>(2.0) * l1 * lc2 * c2)
            + self.i1
            + self.i2;
        m[(3, 4)] = m2 * (lc2 * lc2 + l1 * lc2 * c2) + self.i2;
        m[(4, 3)] = m[(3, 4)];
        m[(4, 4)] = m2 * lc2 * lc2 + self.i2;
        m
    }

    /// C_ij = sum_k 1/2 (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i) qd_k.
    fn coriolis_matrix(&self, q: &SVector<T, 5>, qd: &SVector<T, 5>) -> SMatrix<T, 5, 5> {
        let dms: [SMatrix<T, 5, 5>; 5] = core::array::from_fn(|k| self.dmass(q, k));
        SMatrix::from_fn(|i, j| {
            (0..5).fold(T::zero(), |acc, k| {
                acc + c::<T>(0.5) * (dms[k][(i, j)] + dms[j][(i, k)] - dms[i][(j, k)]) * qd[k]
            })
        })
    }

    fn gravity_vector(&self, q: &SVector<T, 5>) -> SVector<T, 5> {
        let c1 = q[3].cos();
        let c12 = (q[3] + q[4]).cos();
        let g2 = self.m2 * self.lc2 * self.g * c12;
        SVector::from([
            T::zero(),
            T::zero(),
            T::zero(),
            (self.m1 * self.lc1 + self.m2 * self.l1) * self.g * c1 + g2,
            g2,
        ])
    }

    fn constraint_matrix(&self, q: &SVector<T, 5>) -> SMatrix<T, 1, 5> {
        let (s, co) = q[2].sin_cos();
        SMatrix::from_row_slice(&[-s, co, -self.d, T::zero(), T::zero()])
    }

    fn null_space(&self, q: &SVector<T, 5>) -> SMatrix<T, 5, 4> {
        self.s_and_ds(q).0
    }

    fn input_matrix(&self, q: &SVector<T, 5>) -> SMatrix<T, 5, 4> {
        let (s, co) = q[2].sin_cos();
        let ir = T::one() / self.r;
        let mut b = SMatrix::<T, 5, 4>::zeros();
        b[(0, 0)] = co * ir;
        b[(0, 1)] = co * ir;
        b[(1, 0)] = s * ir;
        b[(1, 1)] = s * ir;
        b[(2, 0)] = self.l * ir;
        b[(2, 1)] = -self.l * ir;
        b[(3, 2)] = T::one();
        b[(4, 3)] = T::one();
        b
    }

    fn reduced_mass_matrix(&self, q: &SVector<T, 5>) -> SMatrix<T, 4, 4> {
        let s = self.null_space(q);
        s.transpose() * self.mass_matrix(q) * s
    }

    fn reduced_coriolis_matrix(&self, q: &SVector<T, 5>, nu: &SVector<T, 4>) -> SMatrix<T, 4, 4> {
        let (s, ds) = self.s_and_ds(q);
        let qd = s * nu;
        let sdot = ds * qd[2];
        s.transpose() * (self.mass_matrix(q) * sdot + self.coriolis_matrix(q, &qd) * s)
    }

    fn reduced_gravity_vector(&self, q: &SVector<T, 5>) -> SVector<T, 4> {
        self.null_space(q).transpose() * self.gravity_vector(q)
    }

    fn reduced_input_matrix(&self, q: &SVector<T, 5>) -> SMatrix<T, 4, 4> {
        self.null_space(q).transpose() * self.input_matrix(q)
    }
}

/// The paper's gains with this fixture, feedback mode selectable.
pub type Ctl<T> = controller::Controller<T, Fixture<T>, 5, 4, 4, 1, 2, 18, 18>;

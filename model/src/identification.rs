//! The identification interface of a model with symbolic parameters: standard inertial
//! parameters, the regressor of the reduced dynamics and its base parameters.
//!
//! The reduced dynamics are linear in the inertial parameters,
//! Mbar(q) nudot + Cbar(q, nu) nu + Gbar(q) = Y(q, nu, nudot) theta, with theta ten standard
//! parameters per lumped link (mass, first moments m c in link axes, the inertia tensor about the
//! link frame's origin in link axes). Only NB linear combinations beta of theta (the base
//! parameters) act on the dynamics: Y theta = Y_b beta.

use nalgebra::{RealField, SMatrix, SVector};

/// The standard parameters of one link from its mass m (kg), centre of mass c (m, link axes) and
/// inertia about the centre of mass I_c = (xx, xy, xz, yy, yz, zz) (kg m^2, link axes):
/// (m, m c_x, m c_y, m c_z, I_o) with I_o = I_c + m (c^T c 1 - c c^T) in the same entry order.
pub fn standard_of_body<T: RealField + Copy>(m: T, c: [T; 3], ic: [T; 6]) -> [T; 10] {
    let [x, y, z] = c;
    let [xx, xy, xz, yy, yz, zz] = ic;
    [
        m,
        m * x,
        m * y,
        m * z,
        xx + m * (y * y + z * z),
        xy - m * x * y,
        xz - m * x * z,
        yy + m * (x * x + z * z),
        yz - m * y * z,
        zz + m * (x * x + y * y),
    ]
}

/// The inverse of [`standard_of_body`] for the ten entries of `theta` from `at`: (m, c, I_c)
/// with c = (m c) / m and I_c = I_o - m (c^T c 1 - c c^T); a link without mass gets c = 0 and
/// I_c = I_o.
pub fn body_of_standard<T: RealField + Copy, const N: usize>(
    theta: &SVector<T, N>,
    at: usize,
) -> (T, [T; 3], [T; 6]) {
    let t = |k: usize| theta.get(at + k).copied().unwrap_or_else(T::zero);
    let m = t(0);
    let c = if m == T::zero() {
        [T::zero(); 3]
    } else {
        [t(1) / m, t(2) / m, t(3) / m]
    };
    let [x, y, z] = c;
    let ic = [
        t(4) - m * (y * y + z * z),
        t(5) + m * x * y,
        t(6) + m * x * z,
        t(7) - m * (x * x + z * z),
        t(8) + m * y * z,
        t(9) - m * (x * x + y * y),
    ];
    (m, c, ic)
}

/// The regressor and base parameters of a generated model with symbolic parameters; every
/// `model::<robot>::Model<T>` of such a robot implements it.
///
/// NTH = 10 per lumped link standard parameters, NB base parameters; q (NQ), nu and nudot (NV)
/// follow the conventions of [`crate::Dynamics`].
pub trait Identification<
    T: RealField + Copy,
    const NQ: usize,
    const NV: usize,
    const NTH: usize,
    const NB: usize,
>
{
    /// Names of the standard parameters: `m_<link>, mx_<link>, my_<link>, mz_<link>,
    /// xx_<link>, xy_<link>, xz_<link>, yy_<link>, yz_<link>, zz_<link>` per link.
    const STANDARD_PARAMETERS: &'static [&'static str];
    /// Names of the base parameters (`<name>r_<link>` when others are grouped into it).
    const BASE_PARAMETERS: &'static [&'static str];
    /// Each base parameter as a linear combination of standard parameters.
    const BASE_PARAMETER_EXPRESSIONS: &'static [&'static str];
    /// Index into the standard parameters of each base parameter's leading parameter.
    const BASE_COLUMNS: &'static [usize];
    /// Standard parameters that do not act on the reduced dynamics (zero columns of Y).
    const UNIDENTIFIABLE: &'static [&'static str];
    /// Standard parameters regrouped into base parameters (dependent columns of Y).
    const REGROUPED: &'static [&'static str];

    /// theta (NTH) of the model's parameters.
    fn standard_parameters(&self) -> SVector<T, NTH>;
    /// The same model with its inertial parameters replaced by those of `theta`.
    fn with_standard_parameters(&self, theta: &SVector<T, NTH>) -> Self
    where
        Self: Sized;
    /// Y(q, nu, nudot), NV x NTH: Y theta = Mbar nudot + Cbar nu + Gbar.
    fn regressor(
        &self,
        q: &SVector<T, NQ>,
        nu: &SVector<T, NV>,
        nudot: &SVector<T, NV>,
    ) -> SMatrix<T, NV, NTH>;
    /// Y_b(q, nu, nudot), NV x NB: the base columns of Y, Y_b beta = Y theta.
    fn base_regressor(
        &self,
        q: &SVector<T, NQ>,
        nu: &SVector<T, NV>,
        nudot: &SVector<T, NV>,
    ) -> SMatrix<T, NV, NB>;
    /// beta (NB) of theta (NTH): beta = P theta with the grouping of `BASE_PARAMETER_EXPRESSIONS`.
    fn base_parameters(&self, theta: &SVector<T, NTH>) -> SVector<T, NB>;
}

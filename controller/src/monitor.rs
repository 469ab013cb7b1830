//! Runtime stability monitor: the paper's Lyapunov function V4 (46) and the ultimate bound (73).

use crate::config::{Gains, MonitorBounds};
use crate::kinematics::lyapunov_v1_with_cos;
use nalgebra::{RealField, SMatrix, SVector};

/// V4 = V1 + 1/2 (S E)^T M (S E), eq. (46), with E = (e_c, r) in R^NV (S E is the paper's [S_v e_c; r]
/// because S = blockdiag(S_v, I)), computed as V1 + 1/2 E^T Mbar E: Mbar = S^T M S is the reduced mass
/// matrix of `model::Dynamics::reduced_mass_matrix`, so no M(q), S(q) or NQ x NQ quadratic form is
/// needed; cos e3 comes from the kinematic law.
pub fn v4_reduced<T: RealField + Copy, const NV: usize>(
    mbar: &SMatrix<T, NV, NV>,
    e: &[T; 3],
    cos_e3: T,
    big_e: &SVector<T, NV>,
    k2: T,
) -> T {
    lyapunov_v1_with_cos(e, cos_e3, k2) + big_e.dot(&(mbar * big_e)) / (T::one() + T::one())
}

/// Ultimate bound of ||E||, eq. (73): (k6 W_M^2 / 4 + eps_N + tau_N) / kbar, kbar = min(diag k4, diag k5).
pub fn ultimate_bound<T: RealField + Copy, const NA: usize>(
    g: &Gains<T, NA>,
    b: &MonitorBounds<T>,
) -> T {
    let kbar =
        g.k4.iter()
            .chain(g.k5.iter())
            .fold(T::max_value().unwrap_or_else(T::one), |a, k| a.min(*k));
    let four = nalgebra::convert::<f64, T>(4.0);
    (g.k6 * b.w_ideal * b.w_ideal / four + b.eps + b.tau_d) / kbar
}

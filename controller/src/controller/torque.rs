//! Torque mapping: reduced torques to wheel torques through Bbar = blockdiag(Bbar_v, I), the clamps of
//! the actuator limits, and the small vector helpers of the reduced coordinates.
//!
//! The convention is tau = Bbar^+ taubar, the least-squares solution of Bbar tau = taubar, which for
//! Bbar = blockdiag(Bbar_v, I) is tau_w = Bbar_v^-1 taubar_v on the wheels and the reduced torque itself
//! on the arm. The model's `Dynamics::inverse_dynamics` follows the same convention, so the
//! computed-torque feedforward it returns maps back to reduced coordinates as Bbar tau.

use crate::lit;
use nalgebra::{Matrix2, RealField, SMatrix, SVector, Vector2};

/// x clamped to [-limit, limit] (limit >= 0, as every configured limit is), and whether it was
/// clamped; a non-finite x gives (0, true).
///
/// Each bound is a comparison of the value it bounds, `min(limit, x)` then `max(-limit, .)` in the
/// x86 sense (`a < b ? a : b`), which are one `minsd` and one `maxsd`; `RealField::clamp` tests x
/// against both bounds, which compiled to a compare-and-blend of seven instructions per clamp. For
/// limit >= 0 the two give the same value, signed zeros and NaN included.
pub(super) fn clamp_abs<T: RealField + Copy>(x: T, limit: T) -> (T, bool) {
    if !x.is_finite() {
        return (T::zero(), true);
    }
    let upper = if limit < x { limit } else { x };
    let y = if upper < -limit { -limit } else { upper };
    (y, y != x)
}

/// The 2 x 2 wheel block Bbar_v of Bbar, if it is well conditioned: |det| > 1e-9 max|entry|^2.
pub(super) fn wheel_block<T: RealField + Copy, const NV: usize, const NU: usize>(
    b: &SMatrix<T, NV, NU>,
) -> Option<Matrix2<T>> {
    let at = |i: usize, j: usize| b.get((i, j)).copied();
    let m = Matrix2::new(at(0, 0)?, at(0, 1)?, at(1, 0)?, at(1, 1)?);
    let det = m.determinant();
    let scale = m.amax();
    (m.iter().all(|x| x.is_finite()) && det.abs() > lit::<T>(1e-9) * scale * scale).then_some(m)
}

/// Solves Bbar_v tau_w = taubar_v with nalgebra's LU (None when singular).
pub(super) fn solve_wheels<T: RealField + Copy>(b: &Matrix2<T>, taubar: [T; 2]) -> Option<[T; 2]> {
    let x = b.lu().solve(&Vector2::new(taubar[0], taubar[1]))?;
    let out = [x.x, x.y];
    out.iter().all(|v| v.is_finite()).then_some(out)
}

/// Stacks a vehicle pair and an arm vector into an NV-vector (v part first).
pub(super) fn stack<T: RealField + Copy, const NV: usize, const NA: usize>(
    v: [T; 2],
    a: &[T; NA],
) -> SVector<T, NV> {
    SVector::from_fn(|i, _| {
        if i < 2 {
            v.get(i).copied().unwrap_or_else(T::zero)
        } else {
            a.get(i - 2).copied().unwrap_or_else(T::zero)
        }
    })
}

/// The vehicle part (first two entries) of an NV-vector.
pub(super) fn head<T: RealField + Copy, const NV: usize>(v: &SVector<T, NV>) -> [T; 2] {
    [
        v.get(0).copied().unwrap_or_else(T::zero),
        v.get(1).copied().unwrap_or_else(T::zero),
    ]
}

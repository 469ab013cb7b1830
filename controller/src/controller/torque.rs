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

/// The wheel pair t scaled by limit / max|t_i| when that is below one (limit >= 0), and whether it
/// was: the ratio of the two, and so the direction of the force and yaw torque they give, is kept. A
/// non-finite entry leaves t to [`clamp_abs`] (which zeroes it).
pub(super) fn scale_to_limit<T: RealField + Copy>(t: [T; 2], limit: T) -> ([T; 2], bool) {
    let peak = t[0].abs().max(t[1].abs());
    if !peak.is_finite() || peak <= limit {
        return (t, false);
    }
    let s = limit / peak;
    ([t[0] * s, t[1] * s], true)
}

/// The vehicle accelerations a = (vdot, omegadot) limited to what the wheels can give at this state:
/// |vdot| <= F_max / Mbar_00 and |omegadot| <= N_max / Mbar_11, where F_max = (|Bbar_00| + |Bbar_01|)
/// tau_max and N_max = (|Bbar_10| + |Bbar_11|) tau_max are the force and the yaw torque of both wheels
/// at their limit tau_max (N m). Each bound takes the whole limit for its own axis, so it never
/// restricts an acceleration the wheels could give; an unlimited or non-finite bound leaves a alone.
pub(super) fn achievable_acceleration<T: RealField + Copy, const NV: usize, const NU: usize>(
    a: [T; 2],
    bbar: &SMatrix<T, NV, NU>,
    mbar: &SMatrix<T, NV, NV>,
    tau_max: T,
) -> [T; 2] {
    core::array::from_fn(|i| {
        let b = |j: usize| bbar.get((i, j)).map_or(T::zero(), |x| x.abs());
        let bound = (b(0) + b(1)) * tau_max / mbar.get((i, i)).copied().unwrap_or_else(T::one);
        let x = a.get(i).copied().unwrap_or_else(T::zero);
        if bound.is_finite() && bound >= T::zero() && x.is_finite() {
            clamp_abs(x, bound).0
        } else {
            x
        }
    })
}

/// The torque at each wheel that the ground's grip takes, a Mbar_00 r / 2 for a traction acceleration
/// a = mu g (m/s^2), wheel radius r (m) and forward inertia Mbar_00 (kg): the friction force mu m g of
/// the whole weight on the two driven wheels, with Mbar_00 (the mass plus the wheels' reflected spin
/// inertia) standing for m, so the bound is never below the grip. +inf when a is; NaN for a NaN entry
/// (a comparison with it is false, so a caller taking the lower of it and a limit keeps the limit).
pub(super) fn traction_torque<T: RealField + Copy, const NV: usize>(
    mbar: &SMatrix<T, NV, NV>,
    radius: T,
    accel: T,
) -> T {
    let m = mbar.get((0, 0)).copied().unwrap_or_else(T::zero);
    accel * m * radius.abs() * lit::<T>(0.5)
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

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Matrix3x2;

    #[test]
    fn a_pair_over_the_limit_is_scaled_as_a_whole() {
        // Below or at the limit: untouched, to the bit.
        assert_eq!(scale_to_limit([3.0, -8.0], 8.0), ([3.0, -8.0], false));
        // A turning demand of +-60 with 20 forward: (80, -40) scaled by 0.1 keeps the forward part.
        let (t, s) = scale_to_limit([80.0_f64, -40.0], 8.0);
        assert!(s);
        assert!(
            (t[0] - 8.0).abs() < 1e-12 && (t[1] + 4.0).abs() < 1e-12,
            "{t:?}"
        );
        assert!(t[0] + t[1] > 0.0, "the forward force survives");
        // A non-finite entry is left for the clamp, which zeroes it.
        assert!(!scale_to_limit([f64::NAN, 1.0], 8.0).1);
        assert!(!scale_to_limit([f64::INFINITY, 1.0], 8.0).1);
    }

    /// A differential drive with r = 0.1 m, l = 0.25 m and one arm joint: F = (tau_R + tau_L) / r,
    /// N = l (tau_R - tau_L) / r; Mbar_00 = 40 kg, Mbar_11 = 5 kg m^2. Returns (r, Bbar, Mbar).
    fn differential_drive() -> (f64, SMatrix<f64, 3, 3>, nalgebra::Matrix3<f64>) {
        let (r, l) = (0.1, 0.25);
        let b = Matrix3x2::new(1.0 / r, 1.0 / r, l / r, -l / r, 0.0, 0.0);
        let m = nalgebra::Matrix3::new(40.0, 0.0, 0.0, 0.0, 5.0, 0.0, 0.0, 0.0, 1.0);
        let bbar = SMatrix::<f64, 3, 3>::from_fn(|i, j| if j < 2 { b[(i, j)] } else { 0.0 });
        (r, bbar, m)
    }

    #[test]
    fn the_feedforward_acceleration_is_bounded_by_what_the_wheels_give() {
        let (_, bbar, m) = differential_drive();
        // 8 N m per wheel: F_max = 160 N -> 4 m/s^2; N_max = 40 N m -> 8 rad/s^2.
        let a = achievable_acceleration([10.0, -20.0], &bbar, &m, 8.0);
        assert!(
            (a[0] - 4.0).abs() < 1e-12 && (a[1] + 8.0).abs() < 1e-12,
            "{a:?}"
        );
        // Inside the bounds, or without a limit: the same bits.
        assert_eq!(
            achievable_acceleration([3.9, 7.9], &bbar, &m, 8.0),
            [3.9, 7.9]
        );
        assert_eq!(
            achievable_acceleration([1e9, -1e9], &bbar, &m, f64::INFINITY),
            [1e9, -1e9]
        );
    }

    #[test]
    fn the_grip_bounds_the_forward_acceleration_by_mu_g() {
        let (r, bbar, m) = differential_drive();
        // mu g = 6 m/s^2 (mu = 0.6): mu m g r / 2 = 6 * 40 * 0.1 / 2 = 12 N m per wheel.
        let grip = traction_torque(&m, r, 6.0);
        assert!((grip - 12.0).abs() < 1e-12, "{grip}");
        // Forward: both wheels at the grip give exactly mu g. Yaw: the friction torque mu m g l of
        // the two wheels pushing opposite ways over Mbar_11, 6 * 40 * 0.25 / 5 = 12 rad/s^2.
        let a = achievable_acceleration([100.0, -100.0], &bbar, &m, grip);
        assert!(
            (a[0] - 6.0).abs() < 1e-12 && (a[1] + 12.0).abs() < 1e-12,
            "{a:?}"
        );
        // A negative radius (a wheel mounted the other way round) bounds the same; no grip limit is
        // an infinite torque, which leaves the wheel limit in force.
        assert_eq!(traction_torque(&m, -r, 6.0), grip);
        assert_eq!(traction_torque(&m, r, f64::INFINITY), f64::INFINITY);
    }
}

//! Kinematic tracking law of the axle midpoint (paper eq. (24)-(26), corrected as in docs/design.md).
//!
//! Poses are (x, y, theta) of the axle midpoint in the world frame. The body-frame error is
//! e = Gamma(theta) (p_ref - p); the velocity command v_c = v_r cos e3 + k1 e1,
//! omega_c = omega_r + k2 v_r e2 + k3 v_r sin e3 makes V1 = (e1^2 + e2^2)/2 + (1 - cos e3)/k2 decrease as
//! V1dot = -k1 e1^2 - (k3/k2) v_r sin^2 e3 when the robot moves at v_c.

use nalgebra::RealField;

/// Wraps an angle to (-pi, pi] through atan2, so that heading errors never grow with turns.
pub fn wrap_angle<T: RealField + Copy>(a: T) -> T {
    let (s, c) = crate::sin_cos(a);
    crate::atan2(s, c)
}

/// Body-frame tracking error e = Gamma(theta) (p_ref - p), eq. (26): e1 = c dx + s dy, e2 = -s dx + c dy,
/// e3 = wrap(theta_ref - theta). Inputs and output are 3-vectors (m, m, rad).
pub fn tracking_error<T: RealField + Copy>(pose: &[T; 3], reference: &[T; 3]) -> [T; 3] {
    let [x, y, th] = *pose;
    let [xr, yr, thr] = *reference;
    let (s, c) = crate::sin_cos(th);
    let (dx, dy) = (xr - x, yr - y);
    [c * dx + s * dy, -s * dx + c * dy, wrap_angle(thr - th)]
}

/// Velocity command (25): v_c = v_r cos e3 + k1 e1, omega_c = omega_r + k2 v_r e2 + k3 v_r sin e3.
pub fn velocity_command<T: RealField + Copy>(e: &[T; 3], v_r: T, omega_r: T, k: [T; 3]) -> [T; 2] {
    let [k1, k2, k3] = k;
    let (s3, c3) = crate::sin_cos(e[2]);
    [
        v_r * c3 + k1 * e[0],
        omega_r + k2 * v_r * e[1] + k3 * v_r * s3,
    ]
}

/// Error kinematics edot for a robot moving at (v, omega) and a reference at (v_r, omega_r):
/// e1dot = omega e2 - v + v_r cos e3, e2dot = -omega e1 + v_r sin e3, e3dot = omega_r - omega.
pub fn error_rate<T: RealField + Copy>(e: &[T; 3], v: T, omega: T, v_r: T, omega_r: T) -> [T; 3] {
    let (s3, c3) = crate::sin_cos(e[2]);
    [
        omega * e[1] - v + v_r * c3,
        -omega * e[0] + v_r * s3,
        omega_r - omega,
    ]
}

/// Analytic derivative of the velocity command along the error kinematics:
/// vdot_c = vdot_r cos e3 - v_r sin e3 e3dot + k1 e1dot,
/// omegadot_c = omegadot_r + k2 (vdot_r e2 + v_r e2dot) + k3 (vdot_r sin e3 + v_r cos e3 e3dot).
pub fn velocity_command_rate<T: RealField + Copy>(
    e: &[T; 3],
    edot: &[T; 3],
    v_r: T,
    vdot_r: T,
    omegadot_r: T,
    k: [T; 3],
) -> [T; 2] {
    let [k1, k2, k3] = k;
    let (s3, c3) = crate::sin_cos(e[2]);
    [
        vdot_r * c3 - v_r * s3 * edot[2] + k1 * edot[0],
        omegadot_r + k2 * (vdot_r * e[1] + v_r * edot[1]) + k3 * (vdot_r * s3 + v_r * c3 * edot[2]),
    ]
}

/// V1 = (e1^2 + e2^2)/2 + (1 - cos e3)/k2.
pub fn lyapunov_v1<T: RealField + Copy>(e: &[T; 3], k2: T) -> T {
    lyapunov_v1_with_cos(e, crate::sin_cos(e[2]).1, k2)
}

/// [`lyapunov_v1`] with cos e3 given, for callers that already have it (the kinematic law does).
pub fn lyapunov_v1_with_cos<T: RealField + Copy>(e: &[T; 3], cos_e3: T, k2: T) -> T {
    (e[0] * e[0] + e[1] * e[1]) / (T::one() + T::one()) + (T::one() - cos_e3) / k2
}

/// Everything the kinematic law produces in one period.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KinematicLaw<T> {
    /// Tracking error e.
    pub e: [T; 3],
    /// Error rate edot for the measured velocity.
    pub e_dot: [T; 3],
    /// Velocity command (v_c, omega_c).
    pub v_c: [T; 2],
    /// Its derivative along the error kinematics.
    pub v_c_dot: [T; 2],
    /// (sin, cos) of the robot heading, for callers that need them too.
    pub heading: (T, T),
    /// (sin, cos) of the heading error e3, for callers that need them too (V1 uses the cosine).
    pub heading_error: (T, T),
}

/// [`tracking_error`], [`velocity_command`], [`error_rate`] and [`velocity_command_rate`] fused, with
/// each sine and cosine evaluated once: pose and reference (x, y, theta), measured (v, omega),
/// reference (v_r, omega_r) and their rates (vdot_r, omegadot_r), gains (k1, k2, k3).
pub fn kinematic_law<T: RealField + Copy>(
    pose: &[T; 3],
    reference: &[T; 3],
    nu: [T; 2],
    vel_r: [T; 2],
    acc_r: [T; 2],
    k: [T; 3],
) -> KinematicLaw<T> {
    let [k1, k2, k3] = k;
    let [v, w] = nu;
    let [v_r, w_r] = vel_r;
    let [vdot_r, wdot_r] = acc_r;
    let (s, c) = model::trig::sin_cos(pose[2]);
    let (dx, dy) = (reference[0] - pose[0], reference[1] - pose[1]);
    // sin and cos of the wrapped angle equal those of the raw difference; wrapping by whole turns gives
    // the same angle as atan2(s3, c3) without another libm call.
    let d3 = reference[2] - pose[2];
    let (s3, c3) = model::trig::sin_cos(d3);
    let e = [
        c * dx + s * dy,
        -s * dx + c * dy,
        d3 - T::two_pi() * (d3 / T::two_pi()).round(),
    ];
    let e_dot = [w * e[1] - v + v_r * c3, -w * e[0] + v_r * s3, w_r - w];
    let v_c = [v_r * c3 + k1 * e[0], w_r + k2 * v_r * e[1] + k3 * v_r * s3];
    let v_c_dot = [
        vdot_r * c3 - v_r * s3 * e_dot[2] + k1 * e_dot[0],
        wdot_r + k2 * (vdot_r * e[1] + v_r * e_dot[1]) + k3 * (vdot_r * s3 + v_r * c3 * e_dot[2]),
    ];
    KinematicLaw {
        e,
        e_dot,
        v_c,
        v_c_dot,
        heading: (s, c),
        heading_error: (s3, c3),
    }
}

//! Wheel odometry from encoder increments (paper eq. (76)) with wrap-around of the i32 counters.
//!
//! Encoders count the wheel joint angle phi about its URDF axis; the forward rolling angle of wheel i is
//! s_i phi_i (s the model's wheel signs). Per period: rho_i = s_i 2 pi dn_i / counts_per_turn,
//! ds = (r/2)(rho_R + rho_L), dtheta = (r/2l)(rho_R - rho_L), theta_mid = theta + dtheta/2,
//! x += ds cos theta_mid, y += ds sin theta_mid, theta += dtheta. The pose is that of the axle midpoint.
//! Eq. (76) treats the path of one period as straight; here ds is multiplied by the chord factor
//! sin(dtheta/2)/(dtheta/2), which makes each step exact for a constant-curvature arc (the difference is
//! O(ds dtheta^2 / 24) per period and vanishes on straight lines).

use nalgebra::RealField;

/// Counter increment now - before with two's-complement wrap-around: correct as long as the wheel moves
/// less than 2^31 counts between two samples.
pub fn count_increment(before: i32, now: i32) -> i32 {
    now.wrapping_sub(before)
}

/// Wheel geometry and encoder resolution used by the odometry.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WheelGeometry<T> {
    /// Wheel radius r, m.
    pub radius: T,
    /// Half axle length l, m.
    pub half_axle: T,
    /// Wheel spin signs (s_R, s_L).
    pub signs: [T; 2],
    /// Encoder counts per wheel turn.
    pub counts_per_turn: T,
}

impl<T: RealField + Copy> WheelGeometry<T> {
    /// Forward rolling angles (rho_R, rho_L) = s 2 pi dn / counts_per_turn, rad, of count increments dn.
    pub fn rolling_angles(&self, dn: [i32; 2]) -> [T; 2] {
        self.factors().rolling_angles(dn)
    }

    /// Body displacement (ds, dtheta) = ((r/2)(rho_R + rho_L), (r/2l)(rho_R - rho_L)).
    pub fn displacement(&self, rho: [T; 2]) -> [T; 2] {
        self.factors().displacement(rho)
    }

    /// The geometry's factors of [`Self::rolling_angles`] and [`Self::displacement`], for a caller
    /// that integrates many periods with one geometry ([`Odometry::update_with`]).
    pub fn factors(&self) -> GeometryFactors<T> {
        let half_r = self.radius / (T::one() + T::one());
        GeometryFactors {
            signs: self.signs,
            k: T::two_pi() / self.counts_per_turn,
            half_r,
            turn: half_r / self.half_axle,
        }
    }
}

/// What [`WheelGeometry::rolling_angles`] and [`WheelGeometry::displacement`] work out from the
/// geometry before they use the increments: three divisions, done once per geometry rather than
/// at every period. The results are those of the two methods, bit for bit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GeometryFactors<T> {
    signs: [T; 2],
    /// 2 pi / counts_per_turn, rad per count.
    k: T,
    /// r / 2.
    half_r: T,
    /// (r / 2) / l.
    turn: T,
}

impl<T: RealField + Copy> GeometryFactors<T> {
    /// 2 pi / counts_per_turn, rad per count.
    pub fn rad_per_count(&self) -> T {
        self.k
    }

    /// [`WheelGeometry::rolling_angles`].
    pub fn rolling_angles(&self, dn: [i32; 2]) -> [T; 2] {
        let k = self.k;
        [
            self.signs[0] * k * nalgebra::convert::<f64, T>(f64::from(dn[0])),
            self.signs[1] * k * nalgebra::convert::<f64, T>(f64::from(dn[1])),
        ]
    }

    /// [`WheelGeometry::displacement`].
    pub fn displacement(&self, rho: [T; 2]) -> [T; 2] {
        [
            self.half_r * (rho[0] + rho[1]),
            self.turn * (rho[0] - rho[1]),
        ]
    }
}

/// Dead-reckoned pose of the axle midpoint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Odometry<T> {
    /// Geometry.
    pub geometry: WheelGeometry<T>,
    /// Pose (x, y, theta).
    pub pose: [T; 3],
}

impl<T: RealField + Copy> Odometry<T> {
    /// Starts at `pose`.
    pub fn new(geometry: WheelGeometry<T>, pose: [T; 3]) -> Self {
        Self { geometry, pose }
    }

    /// Integrates one period's count increments with eq. (76); returns (ds, dtheta).
    pub fn update(&mut self, dn: [i32; 2]) -> [T; 2] {
        let f = self.geometry.factors();
        self.update_with(dn, &f)
    }

    /// [`Self::update`] with the geometry's factors given (`self.geometry.factors()`, worked out
    /// once by a caller that keeps the geometry).
    pub fn update_with(&mut self, dn: [i32; 2], f: &GeometryFactors<T>) -> [T; 2] {
        let d = f.displacement(f.rolling_angles(dn));
        let [ds, dth] = d;
        let h = dth / (T::one() + T::one());
        let (sm, cm) = model::trig::sin_cos(self.pose[2] + h);
        let step = ds * crate::chord(h);
        self.pose = [
            self.pose[0] + step * cm,
            self.pose[1] + step * sm,
            self.pose[2] + dth,
        ];
        d
    }
}

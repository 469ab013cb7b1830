//! Reference trajectory: the unicycle (24) driven by sinusoidal v_r(t), omega_r(t), and arm sinusoids.

use crate::config::ReferenceConfig;
use crate::lit;
use nalgebra::RealField;

/// The reference at one instant: pose, body velocities and their rates, arm position, rate, acceleration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReferenceSample<T, const NA: usize> {
    /// Reference time, s.
    pub time: T,
    /// Pose (x_r, y_r, theta_r).
    pub pose: [T; 3],
    /// v_r, omega_r.
    pub velocity: [T; 2],
    /// vdot_r, omegadot_r.
    pub acceleration: [T; 2],
    /// q_rd.
    pub q: [T; NA],
    /// qdot_rd.
    pub qd: [T; NA],
    /// qddot_rd.
    pub qdd: [T; NA],
}

/// Integrates the reference pose over the periods the controller actually runs.
#[derive(Clone, Copy, Debug)]
pub struct Reference<T, const NA: usize> {
    cfg: ReferenceConfig<T, NA>,
    time: T,
    pose: [T; 3],
}

impl<T: RealField + Copy, const NA: usize> Reference<T, NA> {
    /// Starts at time 0 from `cfg.start`.
    pub fn new(cfg: ReferenceConfig<T, NA>) -> Self {
        Self {
            cfg,
            time: T::zero(),
            pose: cfg.start,
        }
    }

    /// Advances by dt with the exact unicycle step for v and omega frozen at the midpoint time:
    /// dtheta = omega dt, ds = v dt, x += ds sinc-weighted cos(theta + dtheta/2) (exact arc).
    pub fn advance(&mut self, dt: T) {
        let half = lit::<T>(0.5);
        let tm = self.time + dt * half;
        let (v, w) = (self.cfg.v.value(tm), self.cfg.omega.value(tm));
        let dth = w * dt;
        // Chord of an arc of length v dt and turn dth: 2 sin(dth/2)/dth, which tends to 1 for straight lines.
        let h = dth * half;
        let ds = v * dt * crate::chord(h);
        let (sm, cm) = model::trig::sin_cos(self.pose[2] + h);
        self.pose = [
            self.pose[0] + ds * cm,
            self.pose[1] + ds * sm,
            self.pose[2] + dth,
        ];
        self.time += dt;
    }

    /// The reference now.
    pub fn sample(&self) -> ReferenceSample<T, NA> {
        let t = self.time;
        let c = &self.cfg;
        let [v, vd, _] = c.v.eval(t);
        let [w, wd, _] = c.omega.eval(t);
        let arm: [[T; 3]; NA] =
            core::array::from_fn(|j| c.arm.get(j).map_or([T::zero(); 3], |s| s.eval(t)));
        ReferenceSample {
            time: t,
            pose: self.pose,
            velocity: [v, w],
            acceleration: [vd, wd],
            q: arm.map(|a| a[0]),
            qd: arm.map(|a| a[1]),
            qdd: arm.map(|a| a[2]),
        }
    }
}

//! The controller: estimator, kinematic law, dynamic law with RVFL compensation, torque mapping, limits,
//! fault handling and the Lyapunov monitor, one call per control period.

use crate::config::{Config, SafeArm};
use crate::faults::{self, FaultCode, LastSample};
use crate::hardware::{Commands, Hardware, Sensors};
use crate::monitor;
use crate::nn::{MAX_INPUTS, Rvfl, Signal};
use crate::odometry::{Odometry, WheelGeometry, count_increment};
use crate::reference::Reference;
use crate::telemetry::{StepOutput, Telemetry};
use crate::{Error, lit};
use model::Dynamics;
use nalgebra::{Matrix2, RealField, SMatrix, SVector, Vector2};

mod law;

/// The NN-compensated tracking controller for a robot model D with NA arm joints.
///
/// Dimensions: NQ = 3 + NA, NV = NU = 2 + NA (checked by [`Controller::new`]).
#[derive(Clone, Debug)]
pub struct Controller<
    T,
    D,
    const NQ: usize,
    const NV: usize,
    const NU: usize,
    const NC: usize,
    const NA: usize,
> {
    model: D,
    cfg: Config<T, NA>,
    reference: Reference<T, NA>,
    odometry: Odometry<T>,
    last: Option<LastSample<T, NA>>,
    /// Filtered (v, omega), wheel joint rates and arm rates.
    velocity: [T; 2],
    wheel_speed: [T; 2],
    arm_rate: [T; NA],
    /// Previous e_c and its filtered derivative.
    e_c_prev: Option<[T; 2]>,
    e_c_dot: [T; 2],
    nn_vehicle: Rvfl<T, 2>,
    nn_arm: Rvfl<T, NA>,
    /// Fault state: the active code and the sane samples seen since it cleared.
    fault: FaultCode,
    sane: u32,
    /// Last configuration q at which the law ran (for the holding effort).
    hold_q: SVector<T, NQ>,
}

/// The signals a network input vector is assembled from.
struct SignalValues<T, const NA: usize> {
    v_c: [T; 2],
    v_c_dot: [T; 2],
    e_c: [T; 2],
    e_c_dot: [T; 2],
    nu: [T; 2],
    sgn_wheel: [T; 2],
    e_r: [T; NA],
    e_r_dot: [T; NA],
    r: [T; NA],
    qd: [T; NA],
    qd_ref: [T; NA],
    qdd_ref: [T; NA],
    sgn_arm: [T; NA],
}

impl<T: RealField + Copy, const NA: usize> SignalValues<T, NA> {
    fn get(&self, s: Signal) -> &[T] {
        match s {
            Signal::Vc => &self.v_c,
            Signal::VcDot => &self.v_c_dot,
            Signal::Ec => &self.e_c,
            Signal::EcDot => &self.e_c_dot,
            Signal::Nu => &self.nu,
            Signal::SgnWheel => &self.sgn_wheel,
            Signal::Er => &self.e_r,
            Signal::ErDot => &self.e_r_dot,
            Signal::R => &self.r,
            Signal::QrDot => &self.qd,
            Signal::QrdDot => &self.qd_ref,
            Signal::QrdDDot => &self.qdd_ref,
            Signal::SgnArm => &self.sgn_arm,
        }
    }

    /// x = concat(scale_i * signal_i) into `out` (signals beyond MAX_INPUTS entries are dropped).
    fn fill(&self, inputs: &[Option<(Signal, T)>], out: &mut [T; MAX_INPUTS]) {
        // A fresh iterator over the free slots for every signal: one shared slot iterator zipped
        // with each signal would lose a slot at the end of every signal (zip polls its left side
        // first), which is the bug the tests below pin.
        let mut at = 0;
        for (s, scale) in inputs.iter().flatten() {
            let mut n = 0;
            for (d, v) in out.iter_mut().skip(at).zip(self.get(*s)) {
                *d = *scale * *v;
                n += 1;
            }
            at += n;
        }
    }
}

/// Smooth sign tanh(x / 0.1): the friction direction without chattering on quantised rates.
fn smooth_sign<T: RealField + Copy>(x: T) -> T {
    crate::nn::fast_tanh(x * lit(10.0))
}

/// First-order low-pass x += alpha (raw - x), alpha = dt / (tau + dt).
fn low_pass<T: RealField + Copy>(x: &mut T, raw: T, dt: T, tau: T) {
    *x += dt / (tau + dt) * (raw - *x);
}

fn clamp_abs<T: RealField + Copy>(x: T, limit: T) -> (T, bool) {
    if !x.is_finite() {
        return (T::zero(), true);
    }
    let y = x.clamp(-limit, limit);
    (y, y != x)
}

impl<T, D, const NQ: usize, const NV: usize, const NU: usize, const NC: usize, const NA: usize>
    Controller<T, D, NQ, NV, NU, NC, NA>
where
    T: RealField + Copy,
    D: Dynamics<T, NQ, NV, NU, NC>,
{
    /// Builds a controller after checking the configuration, the dimensions and the structure of the
    /// model's reduced input matrix Bbar = [[Bbar_v, 0], [0, I]] (wheel block 2 x 2 non-singular, arm
    /// block the identity) at a few configurations.
    pub fn new(model: D, config: Config<T, NA>) -> Result<Self, Error> {
        if NQ != NA + 3 || NV != NA + 2 || NU != NA + 2 {
            return Err(Error::Dimensions {
                model: D::NAME,
                nq: NQ,
                nv: NV,
                nu: NU,
                na: NA,
            });
        }
        config.validate()?;
        let geometry_ok = [model.wheel_radius(), model.axle_half_length()]
            .iter()
            .all(|x| x.is_finite() && *x > T::zero());
        if !geometry_ok {
            return Err(Error::InputMatrix {
                model: D::NAME,
                problem: "needs a positive wheel radius and axle half length",
            });
        }
        for k in 0..3 {
            let q = SVector::<T, NQ>::from_fn(|i, _| lit::<T>(0.37 * (k * (i + 1)) as f64));
            let b = model.reduced_input_matrix(&q);
            let scale = b.amax().max(T::one());
            let tol = scale * lit(1e-6);
            for i in 0..NV {
                for j in 0..NU {
                    let want = if i >= 2 && j >= 2 {
                        if i == j { T::one() } else { T::zero() }
                    } else if (i < 2) != (j < 2) {
                        T::zero()
                    } else {
                        continue;
                    };
                    if b.get((i, j)).is_none_or(|x| (*x - want).abs() > tol) {
                        return Err(Error::InputMatrix {
                            model: D::NAME,
                            problem: "is not blockdiag(Bbar_v, I)",
                        });
                    }
                }
            }
            if wheel_block::<T, NV, NU>(&b).is_none() {
                return Err(Error::InputMatrix {
                    model: D::NAME,
                    problem: "wheel block is singular",
                });
            }
        }
        let signs = model.wheel_signs();
        let geometry = WheelGeometry {
            radius: model.wheel_radius(),
            half_axle: model.axle_half_length(),
            signs,
            counts_per_turn: config.estimator.counts_per_turn,
        };
        Ok(Self {
            reference: Reference::new(config.reference),
            odometry: Odometry::new(geometry, config.estimator.initial_pose),
            last: None,
            velocity: [T::zero(); 2],
            wheel_speed: [T::zero(); 2],
            arm_rate: [T::zero(); NA],
            e_c_prev: None,
            e_c_dot: [T::zero(); 2],
            nn_vehicle: Rvfl::new(&config.nn_vehicle, config.nn_vehicle.input_len(NA)),
            nn_arm: Rvfl::new(&config.nn_arm, config.nn_arm.input_len(NA)),
            fault: FaultCode::Starting,
            sane: 0,
            hold_q: SVector::zeros(),
            model,
            cfg: config,
        })
    }

    /// The configuration.
    pub fn config(&self) -> &Config<T, NA> {
        &self.cfg
    }
    /// The model.
    pub fn model(&self) -> &D {
        &self.model
    }
    /// The vehicle network.
    pub fn nn_vehicle(&self) -> &Rvfl<T, 2> {
        &self.nn_vehicle
    }
    /// The arm network.
    pub fn nn_arm(&self) -> &Rvfl<T, NA> {
        &self.nn_arm
    }
    /// Estimated pose of the axle midpoint.
    pub fn pose(&self) -> [T; 3] {
        self.odometry.pose
    }

    /// Reads the hardware, steps, writes the commands: one control period.
    pub fn run_once(&mut self, hw: &mut impl Hardware<T, NA>) -> StepOutput<T, NA> {
        let s = hw.read();
        let out = self.step(&s);
        hw.write(&out.commands);
        out
    }

    /// One control period: checks the sample, updates the estimator, and either runs the law or writes the
    /// safe command. Recovery rule: after a fault, `faults.recovery_samples` consecutive sane samples are
    /// needed (the estimator runs on them, code `Recovering`) before the law runs again; the reference is
    /// frozen while the law does not run, so the robot resumes from where it stopped.
    pub fn step(&mut self, sensors: &Sensors<T, NA>) -> StepOutput<T, NA> {
        let mut tel = Telemetry::zero();
        tel.time = if sensors.time.is_finite() {
            sensors.time
        } else {
            T::zero()
        };
        let dt = match self.ingest(sensors) {
            Ok(dt) => dt,
            Err(code) => {
                self.fault = code;
                self.sane = 0;
                return self.safe_output(tel, code);
            }
        };
        if self.fault.is_fault() {
            self.sane = self.sane.saturating_add(1);
            if self.sane < self.cfg.faults.recovery_samples {
                return self.safe_output(tel, FaultCode::Recovering);
            }
            self.fault = FaultCode::None;
        }
        self.law(tel, sensors, dt)
    }
}

/// The 2 x 2 wheel block Bbar_v of Bbar, if it is well conditioned: |det| > 1e-9 max|entry|^2.
fn wheel_block<T: RealField + Copy, const NV: usize, const NU: usize>(
    b: &SMatrix<T, NV, NU>,
) -> Option<Matrix2<T>> {
    let at = |i: usize, j: usize| b.get((i, j)).copied();
    let m = Matrix2::new(at(0, 0)?, at(0, 1)?, at(1, 0)?, at(1, 1)?);
    let det = m.determinant();
    let scale = m.amax();
    (m.iter().all(|x| x.is_finite()) && det.abs() > lit::<T>(1e-9) * scale * scale).then_some(m)
}

/// Solves Bbar_v tau_w = taubar_v with nalgebra's LU (None when singular).
fn solve_wheels<T: RealField + Copy>(b: &Matrix2<T>, taubar: [T; 2]) -> Option<[T; 2]> {
    let x = b.lu().solve(&Vector2::new(taubar[0], taubar[1]))?;
    let out = [x.x, x.y];
    out.iter().all(|v| v.is_finite()).then_some(out)
}

impl<T, D, const NQ: usize, const NV: usize, const NU: usize, const NC: usize, const NA: usize>
    Controller<T, D, NQ, NV, NU, NC, NA>
where
    T: RealField + Copy,
    D: Dynamics<T, NQ, NV, NU, NC>,
{
    /// Checks a sample and updates the estimator; Ok(dt) when the law may run.
    ///
    /// A non-finite time or a bad arm sample is dropped whole (the next sample is compared with the last
    /// accepted one). A stalled or early clock also keeps the last sample, so the next period covers the
    /// whole interval. A clock going backwards re-seeds the estimator without integrating. Otherwise the
    /// sample is accepted; its encoder increments are integrated unless they are implausible (then they
    /// are discarded: the pose estimate keeps its last value).
    fn ingest(&mut self, s: &Sensors<T, NA>) -> Result<T, FaultCode> {
        let f = self.cfg.faults;
        if !s.time.is_finite() {
            return Err(FaultCode::NonFiniteTime);
        }
        let arm = faults::check_arm(&s.arm_positions, &self.cfg.limits, &f);
        if arm.is_fault() {
            return Err(arm);
        }
        let sample = LastSample {
            time: s.time,
            counts: s.wheel_counts,
            arm: s.arm_positions,
        };
        let Some(last) = self.last else {
            self.last = Some(sample);
            return Err(FaultCode::Starting);
        };
        let dt = s.time - last.time;
        let clock = faults::check_clock(dt, self.cfg.period, &f);
        match clock {
            FaultCode::ClockStalled | FaultCode::ClockEarly => return Err(clock),
            FaultCode::ClockBackwards | FaultCode::NonFiniteTime => {
                self.last = Some(sample);
                return Err(clock);
            }
            _ => {}
        }
        self.last = Some(sample);
        let dn = [
            count_increment(last.counts[0], s.wheel_counts[0]),
            count_increment(last.counts[1], s.wheel_counts[1]),
        ];
        let max = faults::max_count_increment(
            self.cfg.motor.max_wheel_speed(),
            dt,
            self.cfg.estimator.counts_per_turn,
            f.encoder_margin,
        );
        let enc = faults::check_encoders(dn, max);
        if enc.is_fault() {
            return Err(enc);
        }
        let [ds, dth] = self.odometry.update(dn);
        // After a long gap the filtered rates are stale: restart them from the average over the gap.
        let tau = if clock == FaultCode::ClockJump {
            T::zero()
        } else {
            self.cfg.estimator.velocity_filter
        };
        low_pass(&mut self.velocity[0], ds / dt, dt, tau);
        low_pass(&mut self.velocity[1], dth / dt, dt, tau);
        let k = T::two_pi() / self.cfg.estimator.counts_per_turn;
        for (w, d) in self.wheel_speed.iter_mut().zip(dn) {
            low_pass(
                w,
                k * nalgebra::convert::<f64, T>(f64::from(d)) / dt,
                dt,
                tau,
            );
        }
        for ((w, a), b) in self
            .arm_rate
            .iter_mut()
            .zip(last.arm.iter())
            .zip(s.arm_positions.iter())
        {
            low_pass(w, (*b - *a) / dt, dt, tau);
        }
        if clock.is_fault() {
            return Err(clock);
        }
        let arm_rate = faults::check_arm_rate(
            &last.arm,
            &s.arm_positions,
            dt,
            self.cfg.limits.arm_speed,
            f.encoder_margin,
        );
        if arm_rate.is_fault() {
            return Err(arm_rate);
        }
        Ok(dt)
    }

    /// The safe command: zero duty, zero or gravity-holding arm effort at the last configuration where the
    /// law ran, clamped to the effort limits.
    fn safe_output(&self, mut tel: Telemetry<T, NA>, fault: FaultCode) -> StepOutput<T, NA> {
        let mut arm_effort = [T::zero(); NA];
        if self.cfg.faults.safe_arm == SafeArm::Hold {
            let g = self.model.reduced_gravity_vector(&self.hold_q);
            for ((out, lim), gi) in arm_effort
                .iter_mut()
                .zip(self.cfg.limits.arm_effort.iter())
                .zip(g.iter().skip(2))
            {
                *out = clamp_abs(*gi, *lim).0;
            }
        }
        tel.pose = self.odometry.pose;
        tel.velocity = self.velocity;
        tel.wheel_speed = self.wheel_speed;
        let rs = self.reference.sample();
        tel.reference_time = rs.time;
        tel.reference_pose = rs.pose;
        tel.arm_reference = rs.q;
        tel.weight_norms = [self.nn_vehicle.weight_norm(), self.nn_arm.weight_norm()];
        tel.e_bound = monitor::ultimate_bound(&self.cfg.gains, &self.cfg.monitor);
        sanitize(&mut tel);
        StepOutput {
            commands: Commands {
                wheel_duty: [T::zero(); 2],
                arm_effort,
            },
            telemetry: tel,
            fault,
        }
    }
}

/// Replaces any non-finite telemetry value by zero, so that logs and plots never see NaN.
///
/// x * 0 is NaN exactly when x is infinite or NaN (and +-0 otherwise), so one pass of multiply-adds tells
/// whether any value needs fixing; only then does the second pass test and replace values one by one.
fn sanitize<T: RealField + Copy, const NA: usize>(t: &mut Telemetry<T, NA>) {
    let zero = T::zero();
    let mut probe = zero;
    visit_values(t, |x| probe += *x * zero);
    if probe.is_finite() {
        return;
    }
    visit_values(t, |x| {
        if !x.is_finite() {
            *x = zero;
        }
    });
}

/// Calls `f` on every scalar of the telemetry, field by field (fixed-size loops the compiler unrolls).
fn visit_values<T: RealField + Copy, const NA: usize>(
    t: &mut Telemetry<T, NA>,
    mut f: impl FnMut(&mut T),
) {
    for x in [
        &mut t.time,
        &mut t.reference_time,
        &mut t.e_norm,
        &mut t.v4,
        &mut t.e_bound,
    ] {
        f(x);
    }
    for a in [&mut t.reference_pose, &mut t.pose, &mut t.e] {
        a.iter_mut().for_each(&mut f);
    }
    for a in [
        &mut t.velocity,
        &mut t.v_c,
        &mut t.v_c_dot,
        &mut t.e_c,
        &mut t.nn_vehicle,
        &mut t.feedforward_vehicle,
        &mut t.taubar_v,
        &mut t.wheel_torque,
        &mut t.wheel_speed,
        &mut t.weight_norms,
    ] {
        a.iter_mut().for_each(&mut f);
    }
    for a in [
        &mut t.arm_reference,
        &mut t.e_r,
        &mut t.r,
        &mut t.nn_arm,
        &mut t.feedforward_arm,
    ] {
        a.iter_mut().for_each(&mut f);
    }
}

#[cfg(test)]
mod tests {
    use super::SignalValues;
    use crate::nn::{MAX_INPUTS, Signal};

    fn values() -> SignalValues<f64, 2> {
        let pair = |a: f64| [a, a + 0.5];
        SignalValues {
            v_c: pair(1.0),
            v_c_dot: pair(2.0),
            e_c: pair(3.0),
            e_c_dot: pair(4.0),
            nu: pair(5.0),
            sgn_wheel: pair(6.0),
            e_r: pair(7.0),
            e_r_dot: pair(8.0),
            r: pair(9.0),
            qd: pair(10.0),
            qd_ref: pair(11.0),
            qdd_ref: pair(12.0),
            sgn_arm: pair(13.0),
        }
    }

    /// The input vector is the plain concatenation of the scaled signals, with no gap between
    /// them (an earlier version skipped one slot after every signal, so the last signals of the
    /// paper's 18-input vectors never reached the networks).
    #[test]
    fn fill_concatenates_the_scaled_signals() {
        let inputs = [
            Some((Signal::Vc, 1.0)),
            None,
            Some((Signal::Ec, 2.0)),
            Some((Signal::SgnArm, -1.0)),
        ];
        let mut out = [0.0; MAX_INPUTS];
        values().fill(&inputs, &mut out);
        assert_eq!(&out[..6], &[1.0, 1.5, 6.0, 7.0, -13.0, -13.5]);
        assert!(out[6..].iter().all(|&x| x == 0.0));
    }

    /// Signals beyond the buffer are cut, never written out of bounds.
    #[test]
    fn fill_stops_at_the_buffer_end() {
        let inputs = [Some((Signal::Nu, 1.0)); MAX_INPUTS];
        let mut out = [0.0; MAX_INPUTS];
        values().fill(&inputs, &mut out);
        assert!(out.chunks(2).all(|c| c == [5.0, 5.5]));
    }
}

//! The state estimator: checks each sample, integrates the encoder odometry and filters the vehicle,
//! wheel and arm rates.

use crate::config::Config;
use crate::faults::{self, FaultCode, LastSample};
use crate::hardware::Sensors;
use crate::odometry::{GeometryFactors, Odometry, WheelGeometry, count_increment};
use nalgebra::RealField;

/// What the controller knows of the robot's motion: the odometry pose, the last accepted sample and the
/// filtered rates.
#[derive(Clone, Debug)]
pub(super) struct Estimator<T, const NA: usize> {
    pub(super) odometry: Odometry<T>,
    last: Option<LastSample<T, NA>>,
    /// Filtered (v, omega), m/s and rad/s.
    pub(super) velocity: [T; 2],
    /// Filtered wheel joint rates, rad/s.
    pub(super) wheel_speed: [T; 2],
    /// Filtered arm joint rates, rad/s or m/s.
    pub(super) arm_rate: [T; NA],
    /// Wheel rates (right, left), rad/s, of the last sample whose increments were both plausible and
    /// large enough to give their ratio: the curvature an untrusted increment is predicted with.
    trusted_rates: Option<[T; 2]>,
    /// Per wheel, its last increment that passed the encoder checks (whatever the other wheel's did),
    /// counts.
    accepted: [i32; 2],
    /// Per wheel, the stale limit (counts) over the period its accepted increment came from: the
    /// increment is compared with the limit of its own period, not of the current one, which after a
    /// clock jump (a missed run of periods) is many times longer.
    accepted_limit: [T; 2],
    /// Per wheel: its counter was found frozen and has not moved since. Its last moving increment is
    /// kept in `accepted`, so that the counter stays stale while the other wheel turns even once the
    /// robot has stopped (a frozen counter at rest reads like a wheel at rest).
    frozen: [bool; 2],
    /// Unfiltered arm joint rates over the last accepted period (the stuck-sensor check).
    arm_raw: [T; NA],
    /// The previous sample's time stamp and arm reading when both were finite, accepted or not (a
    /// reading beyond the limits is trusted when it is rate-consistent with it:
    /// [`faults::check_arm_trusting`]).
    arm_previous: Option<(T, [T; NA])>,
    /// The time stamp of the last accepted sample's arm positions, which a bad arm sample keeps: the
    /// arm rates of the next good reading span the whole gap since. None when the clock was re-seeded
    /// (it went backwards) while the arm samples were bad: that reading has no stamp in the new clock,
    /// so the next good one is accepted without a rate.
    arm_time: Option<T>,
    /// The next arm rate restarts the filtered rates (the reading before it had no stamp).
    arm_restart: bool,
    /// The factors of the checks and of the odometry that depend on the configuration and the
    /// geometry only, worked out once.
    factors: Factors<T>,
}

/// What the encoder checks and the odometry work out from the configuration and the geometry alone:
/// seven divisions per step before, now made once when the estimator is built. Each is the
/// leading part of the expression it comes from, evaluated in the same order, so the per-step
/// values are the same bits.
#[derive(Clone, Copy, Debug)]
struct Factors<T> {
    /// The odometry's factors ([`WheelGeometry::factors`]).
    geometry: GeometryFactors<T>,
    /// `faults.encoder_margin` times [`faults::wheel_speed_bound`]: the leading factors of
    /// [`faults::max_count_increment`].
    margin_speed: T,
    /// `faults.stale_fraction * limits.v_command / radius`, the stale limit's leading factors.
    stale_rate: T,
}

impl<T: RealField + Copy> Factors<T> {
    fn new<const NA: usize>(g: &WheelGeometry<T>, cfg: &Config<T, NA>) -> Self {
        let f = &cfg.faults;
        Self {
            geometry: g.factors(),
            margin_speed: f.encoder_margin
                * faults::wheel_speed_bound(
                    cfg.motor.max_wheel_speed(),
                    cfg.limits.v_command,
                    cfg.limits.omega_command,
                    g.radius,
                    g.half_axle,
                ),
            stale_rate: f.stale_fraction * cfg.limits.v_command / g.radius,
        }
    }

    /// [`faults::max_count_increment`] over dt, from the leading product worked out once.
    fn max_count_increment<const NA: usize>(&self, dt: T, cfg: &Config<T, NA>) -> T {
        faults::max_count_increment_at(self.margin_speed, dt, cfg.estimator.counts_per_turn)
    }
}

/// First-order low-pass x += alpha (raw - x), alpha = dt / (tau + dt).
pub(super) fn low_pass<T: RealField + Copy>(x: &mut T, raw: T, dt: T, tau: T) {
    *x += dt / (tau + dt) * (raw - *x);
}

impl<T: RealField + Copy, const NA: usize> Estimator<T, NA> {
    /// An estimator at the configured initial pose, at rest, with no sample seen yet. `geometry`
    /// counts `cfg.estimator.counts_per_turn` per turn.
    pub(super) fn new(geometry: WheelGeometry<T>, cfg: &Config<T, NA>) -> Self {
        Self {
            factors: Factors::new(&geometry, cfg),
            odometry: Odometry::new(geometry, cfg.estimator.initial_pose),
            last: None,
            velocity: [T::zero(); 2],
            wheel_speed: [T::zero(); 2],
            arm_rate: [T::zero(); NA],
            trusted_rates: None,
            accepted: [0; 2],
            accepted_limit: [T::zero(); 2],
            frozen: [false; 2],
            arm_raw: [T::zero(); NA],
            arm_previous: None,
            arm_time: None,
            arm_restart: false,
        }
    }

    /// Checks a sample and updates the estimate; Ok(dt) when the law may run.
    ///
    /// A non-finite time drops the sample whole (the next sample is compared with the last accepted
    /// one). A bad arm sample (non-finite, outside its limits and not trusted by [`faults::check_arm_trusting`], or stuck: a reading repeated to the bit
    /// while the joint's rate exceeds `faults.arm_stale_speed`) keeps the last accepted arm positions
    /// and rates while the wheels' counters are still integrated; the next good reading is then compared
    /// with the last accepted one over the whole gap (its rate check, and the filtered rates restarted
    /// from the average over the gap), and a step the rate check finds implausible does not enter the
    /// filtered rates. A stalled or early clock also keeps the last sample, so the next period covers the
    /// whole interval. A clock going backwards integrates the counters over a nominal period and re-seeds the
    /// estimator (a bad arm sample then leaves the last accepted arm reading without a stamp in the new
    /// clock: the next good one is accepted without a rate, and the one after it restarts the rates). Otherwise the
    /// sample is accepted and its encoder increments are checked per wheel ([`Self::wheel_increments`]):
    /// an implausible one (a jump, or a frozen counter) is replaced by its prediction from the other
    /// wheel, so the pose keeps integrating through the fault, and the sample is a fault.
    pub(super) fn ingest(
        &mut self,
        s: &Sensors<T, NA>,
        cfg: &Config<T, NA>,
    ) -> Result<T, FaultCode> {
        let f = cfg.faults;
        if !s.time.is_finite() {
            return Err(FaultCode::NonFiniteTime);
        }
        // A bad arm sample does not stop the odometry: the wheels' counters are still integrated, the
        // arm keeps its last accepted positions, and the arm's code is the sample's.
        let arm = faults::check_arm_trusting(
            &s.arm_positions,
            self.arm_previous.as_ref().map(|p| &p.1),
            self.arm_previous.map_or(T::zero(), |p| s.time - p.0),
            &cfg.limits,
            &f,
        );
        self.arm_previous = s
            .arm_positions
            .iter()
            .all(|q| q.is_finite())
            .then_some((s.time, s.arm_positions));
        let Some(last) = self.last else {
            if arm.is_fault() {
                return Err(arm);
            }
            self.last = Some(LastSample {
                time: s.time,
                counts: s.wheel_counts,
                arm: s.arm_positions,
            });
            self.arm_time = Some(s.time);
            return Err(FaultCode::Starting);
        };
        let sample = LastSample {
            time: s.time,
            counts: s.wheel_counts,
            arm: if arm.is_fault() {
                last.arm
            } else {
                s.arm_positions
            },
        };
        let first = |code: FaultCode| if arm.is_fault() { arm } else { code };
        let dt = s.time - last.time;
        // The arm's period: longer than dt when bad arm samples came between (then equal to the bit
        // otherwise, since both differences start from the same stamp); None when the last accepted
        // reading has no stamp in the current clock.
        let arm_dt = self.arm_time.map(|t| s.time - t);
        let clock = faults::check_clock(dt, cfg.period, &f);
        let raw = [
            count_increment(last.counts[0], s.wheel_counts[0]),
            count_increment(last.counts[1], s.wheel_counts[1]),
        ];
        match clock {
            FaultCode::ClockStalled | FaultCode::ClockEarly => return Err(first(clock)),
            FaultCode::ClockBackwards => {
                // The counters are right even when the stamp is not: integrate them over a nominal
                // period, then re-seed from this sample.
                let (dn, _) = self.wheel_increments(raw, cfg.period, cfg);
                self.odometry.update_with(dn, &self.factors.geometry);
                self.last = Some(sample);
                // A good arm reading is re-seeded with this stamp. A bad one leaves the last accepted
                // reading, whose stamp in the old clock no stamp of the new one can be compared
                // with: paired with this stamp, the next good reading's rates would span the wrong
                // interval (after a clock that ran 0.9 s ahead for 0.3 s during a 0.4 s arm fault,
                // 0.17 s instead of 0.4 s, and arm7's joints 2.3 times too fast).
                self.arm_time = (!arm.is_fault()).then_some(s.time);
                return Err(first(clock));
            }
            _ => {}
        }
        self.last = Some(sample);
        let (dn, enc) = self.wheel_increments(raw, dt, cfg);
        let [ds, dth] = self.odometry.update_with(dn, &self.factors.geometry);
        // After a long gap the filtered rates are stale: restart them from the average over the gap.
        let tau = if clock == FaultCode::ClockJump {
            T::zero()
        } else {
            cfg.estimator.velocity_filter
        };
        low_pass(&mut self.velocity[0], ds / dt, dt, tau);
        low_pass(&mut self.velocity[1], dth / dt, dt, tau);
        let k = self.factors.geometry.rad_per_count();
        for (w, d) in self.wheel_speed.iter_mut().zip(dn) {
            low_pass(
                w,
                k * nalgebra::convert::<f64, T>(f64::from(d)) / dt,
                dt,
                tau,
            );
        }
        if arm.is_fault() {
            return Err(arm);
        }
        // A joint whose reading repeats to the bit right after a period in which it moved faster than
        // `arm_stale_speed` is a stuck sensor (unfiltered rates: a filtered one lags a joint that stops),
        // unless some joint's reading is on (or beyond) the position limit it was moving towards: a
        // joint that runs into its end stop does stop within a period, and the stop's impact moves
        // every joint through the mass matrix (arm7's wrist went from 0.27 rad/s to rest as joint 1
        // hit its stop at 1.4 rad/s). The residual still sees a stuck sensor on a joint that the
        // effort moves. The sample keeps the last accepted arm and its rates.
        let tolerance = f.arm_resolution;
        // The repeats first: they are rare, so the limits are looked at only then.
        let stuck = last
            .arm
            .iter()
            .zip(s.arm_positions.iter())
            .zip(self.arm_raw.iter())
            .any(|((a, b), w)| a == b && w.abs() > f.arm_stale_speed)
            && !s
                .arm_positions
                .iter()
                .zip(self.arm_raw.iter())
                .zip(cfg.limits.arm_position.iter())
                .any(|((b, w), limits)| faults::on_limit_towards(*b, *limits, *w, tolerance));
        // Without the interval the step cannot be judged: it is accepted, without a rate.
        let arm_rate = arm_dt.map_or(FaultCode::None, |arm_dt| {
            faults::check_arm_rate(
                &last.arm,
                &s.arm_positions,
                arm_dt,
                cfg.limits.arm_speed,
                f.encoder_margin,
            )
        });
        if arm_rate.is_fault() {
            // The rate of an implausible step is unknown: neither the filtered rates nor the
            // stuck-sensor check may use it.
            self.arm_raw = [T::zero(); NA];
        }
        if stuck {
            // The stuck reading is not accepted: the last accepted one and its time stamp stay.
            if let Some(l) = self.last.as_mut() {
                l.arm = last.arm;
            }
        } else {
            // This reading is the last accepted one now (a bad arm sample returned above and keeps
            // the earlier one with its stamp).
            self.arm_time = Some(s.time);
            if let (Some(arm_dt), false) = (arm_dt, arm_rate.is_fault()) {
                // After a gap in the arm readings the filtered rates are stale: restart them from
                // the average over the gap (or, after a reading without a stamp, from this one).
                let arm_tau = if arm_dt > dt || self.arm_restart {
                    T::zero()
                } else {
                    tau
                };
                self.arm_restart = false;
                for (((w, raw), a), b) in self
                    .arm_rate
                    .iter_mut()
                    .zip(self.arm_raw.iter_mut())
                    .zip(last.arm.iter())
                    .zip(s.arm_positions.iter())
                {
                    *raw = (*b - *a) / arm_dt;
                    low_pass(w, *raw, arm_dt, arm_tau);
                }
                if arm_dt > dt || clock.is_fault() {
                    // An average over a gap says nothing of the joint's rate just before the next
                    // reading: the stuck-sensor check must not take a joint that is at rest now for
                    // a stopped one. The gap may be the clock's too (an overrun or a jump: the
                    // controller did not run): after a 0.39 s overrun arm7's wrist, come to rest
                    // meanwhile, read as moving at its average of 0.25 rad/s over the gap.
                    self.arm_raw = [T::zero(); NA];
                }
            } else if arm_dt.is_none() {
                // A reading without a stamp before it: no rate over an unknown interval; the filtered
                // rates keep their values until the next reading restarts them.
                self.arm_raw = [T::zero(); NA];
                self.arm_restart = true;
            }
        }
        if enc.is_fault() {
            return Err(enc);
        }
        if clock.is_fault() {
            return Err(clock);
        }
        if stuck {
            return Err(FaultCode::ArmStale);
        }
        if arm_rate.is_fault() {
            return Err(arm_rate);
        }
        Ok(dt)
    }

    /// The increments to integrate and the encoder fault code of a sample with raw increments `raw`
    /// over dt.
    ///
    /// Wheel i's increment is implausible when |dn_i| exceeds [`faults::max_count_increment`] at the
    /// speed of [`faults::wheel_speed_bound`] (`EncoderJump`), or when dn_i = 0 while both its own last
    /// accepted increment (over the period it came from) and the other wheel's increment scaled by the
    /// ratio of the trusted wheel rates (over this one) give a rim speed above
    /// `faults.stale_fraction * limits.v_command` (`EncoderStale`: a counter
    /// cannot stop within one period from such a speed). An implausible increment is replaced by that
    /// prediction, dn_i = dn_j w_i / w_j (the robot keeps its curvature, as it does under a held
    /// command) held to the jump bound, or, when both are implausible, by the trusted rates times dt.
    /// The trusted rates are
    /// updated from samples whose increments are both plausible and at least 3 counts; a wheel's last
    /// accepted increment from each of its own plausible increments, whatever the other wheel's.
    ///
    /// The first nonzero increment of a counter found frozen is not one period's motion either, even
    /// within the jump bound: a counter that resumes delivers the motion of the whole freeze at once,
    /// which the predictions have already integrated, and one that moves while it should be frozen (a
    /// glitch on a frozen counter) delivers an offset. It is replaced by the prediction as well, without
    /// a fault code of its own, and it updates neither the trusted rates nor the wheel's last accepted
    /// increment.
    fn wheel_increments(
        &mut self,
        raw: [i32; 2],
        dt: T,
        cfg: &Config<T, NA>,
    ) -> ([i32; 2], FaultCode) {
        let max = self.factors.max_count_increment(dt, cfg);
        let k = self.factors.geometry.rad_per_count();
        let real = |d: i32| nalgebra::convert::<f64, T>(f64::from(d));
        let jump = raw.map(|d| faults::check_encoders([d, 0], max).is_fault());
        // The other wheel's increment times the trusted ratio w_i / w_j, in counts, held to what the
        // wheel can turn in dt (the jump bound), as a measured increment is: the ratio is exact while
        // the robot keeps its turning radius, not after it changed. arm7, pivoting on its right wheel
        // (0.13 and 20 rad/s) when the left counter froze, was predicted at 975 rad/s once the right
        // wheel sped up to 6 rad/s: the odometry turned by 36 rad in 0.33 s, and the filtered wheel
        // speed of 950 rad/s put Coriolis terms of 66 000 rad/s^2 into the stuck-sensor residual.
        let predict = |i: usize| -> Option<T> {
            let j = 1 - i;
            let w = self.trusted_rates?;
            let (wi, wj) = (*w.get(i)?, *w.get(j)?);
            let dj = *raw.get(j)?;
            (!jump.get(j).copied().unwrap_or(true) && wj != T::zero())
                .then(|| (real(dj) * wi / wj).max(-max).min(max))
        };
        let limit = self.factors.stale_rate * dt / k;
        let accepted = self.accepted;
        let accepted_limit = self.accepted_limit;
        let frozen = self.frozen;
        // A counter already found frozen stays stale while the other wheel turns at all.
        let stale: [bool; 2] = core::array::from_fn(|i| {
            raw.get(i) == Some(&0)
                && if frozen.get(i).copied().unwrap_or(false) {
                    raw.get(1 - i).is_some_and(|d| *d != 0)
                        && !jump.get(1 - i).copied().unwrap_or(true)
                } else {
                    predict(i).is_some_and(|p| p.abs() > limit)
                        && accepted
                            .get(i)
                            .zip(accepted_limit.get(i))
                            .is_some_and(|(a, l)| real(*a).abs() > *l)
                }
        });
        let resumed: [bool; 2] = core::array::from_fn(|i| {
            frozen.get(i).copied().unwrap_or(false)
                && raw.get(i).is_some_and(|d| *d != 0)
                && !jump.get(i).copied().unwrap_or(true)
        });
        for (f, (s, d)) in self.frozen.iter_mut().zip(stale.iter().zip(raw.iter())) {
            *f = *s || (*f && *d == 0);
        }
        let [jump_r, jump_l] = jump;
        let [stale_r, stale_l] = stale;
        let [resumed_r, resumed_l] = resumed;
        let bad = [
            jump_r || stale_r || resumed_r,
            jump_l || stale_l || resumed_l,
        ];
        // A plausible increment is the wheel's last accepted one even when the other wheel's is not:
        // a wheel that braked while the other's counter was frozen must not be judged by its speed
        // from before the fault once the frozen counter moves again.
        for (((a, l), d), (b, f)) in self
            .accepted
            .iter_mut()
            .zip(self.accepted_limit.iter_mut())
            .zip(raw)
            .zip(bad.iter().zip(self.frozen))
        {
            if !(*b || f) {
                *a = d;
                *l = limit;
            }
        }
        let code = if jump.iter().any(|b| *b) {
            FaultCode::EncoderJump
        } else if stale.iter().any(|b| *b) {
            FaultCode::EncoderStale
        } else if resumed.iter().any(|b| *b) {
            FaultCode::None
        } else {
            if raw.iter().all(|d| d.abs() >= 3) {
                self.trusted_rates = Some(raw.map(|d| k * real(d) / dt));
            }
            return (raw, FaultCode::None);
        };
        let round = |x: T| -> i32 {
            let v: f64 = nalgebra::try_convert(x.round()).unwrap_or(0.0);
            v.clamp(f64::from(i32::MIN), f64::from(i32::MAX)) as i32
        };
        let constant = |i: usize| {
            self.trusted_rates
                .and_then(|w| w.get(i).copied())
                .map_or(0, |w| round(w * dt / k))
        };
        let pick = |i: usize, own: bool, other: bool, raw_i: i32| match (own, other) {
            (false, _) => raw_i,
            (true, false) => predict(i).map_or_else(|| constant(i), round),
            (true, true) => constant(i),
        };
        let [raw_r, raw_l] = raw;
        let [bad_r, bad_l] = bad;
        let dn = [pick(0, bad_r, bad_l, raw_r), pick(1, bad_l, bad_r, raw_l)];
        (dn, code)
    }
}

#[cfg(test)]
mod tests {
    use super::Factors;
    use crate::config::Config;
    use crate::faults;
    use crate::odometry::WheelGeometry;

    /// The paper robot's wheels, counted as `cfg` says.
    fn paper_geometry(cfg: &Config<f64, 2>) -> WheelGeometry<f64> {
        WheelGeometry {
            radius: 0.0825,
            half_axle: 0.1685,
            signs: [1.0, -1.0],
            counts_per_turn: cfg.estimator.counts_per_turn,
        }
    }

    /// The factors worked out once give the bits of the checks' own expressions, over periods
    /// from far below to far above the nominal one.
    #[test]
    fn factors_give_the_expressions_bits() {
        let cfg = Config::<f64, 2>::paper();
        let g = paper_geometry(&cfg);
        let f = Factors::new(&g, &cfg);
        let fc = &cfg.faults;
        for i in 0..200 {
            let dt = cfg.period * (0.01 + 0.37 * f64::from(i));
            let want = faults::max_count_increment(
                faults::wheel_speed_bound(
                    cfg.motor.max_wheel_speed(),
                    cfg.limits.v_command,
                    cfg.limits.omega_command,
                    g.radius,
                    g.half_axle,
                ),
                dt,
                cfg.estimator.counts_per_turn,
                fc.encoder_margin,
            );
            assert_eq!(f.max_count_increment(dt, &cfg).to_bits(), want.to_bits());
            let k = <f64 as nalgebra::RealField>::two_pi() / cfg.estimator.counts_per_turn;
            let limit = fc.stale_fraction * cfg.limits.v_command / g.radius * dt / k;
            assert_eq!(
                (f.stale_rate * dt / f.geometry.rad_per_count()).to_bits(),
                limit.to_bits()
            );
        }
    }

    /// A clock that runs ahead for a while and then comes back (re-seeding the estimator) while the
    /// arm samples are bad: the first good reading after it has no stamp to span, and the one after
    /// it restarts the rates from its own period. Paired with the re-seed's stamp, the last accepted
    /// reading's gap had read as 0.30 s instead of 0.41 s, and the rates restarted 1.37 times the
    /// joints' (still 0.58 for 0.5 rad/s two periods later).
    #[test]
    fn arm_rates_after_a_clock_reseed_during_an_arm_fault_span_a_known_interval() {
        use super::Estimator;
        use crate::faults::FaultCode;
        use crate::hardware::Sensors;
        let cfg = Config::<f64, 2>::paper();
        let g = paper_geometry(&cfg);
        let mut est = Estimator::new(g, &cfg);
        let rate = [0.5, -0.3];
        // 100 Hz; the clock reads 0.9 s ahead from period 50 to 69, the arm reads NaN from 60 to 99,
        // and the clock is back from period 70 on (a backwards step while the arm is bad).
        let sample = |k: u32| {
            let t = 0.01 * f64::from(k);
            let ahead = if (50..70).contains(&k) { 0.9 } else { 0.0 };
            let arm = if (60..100).contains(&k) {
                [f64::NAN; 2]
            } else {
                [0.1 + rate[0] * t, -0.2 + rate[1] * t]
            };
            Sensors {
                time: t + ahead,
                wheel_counts: [0, 0],
                arm_positions: arm,
            }
        };
        let mut codes = Vec::new();
        for k in 0..103 {
            codes.push(est.ingest(&sample(k), &cfg).err());
        }
        assert_eq!(codes[70], Some(FaultCode::NonFiniteArm), "{codes:?}");
        // The first good arm reading (period 100) is accepted without a rate; the next one restarts
        // the filtered rates from a whole period of motion, so they are the joints' to rounding.
        assert_eq!(codes[100], None, "{codes:?}");
        for (w, want) in est.arm_rate.iter().zip(rate) {
            assert!((w - want).abs() < 1e-9, "arm rate {w} for {want}");
        }
    }

    /// A counter that freezes while the robot pivots on the other wheel (3 counts a period on the
    /// right, half the jump bound on the left), after which the right wheel speeds up a hundredfold:
    /// the ratio of the trusted rates predicts the frozen left wheel at 50 times what it can turn.
    /// The prediction is held to the jump bound, so the filtered wheel speed stays within the bound's
    /// speed (without the hold: 17 times it in the first period of the speed-up).
    #[test]
    fn a_frozen_counter_is_predicted_no_faster_than_its_wheel_can_turn() {
        use super::Estimator;
        use crate::faults::FaultCode;
        use crate::hardware::Sensors;
        let cfg = Config::<f64, 2>::paper();
        let g = paper_geometry(&cfg);
        let mut est = Estimator::new(g, &cfg);
        let dt = cfg.period;
        let max = est.factors.max_count_increment(dt, &cfg);
        let fast = (max / 2.0).floor() as i32;
        assert!(fast > 300 && 300.0 < max, "jump bound {max} counts");
        let bound = est.factors.geometry.rad_per_count() * max / dt;
        let (mut right, mut left) = (0i32, 0i32);
        let mut codes = Vec::new();
        for k in 0..100u32 {
            let frozen = k >= 50;
            right += if k >= 60 { 300 } else { 3 };
            if !frozen {
                left += fast;
            }
            let s = Sensors {
                time: dt * f64::from(k),
                wheel_counts: [right, left],
                arm_positions: [0.1, -0.2],
            };
            codes.push(est.ingest(&s, &cfg).err());
            if frozen {
                assert!(
                    est.wheel_speed[1].abs() <= bound * (1.0 + 1e-12),
                    "period {k}: left wheel at {} rad/s, bound {bound}",
                    est.wheel_speed[1]
                );
            }
        }
        assert!(
            codes[60..].contains(&Some(FaultCode::EncoderStale)),
            "the freeze was not seen: {codes:?}"
        );
    }
}

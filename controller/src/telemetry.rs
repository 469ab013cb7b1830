//! Telemetry of one controller step and the step output (commands, telemetry, fault code).

use crate::faults::FaultCode;
use crate::hardware::Commands;
use nalgebra::RealField;

/// The partial sums of [`Telemetry::sanitize`]'s finiteness test.
const PROBES: usize = 4;

/// Everything the controller computed in one step; values not computed (during a fault) are zero.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Telemetry<T, const NA: usize> {
    /// Sensor time stamp, s.
    pub time: T,
    /// Reference time (advances only while the law runs), s.
    pub reference_time: T,
    /// Reference pose (x_r, y_r, theta_r) of the axle midpoint.
    pub reference_pose: [T; 3],
    /// Estimated pose (x, y, theta) of the axle midpoint (odometry).
    pub pose: [T; 3],
    /// Estimated velocity (v, omega).
    pub velocity: [T; 2],
    /// Body-frame tracking error (e1, e2, e3).
    pub e: [T; 3],
    /// Commanded velocity (v_c, omega_c) after its limits.
    pub v_c: [T; 2],
    /// Its analytic derivative.
    pub v_c_dot: [T; 2],
    /// Velocity error e_c = v_c - (v, omega).
    pub e_c: [T; 2],
    /// Desired arm positions q_rd at `reference_time`.
    pub arm_reference: [T; NA],
    /// Arm error e_r = q_rd - q_r.
    pub e_r: [T; NA],
    /// Arm filtered error r = edot_r + Lambda e_r.
    pub r: [T; NA],
    /// Vehicle network output W1^T sigma (reduced torque).
    pub nn_vehicle: [T; 2],
    /// Arm network output W2^T sigma.
    pub nn_arm: [T; NA],
    /// Model feedforward of the computed-torque modes (zero otherwise), vehicle part.
    pub feedforward_vehicle: [T; 2],
    /// Model feedforward, arm part.
    pub feedforward_arm: [T; NA],
    /// Reduced vehicle torque taubar_v (before saturation).
    pub taubar_v: [T; 2],
    /// Wheel torques (right, left) after saturation, N m.
    pub wheel_torque: [T; 2],
    /// Estimated wheel joint rates (right, left), rad/s.
    pub wheel_speed: [T; 2],
    /// ||W1||_F and ||W2||_F.
    pub weight_norms: [T; 2],
    /// ||E||, E = (e_c, r).
    pub e_norm: T,
    /// Lyapunov function V4 = V1 + 1/2 (S E)^T M (S E), eq. (46) (zero when the monitor is off).
    pub v4: T,
    /// Ultimate bound of ||E||, eq. (73).
    pub e_bound: T,
    /// Whether a torque or duty limit was active.
    pub saturated: bool,
    /// Whether the networks learned this step.
    pub learning: bool,
}

impl<T: RealField + Copy, const NA: usize> Telemetry<T, NA> {
    /// All zero.
    pub fn zero() -> Self {
        let z = T::zero();
        Self {
            time: z,
            reference_time: z,
            reference_pose: [z; 3],
            pose: [z; 3],
            velocity: [z; 2],
            e: [z; 3],
            v_c: [z; 2],
            v_c_dot: [z; 2],
            e_c: [z; 2],
            arm_reference: [z; NA],
            e_r: [z; NA],
            r: [z; NA],
            nn_vehicle: [z; 2],
            nn_arm: [z; NA],
            feedforward_vehicle: [z; 2],
            feedforward_arm: [z; NA],
            taubar_v: [z; 2],
            wheel_torque: [z; 2],
            wheel_speed: [z; 2],
            weight_norms: [z; 2],
            e_norm: z,
            v4: z,
            e_bound: z,
            saturated: false,
            learning: false,
        }
    }

    /// All zero but the sensor time stamp `time`.
    pub fn at(time: T) -> Self {
        Self {
            time,
            ..Self::zero()
        }
    }

    /// Replaces any non-finite value by zero, so that logs and plots never see NaN.
    ///
    /// The sum of all values is finite only when every value is (a NaN stays NaN, an infinity stays
    /// infinite or meets the opposite one in a NaN), so one pass of adds tells that nothing needs
    /// fixing; only otherwise (or when finite values overflow the sum, which is harmless) does the
    /// second pass test and replace values one by one.
    ///
    /// The values go round-robin into four partial sums, each finite only when all its values
    /// are, and the partial sums are added at the end: one chain of about 45 dependent adds was
    /// bound by the add latency, the partial chains overlap.
    pub fn sanitize(&mut self) {
        let mut probes = [T::zero(); PROBES];
        let mut k = 0;
        self.visit_values(|x| {
            // The index is a compile-time constant once the visit is unrolled.
            if let Some(p) = probes.get_mut(k % PROBES) {
                *p += *x;
            }
            k += 1;
        });
        let probe = probes.iter().fold(T::zero(), |s, p| s + *p);
        if !probe.is_finite() {
            self.zero_non_finite();
        }
    }

    /// The second pass of [`Self::sanitize`], out of line: inlined, the values the first pass loaded
    /// were kept for it, spilled to the stack on every call (sanitize took 128 instructions a step,
    /// 52 with the pass out of line), though it runs only when a value is not finite.
    #[cold]
    #[inline(never)]
    fn zero_non_finite(&mut self) {
        let zero = T::zero();
        self.visit_values(|x| {
            if !x.is_finite() {
                *x = zero;
            }
        });
    }

    /// Calls `f` on every scalar, field by field (fixed-size loops the compiler unrolls).
    fn visit_values(&mut self, mut f: impl FnMut(&mut T)) {
        let t = self;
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
}

/// Result of one step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepOutput<T, const NA: usize> {
    /// Commands to write: always finite and within the configured limits.
    pub commands: Commands<T, NA>,
    /// Telemetry.
    pub telemetry: Telemetry<T, NA>,
    /// Fault code; anything but `None` means `commands` is the safe command.
    pub fault: FaultCode,
}

impl<T: RealField + Copy, const NA: usize> StepOutput<T, NA> {
    /// All zero, fault code `None`: the storage a caller of `Controller::step_into` starts from.
    pub fn zero() -> Self {
        Self {
            commands: Commands {
                wheel_duty: [T::zero(); 2],
                arm_effort: [T::zero(); NA],
            },
            telemetry: Telemetry::zero(),
            fault: FaultCode::None,
        }
    }
}

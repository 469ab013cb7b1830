//! A small independent plant for closed-loop tests: reduced dynamics Mbar nudot + Cbar nu + Gbar = Bbar
//! (tau - f), qdot = S nu, integrated with RK4, DC motors driven by duty, quantised wrapping encoders and
//! the paper's friction f = a0 sgn(w) + a1 exp(-a2 |w|) sgn(w) on wheel joints and arm joints.

use controller::{Commands, Hardware, MotorModel, Sensors};
use model::Dynamics;
use nalgebra::{SVector, Vector4};

/// Plant state and settings for a 2-link-arm robot (NQ = 5, NV = NU = 4).
#[derive(Clone, Debug)]
pub struct Plant<D> {
    pub model: D,
    pub q: SVector<f64, 5>,
    pub nu: SVector<f64, 4>,
    /// Wheel joint angles.
    pub phi: [f64; 2],
    pub time: f64,
    pub motor: MotorModel<f64>,
    pub counts_per_turn: f64,
    /// Added to the encoder counters (to exercise wrap-around).
    pub count_offset: i64,
    pub friction: bool,
    /// Control period and integration substeps.
    pub period: f64,
    pub substeps: usize,
    pub last: Commands<f64, 2>,
}

/// The paper's friction law.
pub fn friction(w: f64) -> f64 {
    if w == 0.0 {
        0.0
    } else {
        (0.2 + 0.02 * (-0.01 * w.abs()).exp()) * w.signum()
    }
}

impl<D: Dynamics<f64, 5, 4, 4, 1>> Plant<D> {
    pub fn new(model: D, q0: SVector<f64, 5>, counts_per_turn: f64) -> Self {
        Self {
            model,
            q: q0,
            nu: SVector::zeros(),
            phi: [0.0; 2],
            time: 0.0,
            motor: MotorModel::paper(),
            counts_per_turn,
            count_offset: 0,
            friction: false,
            period: 0.01,
            substeps: 2,
            last: Commands {
                wheel_duty: [0.0; 2],
                arm_effort: [0.0; 2],
            },
        }
    }

    /// Wheel joint rates phidot = s (v +- l omega) / r.
    pub fn wheel_rates(&self, nu: &SVector<f64, 4>) -> [f64; 2] {
        let (r, l, s) = (
            self.model.wheel_radius(),
            self.model.axle_half_length(),
            self.model.wheel_signs(),
        );
        [
            s[0] * (nu[0] + l * nu[1]) / r,
            s[1] * (nu[0] - l * nu[1]) / r,
        ]
    }

    /// Axle-midpoint pose of the base configuration q.
    pub fn midpoint(&self) -> [f64; 3] {
        let [ax, ay] = self.model.axle_offset();
        let (s, c) = self.q[2].sin_cos();
        [
            self.q[0] + c * ax - s * ay,
            self.q[1] + s * ax + c * ay,
            self.q[2],
        ]
    }

    fn deriv(
        &self,
        q: &SVector<f64, 5>,
        nu: &SVector<f64, 4>,
        cmd: &Commands<f64, 2>,
    ) -> (SVector<f64, 5>, SVector<f64, 4>) {
        let w = self.wheel_rates(nu);
        let mut tau = Vector4::new(
            self.motor.torque_for_duty(cmd.wheel_duty[0], w[0]),
            self.motor.torque_for_duty(cmd.wheel_duty[1], w[1]),
            cmd.arm_effort[0],
            cmd.arm_effort[1],
        );
        if self.friction {
            tau -= Vector4::new(
                friction(w[0]),
                friction(w[1]),
                friction(nu[2]),
                friction(nu[3]),
            );
        }
        let mbar = self.model.reduced_mass_matrix(q);
        let rhs = self.model.reduced_input_matrix(q) * tau
            - self.model.reduced_coriolis_matrix(q, nu) * nu
            - self.model.reduced_gravity_vector(q);
        let nudot = mbar
            .lu()
            .solve(&rhs)
            .expect("plant mass matrix is invertible");
        (self.model.null_space(q) * nu, nudot)
    }

    /// Advances one control period with the commands held (RK4 substeps).
    pub fn advance(&mut self, cmd: &Commands<f64, 2>) {
        let h = self.period / self.substeps as f64;
        for _ in 0..self.substeps {
            let (q, nu) = (self.q, self.nu);
            let (k1q, k1n) = self.deriv(&q, &nu, cmd);
            let (k2q, k2n) = self.deriv(&(q + k1q * (h / 2.0)), &(nu + k1n * (h / 2.0)), cmd);
            let (k3q, k3n) = self.deriv(&(q + k2q * (h / 2.0)), &(nu + k2n * (h / 2.0)), cmd);
            let (k4q, k4n) = self.deriv(&(q + k3q * h), &(nu + k3n * h), cmd);
            let w1 = self.wheel_rates(&nu);
            let w4 = self.wheel_rates(&(nu + k4n * h));
            let wm = self.wheel_rates(&(nu + (k2n + k3n) * (h / 4.0)));
            for i in 0..2 {
                self.phi[i] += h / 6.0 * (w1[i] + 4.0 * wm[i] + w4[i]);
            }
            self.q = q + (k1q + k2q * 2.0 + k3q * 2.0 + k4q) * (h / 6.0);
            self.nu = nu + (k1n + k2n * 2.0 + k3n * 2.0 + k4n) * (h / 6.0);
        }
        self.time += self.period;
    }

    fn counts(&self, phi: f64) -> i32 {
        ((phi * self.counts_per_turn / std::f64::consts::TAU).floor() as i64 + self.count_offset)
            as i32
    }
}

impl<D: Dynamics<f64, 5, 4, 4, 1>> Hardware<f64, 2> for Plant<D> {
    fn read(&mut self) -> Sensors<f64, 2> {
        Sensors {
            time: self.time,
            wheel_counts: [self.counts(self.phi[0]), self.counts(self.phi[1])],
            arm_positions: [self.q[3], self.q[4]],
        }
    }
    fn write(&mut self, commands: &Commands<f64, 2>) {
        self.last = *commands;
        self.advance(commands);
    }
}

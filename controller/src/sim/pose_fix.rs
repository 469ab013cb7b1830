//! The simulated absolute pose sensor (`sensors.pose_fix` of a scenario): a localisation system, motion
//! capture or beacon that measures the axle midpoint's true pose at a low rate, with Gaussian noise, a
//! fixed latency and, optionally, wild outliers. Absent from a scenario means no such sensor (the
//! paper's scenarios have none).
//!
//! A fix is measured at the control steps nearest to every 1 / `rate` s, stamped with the sample time
//! of that step, and delivered `latency` s later: after the controller's step of the first control period
//! at or after that instant. Nothing is measured or delivered in a period the controller misses (an
//! overrun): its next run measures the fix that fell due and receives those whose time has come. The
//! controller fuses them through [`crate::Controller::pose_fix`].

use super::disturbance::standard_normal;
use super::error::Error;
use crate::pose_fix::PoseFix;
use rand_chacha::ChaCha8Rng;
use rand_core::{Rng, SeedableRng};
use serde::Deserialize;
use std::collections::VecDeque;
use std::path::Path;

/// `sensors.pose_fix` as written in a scenario file.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PoseFixSpec {
    /// Fixes per second, Hz.
    pub rate: f64,
    /// Standard deviation of each position coordinate, m.
    #[serde(default)]
    pub noise: f64,
    /// Standard deviation of the heading, rad.
    #[serde(default)]
    pub heading_noise: f64,
    /// Time from the measurement to its delivery, s.
    #[serde(default)]
    pub latency: f64,
    /// Fraction of the fixes that are outliers, in [0, 1).
    #[serde(default)]
    pub outliers: f64,
    /// Position error of an outlier, m (in a random direction; its heading is off by 1 rad).
    #[serde(default = "outlier_size")]
    pub outlier_size: f64,
}

fn outlier_size() -> f64 {
    1.0
}

impl PoseFixSpec {
    /// Checks the values; errors name the scenario file and the key.
    pub fn validate(&self, path: &Path) -> Result<(), Error> {
        let bad = |key: &str, problem: String| Error::Scenario {
            path: path.to_path_buf(),
            element: format!("sensors.pose_fix.{key}"),
            problem,
        };
        if !(self.rate.is_finite() && self.rate > 0.0) {
            return Err(bad(
                "rate",
                format!("must be finite and positive, got {}", self.rate),
            ));
        }
        for (key, v) in [
            ("noise", self.noise),
            ("heading_noise", self.heading_noise),
            ("latency", self.latency),
            ("outlier_size", self.outlier_size),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(bad(
                    key,
                    format!("must be finite and non-negative, got {v}"),
                ));
            }
        }
        if !(self.outliers.is_finite() && (0.0..1.0).contains(&self.outliers)) {
            return Err(bad(
                "outliers",
                format!("must be in [0, 1), got {}", self.outliers),
            ));
        }
        Ok(())
    }
}

/// The sensor: its schedule, noise generator and the fixes on their way.
#[derive(Clone, Debug)]
pub struct PoseFixSensor {
    spec: PoseFixSpec,
    rng: ChaCha8Rng,
    /// Number of fixes measured so far (the next one is due at n / rate).
    measured: u64,
    /// (delivery time, fix), oldest first.
    pending: VecDeque<(f64, PoseFix<f64>)>,
}

impl PoseFixSensor {
    /// A sensor with its noise seeded from `seed`.
    pub fn new(spec: &PoseFixSpec, seed: u64) -> Self {
        Self {
            spec: spec.clone(),
            rng: ChaCha8Rng::seed_from_u64(seed),
            measured: 0,
            pending: VecDeque::new(),
        }
    }

    /// At the control step of time `t` (s) with the true pose `pose` of the axle midpoint: measures a
    /// fix when one is due (within half a period `period` of its instant) and returns the fixes whose
    /// delivery time has come, oldest first.
    pub fn poll(&mut self, t: f64, period: f64, pose: [f64; 3]) -> Vec<PoseFix<f64>> {
        let due = self.measured as f64 / self.spec.rate;
        if t + 0.5 * period >= due {
            self.measured += 1;
            let mut z = pose;
            z[0] += self.spec.noise * standard_normal(&mut self.rng);
            z[1] += self.spec.noise * standard_normal(&mut self.rng);
            z[2] += self.spec.heading_noise * standard_normal(&mut self.rng);
            if self.spec.outliers > 0.0 {
                let u = (self.rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
                if u < self.spec.outliers {
                    let a = (self.rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64
                        * core::f64::consts::TAU;
                    z[0] += self.spec.outlier_size * a.cos();
                    z[1] += self.spec.outlier_size * a.sin();
                    z[2] += 1.0;
                }
            }
            self.pending
                .push_back((t + self.spec.latency, PoseFix { time: t, pose: z }));
        }
        let mut out = Vec::new();
        while let Some(&(at, fix)) = self.pending.front() {
            if at > t + 1e-9 {
                break;
            }
            out.push(fix);
            self.pending.pop_front();
        }
        out
    }
}

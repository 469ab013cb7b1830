//! Seeded bounded disturbances taubar_d(t) and seeded Gaussian sensor noise.
//!
//! The disturbance is a smooth sum of sines with seeded frequencies and phases, so it is bounded by
//! construction (|taubar_d_i(t)| <= amplitude_i for all t), reproducible for a seed, and smooth enough
//! not to spoil the fourth-order accuracy of the RK4 plant integrator.

use nalgebra::SVector;
use rand_chacha::ChaCha8Rng;
use rand_core::{Rng, SeedableRng};

/// Number of sine components per disturbance channel.
const COMPONENTS: usize = 4;

/// A bounded disturbance on the reduced dynamics, NV channels.
#[derive(Clone, Debug, PartialEq)]
pub struct Disturbance<const NV: usize> {
    amplitude: [f64; NV],
    /// Angular frequencies, rad/s, per channel and component.
    omega: [[f64; COMPONENTS]; NV],
    /// Phases, rad, per channel and component.
    phase: [[f64; COMPONENTS]; NV],
}

/// A uniform sample in [0, 1) from 53 random bits.
pub fn uniform(rng: &mut ChaCha8Rng) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// A standard normal sample by the Box-Muller transform, z = sqrt(-2 ln u1) cos(2 pi u2).
pub fn standard_normal(rng: &mut ChaCha8Rng) -> f64 {
    // 1 - u lies in (0, 1], so the logarithm is finite.
    let u1 = 1.0 - uniform(rng);
    let u2 = uniform(rng);
    (-2.0 * u1.ln()).sqrt() * (core::f64::consts::TAU * u2).cos()
}

impl<const NV: usize> Disturbance<NV> {
    /// No disturbance.
    pub fn none() -> Self {
        Self {
            amplitude: [0.0; NV],
            omega: [[0.0; COMPONENTS]; NV],
            phase: [[0.0; COMPONENTS]; NV],
        }
    }

    /// A seeded disturbance with per-channel bound `amplitude` (N or N m) and frequencies drawn
    /// uniformly in [f_min, f_max] Hz.
    pub fn seeded(amplitude: [f64; NV], f_min: f64, f_max: f64, seed: u64) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut omega = [[0.0; COMPONENTS]; NV];
        let mut phase = [[0.0; COMPONENTS]; NV];
        for (om, ph) in omega.iter_mut().zip(phase.iter_mut()) {
            for (o, p) in om.iter_mut().zip(ph.iter_mut()) {
                *o = core::f64::consts::TAU * (f_min + (f_max - f_min) * uniform(&mut rng));
                *p = core::f64::consts::TAU * uniform(&mut rng);
            }
        }
        Self {
            amplitude,
            omega,
            phase,
        }
    }

    /// The per-channel bound |taubar_d_i| <= amplitude_i.
    pub fn bound(&self) -> [f64; NV] {
        self.amplitude
    }

    /// taubar_d(t) = amplitude_i / K sum_k sin(omega_ik t + phase_ik), NV, bounded by `amplitude`.
    pub fn at(&self, t: f64) -> SVector<f64, NV> {
        let mut d = SVector::<f64, NV>::zeros();
        // The plant asks at every RK4 stage; most scenarios have no disturbance at all.
        if self.amplitude.iter().all(|a| *a == 0.0) {
            return d;
        }
        for (i, di) in d.iter_mut().enumerate() {
            let a = self.amplitude[i];
            if a == 0.0 {
                continue;
            }
            let s: f64 = self.omega[i]
                .iter()
                .zip(self.phase[i].iter())
                .map(|(o, p)| (o * t + p).sin())
                .sum();
            *di = a * s / COMPONENTS as f64;
        }
        d
    }
}

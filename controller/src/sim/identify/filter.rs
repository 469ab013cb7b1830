//! Zero-phase low-pass filtering and central differences, for the derivatives identification needs.
//!
//! The filter is a 4th-order Butterworth low-pass (two biquad sections from the bilinear transform
//! with the cut-off prewarped) run forwards and then backwards over the signal, as MATLAB's and
//! SciPy's `filtfilt`: the phase shifts cancel, so the filtered signal is not delayed, and the
//! amplitude response is the Butterworth's squared (-6 dB at the cut-off, 8th-order roll-off). Each
//! end is extended by an odd reflection of the signal before filtering, so the start-up transient
//! falls on the extension and the ends keep their level and slope.

/// One biquad section in transposed direct form II: y = b0 x + z1, z1' = b1 x - a1 y + z2,
/// z2' = b2 x - a2 y.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Biquad {
    b: [f64; 3],
    a: [f64; 2],
}

impl Biquad {
    /// The low-pass section of quality factor `q` at the prewarped `k = tan(pi fc / fs)`.
    fn low_pass(k: f64, q: f64) -> Self {
        let norm = 1.0 / (1.0 + k / q + k * k);
        let b0 = k * k * norm;
        Self {
            b: [b0, 2.0 * b0, b0],
            a: [2.0 * (k * k - 1.0) * norm, (1.0 - k / q + k * k) * norm],
        }
    }

    /// Filters `x` in place, starting from the steady state of a constant input x[0] (unit DC gain:
    /// z1 = (1 - b0) x0, z2 = (b2 - a2) x0).
    fn run(&self, x: &mut [f64]) {
        let Some(&x0) = x.first() else {
            return;
        };
        let [b0, b1, b2] = self.b;
        let [a1, a2] = self.a;
        let (mut z1, mut z2) = ((1.0 - b0) * x0, (b2 - a2) * x0);
        for v in x.iter_mut() {
            let xi = *v;
            let y = b0 * xi + z1;
            z1 = b1 * xi - a1 * y + z2;
            z2 = b2 * xi - a2 * y;
            *v = y;
        }
    }
}

/// A zero-phase 4th-order Butterworth low-pass of cut-off `cutoff` Hz at sample rate `rate` Hz.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ZeroPhaseLowPass {
    sections: [Biquad; 2],
    /// Samples of odd reflection added at each end: three time constants of the cut-off.
    pad: usize,
}

impl ZeroPhaseLowPass {
    /// The filter for cut-off `cutoff` and sample rate `rate` (both Hz); None unless
    /// 0 < cutoff < rate / 2.
    pub fn new(cutoff: f64, rate: f64) -> Option<Self> {
        if !(cutoff.is_finite() && rate.is_finite() && cutoff > 0.0 && cutoff < 0.5 * rate) {
            return None;
        }
        let k = (core::f64::consts::PI * cutoff / rate).tan();
        // Butterworth pole pairs of order 4: Q = 1 / (2 sin((2j - 1) pi / 8)), j = 1, 2.
        let q = |j: f64| 1.0 / (2.0 * ((2.0 * j - 1.0) * core::f64::consts::PI / 8.0).sin());
        Some(Self {
            sections: [Biquad::low_pass(k, q(1.0)), Biquad::low_pass(k, q(2.0))],
            pad: (3.0 * rate / cutoff).ceil() as usize,
        })
    }

    /// The filtered copy of `x` (forwards, then backwards, over the reflected extension).
    pub fn apply(&self, x: &[f64]) -> Vec<f64> {
        let n = x.len();
        if n < 2 {
            return x.to_vec();
        }
        let pad = self.pad.min(n - 1);
        let (first, last) = (x[0], x[n - 1]);
        // Odd reflection about each end point: 2 x0 - x[pad..1], then x, then 2 x_last - x[n-2..].
        let mut ext: Vec<f64> = Vec::with_capacity(n + 2 * pad);
        ext.extend((1..=pad).rev().map(|i| 2.0 * first - x[i]));
        ext.extend_from_slice(x);
        ext.extend((1..=pad).map(|i| 2.0 * last - x[n - 1 - i]));
        for s in &self.sections {
            s.run(&mut ext);
        }
        ext.reverse();
        for s in &self.sections {
            s.run(&mut ext);
        }
        ext.reverse();
        ext[pad..pad + n].to_vec()
    }
}

/// Central differences (x[k+1] - x[k-1]) / (2 dt), one-sided at the two ends.
pub fn derivative(x: &[f64], dt: f64) -> Vec<f64> {
    let n = x.len();
    (0..n)
        .map(|k| match (k.checked_sub(1), (k + 1 < n).then_some(k + 1)) {
            (Some(a), Some(b)) => (x[b] - x[a]) / (2.0 * dt),
            (None, Some(b)) => (x[b] - x[k]) / dt,
            (Some(a), None) => (x[k] - x[a]) / dt,
            (None, None) => 0.0,
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn passes_slow_sinusoids_without_delay_and_stops_fast_ones() {
        let rate = 1000.0;
        let f = ZeroPhaseLowPass::new(5.0, rate).expect("filter");
        let t: Vec<f64> = (0..20_000).map(|k| k as f64 / rate).collect();
        let slow: Vec<f64> = t.iter().map(|t| (2.0 * t).sin()).collect();
        let fast: Vec<f64> = t
            .iter()
            .map(|t| (core::f64::consts::TAU * 60.0 * t).sin())
            .collect();
        let ys = f.apply(&slow);
        let yf = f.apply(&fast);
        // 0.32 Hz against a 5 Hz cut-off: |H|^2 = 1 / (1 + (f/fc)^8) = 1 - 3e-10, and no phase.
        // Away from the ends (which `identify` trims; the reflection keeps their level and slope).
        let err = ys[1000..19_000]
            .iter()
            .zip(&slow[1000..19_000])
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(err < 1e-6, "slow sinusoid changed by {err}");
        let edge = ys
            .iter()
            .zip(&slow)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(edge < 2e-3, "the ends moved by {edge}");
        // 60 Hz: the analogue |H|^2 = 1 / (1 + 12^8) is 2.3e-9; what is left away from the ends is
        // the start-up of the padded passes (measured 8e-7): below -100 dB either way.
        let amp = yf[1000..19_000].iter().map(|v| v.abs()).fold(0.0, f64::max);
        assert!(amp < 1e-5, "60 Hz left {amp}");
    }

    #[test]
    fn central_differences_of_a_quadratic_are_exact_inside() {
        let x: Vec<f64> = (0..10).map(|k| (k as f64).powi(2)).collect();
        let d = derivative(&x, 1.0);
        for (k, v) in d.iter().enumerate().skip(1).take(8) {
            assert!((v - 2.0 * k as f64).abs() < 1e-12);
        }
    }
}

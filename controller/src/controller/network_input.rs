//! Network-input assembly: the signals an input vector is built from and their concatenation.

use crate::lit;
use crate::nn::Signal;
use nalgebra::RealField;

/// The signals a network input vector is assembled from.
pub(super) struct SignalValues<T, const NA: usize> {
    pub(super) v_c: [T; 2],
    pub(super) v_c_dot: [T; 2],
    pub(super) e_c: [T; 2],
    pub(super) e_c_dot: [T; 2],
    pub(super) nu: [T; 2],
    pub(super) sgn_wheel: [T; 2],
    pub(super) e_r: [T; NA],
    pub(super) e_r_dot: [T; NA],
    pub(super) r: [T; NA],
    pub(super) qd: [T; NA],
    pub(super) qd_ref: [T; NA],
    pub(super) qdd_ref: [T; NA],
    pub(super) sgn_arm: [T; NA],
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

    /// x = concat(scale_i * signal_i) into `out` (entries beyond the end of `out` are dropped).
    pub(super) fn fill(&self, inputs: &[Option<(Signal, T)>], out: &mut [T]) {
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
pub(super) fn smooth_sign<T: RealField + Copy>(x: T) -> T {
    crate::nn::fast_tanh(x * lit(10.0))
}

#[cfg(test)]
mod tests {
    use super::SignalValues;
    use crate::nn::Signal;

    /// A buffer larger than any input vector of the tests.
    const MAX_INPUTS: usize = 96;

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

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
    /// x = concat(scale_i * signal_i) into `out` (entries beyond the end of `out` are dropped).
    pub(super) fn fill(&self, inputs: &[Option<(Signal, T)>], out: &mut [T]) {
        // The free slots as the tail of `out`, cut off in front of each signal: one shared slot
        // iterator zipped with each signal would lose a slot at the end of every signal (zip polls
        // its left side first), which is the bug the tests below pin. Each signal is copied as the
        // fixed-size array it is (2 or NA entries: unrolled, no per-entry bounds), and the
        // configuration's slots are read with a plain loop; a `skip` over `out` per signal and a
        // flattening iterator over the slots cost about 340 instructions per network per step.
        let mut rest = out;
        for slot in inputs {
            let Some((s, scale)) = *slot else {
                continue;
            };
            rest = match self.get_fixed(s) {
                Fixed::Vehicle(v) => scaled_into(rest, v, scale),
                Fixed::Arm(a) => scaled_into(rest, a, scale),
            };
            if rest.is_empty() {
                break;
            }
        }
    }

    /// A signal's values, with their length in the type.
    fn get_fixed(&self, s: Signal) -> Fixed<'_, T, NA> {
        match s {
            Signal::Vc => Fixed::Vehicle(&self.v_c),
            Signal::VcDot => Fixed::Vehicle(&self.v_c_dot),
            Signal::Ec => Fixed::Vehicle(&self.e_c),
            Signal::EcDot => Fixed::Vehicle(&self.e_c_dot),
            Signal::Nu => Fixed::Vehicle(&self.nu),
            Signal::SgnWheel => Fixed::Vehicle(&self.sgn_wheel),
            Signal::Er => Fixed::Arm(&self.e_r),
            Signal::ErDot => Fixed::Arm(&self.e_r_dot),
            Signal::R => Fixed::Arm(&self.r),
            Signal::QrDot => Fixed::Arm(&self.qd),
            Signal::QrdDot => Fixed::Arm(&self.qd_ref),
            Signal::QrdDDot => Fixed::Arm(&self.qdd_ref),
            Signal::SgnArm => Fixed::Arm(&self.sgn_arm),
        }
    }
}

/// A signal's values as a vehicle pair or an arm vector.
enum Fixed<'a, T, const NA: usize> {
    Vehicle(&'a [T; 2]),
    Arm(&'a [T; NA]),
}

/// Writes scale * v into the front of `out` (as much of it as fits) and returns the rest of `out`.
#[inline(always)]
fn scaled_into<'a, T: RealField + Copy, const N: usize>(
    out: &'a mut [T],
    v: &[T; N],
    scale: T,
) -> &'a mut [T] {
    let Some((head, tail)) = out.split_at_mut_checked(N.min(out.len())) else {
        return &mut [];
    };
    match <&mut [T; N]>::try_from(&mut *head) {
        Ok(whole) => {
            for (d, x) in whole.iter_mut().zip(v) {
                *d = scale * *x;
            }
        }
        Err(_) => {
            for (d, x) in head.iter_mut().zip(v) {
                *d = scale * *x;
            }
        }
    }
    tail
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

//! Network-input assembly: the signals an input vector is built from and their concatenation.

use crate::lit;
use crate::nn::{MAX_SIGNALS, Signal};
use nalgebra::RealField;

/// The number of vehicle signals (two entries each) and of arm signals (NA entries each).
const VEHICLE: usize = 6;
const ARM: usize = 7;

/// The signals a network input vector is assembled from, by kind in the order of [`Signal`]: a
/// signal is then found by indexing (see [`Source`]) instead of by a match over every signal.
pub(super) struct SignalValues<T, const NA: usize> {
    /// v_c, vdot_c, e_c, edot_c, nu, sgn(phidot).
    pub(super) vehicle: [[T; 2]; VEHICLE],
    /// e_r, edot_r, r, qdot_r, qdot_rd, qddot_rd, sgn(qdot_r).
    pub(super) arm: [[T; NA]; ARM],
}

/// Where a signal's values sit in [`SignalValues`]: an index into its vehicle or its arm table.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Source {
    Vehicle(u8),
    Arm(u8),
}

impl Source {
    /// The table entry of signal `s`.
    const fn of(s: Signal) -> Self {
        match s {
            Signal::Vc => Self::Vehicle(0),
            Signal::VcDot => Self::Vehicle(1),
            Signal::Ec => Self::Vehicle(2),
            Signal::EcDot => Self::Vehicle(3),
            Signal::Nu => Self::Vehicle(4),
            Signal::SgnWheel => Self::Vehicle(5),
            Signal::Er => Self::Arm(0),
            Signal::ErDot => Self::Arm(1),
            Signal::R => Self::Arm(2),
            Signal::QrDot => Self::Arm(3),
            Signal::QrdDot => Self::Arm(4),
            Signal::QrdDDot => Self::Arm(5),
            Signal::SgnArm => Self::Arm(6),
        }
    }
}

/// A network's input configuration resolved once, when the controller is built: the signals in
/// use, in order, each with its table entry, its offset in the input vector and its scale.
/// Filling an input vector from the configuration itself tested every slot (unused ones too),
/// matched each signal over all thirteen and cut the rest of the buffer after each: about 180
/// instructions per network per step for the paper's robot, about 75 with the plan.
#[derive(Clone, Copy, Debug)]
pub(super) struct InputPlan<T> {
    /// Each signal's table entry, its offset in the input vector and its scale.
    signals: [(Source, usize, T); MAX_SIGNALS],
    len: usize,
}

impl<T: RealField + Copy> InputPlan<T> {
    /// The plan of a configuration's input slots (`NnConfig::inputs`): its `Some` entries in order.
    pub(super) fn new<const NA: usize>(inputs: &[Option<(Signal, T)>; MAX_SIGNALS]) -> Self {
        let mut signals = [(Source::Vehicle(0), 0, T::zero()); MAX_SIGNALS];
        let mut len = 0;
        let mut at = 0;
        for ((s, scale), slot) in inputs.iter().flatten().zip(signals.iter_mut()) {
            *slot = (Source::of(*s), at, *scale);
            at += s.len(NA);
            len += 1;
        }
        Self { signals, len }
    }
}

impl<T: RealField + Copy, const NA: usize> SignalValues<T, NA> {
    /// x = concat(scale_i * signal_i) over the plan's signals into `out` (entries beyond the end of
    /// `out` are dropped): what [`Self::fill`] gives for the configuration the plan was made from.
    pub(super) fn fill_planned(&self, plan: &InputPlan<T>, out: &mut [T]) {
        // Each signal goes to its offset in x, found when the plan was made, as the fixed-size
        // array it is (2 or NA entries: unrolled); a signal that runs past the end of `out` is cut.
        for &(source, at, scale) in plan.signals.get(..plan.len).unwrap_or(&[]) {
            let Some(dst) = out.get_mut(at..) else {
                break;
            };
            match source {
                Source::Vehicle(i) => {
                    if let Some(v) = self.vehicle.get(usize::from(i)) {
                        scaled_into(dst, v, scale);
                    }
                }
                Source::Arm(i) => {
                    if let Some(a) = self.arm.get(usize::from(i)) {
                        scaled_into(dst, a, scale);
                    }
                }
            }
        }
    }

    /// x = concat(scale_i * signal_i) of a list of input slots into `out` (entries beyond the end of
    /// `out` are dropped); `None` slots are skipped. The reference [`Self::fill_planned`] is tested
    /// against, for slot lists of any length.
    #[cfg(test)]
    pub(super) fn fill(&self, inputs: &[Option<(Signal, T)>], out: &mut [T]) {
        let mut rest = out;
        for (s, scale) in inputs.iter().flatten() {
            rest = match Source::of(*s) {
                Source::Vehicle(i) => scaled_into(rest, &self.vehicle[usize::from(i)], *scale),
                Source::Arm(i) => scaled_into(rest, &self.arm[usize::from(i)], *scale),
            };
            if rest.is_empty() {
                break;
            }
        }
    }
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
    use super::{InputPlan, SignalValues};
    use crate::nn::{MAX_SIGNALS, NnConfig, Signal};

    /// A buffer larger than any input vector of the tests.
    const MAX_INPUTS: usize = 96;

    fn values() -> SignalValues<f64, 2> {
        let pair = |a: f64| [a, a + 0.5];
        SignalValues {
            vehicle: [1.0, 2.0, 3.0, 4.0, 5.0, 6.0].map(pair),
            arm: [7.0, 8.0, 9.0, 10.0, 11.0, 12.0, 13.0].map(pair),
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

    /// The plan of a configuration fills the same vector as the configuration's slots: for the
    /// paper's two networks, for slot lists with gaps and repeats, and into buffers too short for
    /// the whole vector.
    #[test]
    fn planned_fill_matches_the_slots() {
        use Signal::*;
        let all = [
            Vc, VcDot, Ec, EcDot, Nu, SgnWheel, Er, ErDot, R, QrDot, QrdDot, QrdDDot, SgnArm,
        ];
        let mut lists = vec![
            NnConfig::<f64>::paper_vehicle().inputs,
            NnConfig::<f64>::paper_arm().inputs,
        ];
        for k in 0..all.len() {
            let mut slots = [None; MAX_SIGNALS];
            for (i, slot) in slots.iter_mut().enumerate() {
                if (i + k) % 3 != 0 {
                    *slot = Some((all[(i * 5 + k) % all.len()], 0.5 + i as f64));
                }
            }
            lists.push(slots);
        }
        for inputs in &lists {
            let plan = InputPlan::new::<2>(inputs);
            for len in [0, 1, 3, 17, MAX_INPUTS] {
                let (mut want, mut got) = ([0.0; MAX_INPUTS], [0.0; MAX_INPUTS]);
                values().fill(inputs, &mut want[..len]);
                values().fill_planned(&plan, &mut got[..len]);
                assert_eq!(want, got, "{inputs:?}, {len} entries");
            }
        }
    }
}

//! Random-vector functional-link networks: fixed random first layer, tanh hidden layer, tuned output layer.
//!
//! tanh is evaluated by [`fast_tanh`], a rational minimax approximation (the one of Eigen's
//! `generic_fast_tanh_float`), within 1e-6 of the exact tanh and always in [-1, 1]: it is an order of
//! magnitude cheaper than libm's tanh, which dominated the step time, and the network only needs a smooth,
//! bounded, odd squashing function.
//!
//! y = W^T sigma(V^T x_a) with x_a = (1, x) (bias row of V) and sigma = (1, tanh(.)) (bias unit of W).
//! V is drawn once from a seeded ChaCha8 generator, uniformly in [-a, a] with a = `v_scale / sqrt(n_in)`
//! so that a pre-activation has a standard deviation of about 0.58 `v_scale` for unit-size inputs and
//! tanh is not saturated. W starts at zero and follows the paper's tuning law (65)-(66),
//! Wdot = F sigma e^T - k6 ||E|| F W, with F = diag(f) > 0 (the paper takes F = I), discretised over
//! the control period dt as W+ = (W + dt F sigma e^T) / (1 + dt f k6 ||E||) row by row: the leakage term is
//! integrated implicitly, so it always contracts whatever dt.
//!
//! Bounds on the weights (W starts at 0), both hold for any excitation, step size and learning rate:
//! - e-modification: since |sigma_k| <= 1 and ||e|| <= ||E|| (enforced: ||E|| is raised to ||e|| if needed),
//!   row k obeys ||w_k+|| <= (||w_k|| + g ||E||) / (1 + g k6 ||E||), so ||w_k|| <= 1/k6 is invariant and
//!   ||W||_F <= sqrt(L + 1) / k6 for k6 > 0 (the discrete counterpart of eq. (74));
//! - projection: after each update W is scaled back onto ||W||_F <= w_max, a hard bound also for k6 = 0.
//!
//! Together: ||W||_F <= min(w_max, sqrt(L + 1) / k6) at every step ([`Rvfl::weight_bound`]).

use crate::{Error, lit};
use nalgebra::RealField;
use rand_chacha::ChaCha8Rng;
use rand_core::{Rng, SeedableRng};

/// Largest number of network inputs (after concatenating the signals). The paper's input vectors have
/// 10 + 4 NA (vehicle) and 8 + 5 NA (arm) entries, so 96 holds them for up to 17 arm joints.
pub const MAX_INPUTS: usize = 96;
/// Largest number of hidden units.
pub const MAX_HIDDEN: usize = 48;
/// Largest number of signals in an input vector.
pub const MAX_SIGNALS: usize = 12;
/// Hidden units per block of the first layer: six f64 lanes are three SSE2 registers, and the paper's 18
/// hidden units fill exactly three blocks, so no lane is wasted on them.
const LANES: usize = 6;
/// Blocks of [`LANES`] hidden units that hold MAX_HIDDEN units.
const BLOCKS: usize = MAX_HIDDEN.div_ceil(LANES);
// The forward pass dispatches on up to eight blocks.
const _: () = assert!(BLOCKS <= 8);

/// A signal that can be fed to a network; the vehicle signals have 2 entries, the arm signals NA.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Signal {
    /// Commanded velocity v_c = (v_c, omega_c), m/s and rad/s.
    Vc,
    /// Its time derivative (vdot_c, omegadot_c), computed analytically from the error kinematics.
    VcDot,
    /// Velocity error e_c = v_c - nu_v.
    Ec,
    /// Filtered derivative of e_c.
    EcDot,
    /// Measured vehicle velocity (v, omega) from the encoders.
    Nu,
    /// Smooth sign tanh(phidot / 0.1 rad/s) of the two wheel rates (the friction direction).
    SgnWheel,
    /// Arm error e_r = q_rd - q_r.
    Er,
    /// Its derivative edot_r = qdot_rd - qdot_r.
    ErDot,
    /// Arm filtered error r = edot_r + Lambda e_r.
    R,
    /// Measured arm rates qdot_r (filtered differences of the positions).
    QrDot,
    /// Desired arm rates qdot_rd (analytic).
    QrdDot,
    /// Desired arm accelerations qddot_rd (analytic).
    QrdDDot,
    /// Smooth sign tanh(qdot_r / 0.1) of the arm rates.
    SgnArm,
}

impl Signal {
    /// Number of entries for a robot with `na` arm joints.
    pub fn len(self, na: usize) -> usize {
        match self {
            Signal::Vc
            | Signal::VcDot
            | Signal::Ec
            | Signal::EcDot
            | Signal::Nu
            | Signal::SgnWheel => 2,
            _ => na,
        }
    }
}

/// Size and tuning of one network.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NnConfig<T> {
    /// Input vector: signals with a scale factor each (x = concat(scale * signal)); `None` entries are unused.
    pub inputs: [Option<(Signal, T)>; MAX_SIGNALS],
    /// Hidden units L (1..=MAX_HIDDEN).
    pub hidden: usize,
    /// Seed of the generator drawing V.
    pub seed: u64,
    /// Half-width factor of the uniform distribution of V (see the module documentation).
    pub v_scale: T,
    /// Diagonal of the learning-rate matrix F, one entry per row of W (bias unit first); entries beyond
    /// `hidden + 1` are ignored.
    pub learning_rate: [T; MAX_HIDDEN + 1],
    /// Projection radius w_max of ||W||_F.
    pub w_max: T,
}

impl<T: RealField + Copy> NnConfig<T> {
    fn with(inputs: &[Signal], seed: u64) -> Self {
        let mut list = [None; MAX_SIGNALS];
        for (slot, s) in list.iter_mut().zip(inputs) {
            *slot = Some((*s, T::one()));
        }
        Self {
            inputs: list,
            hidden: 18,
            seed,
            v_scale: T::one(),
            learning_rate: [T::one(); MAX_HIDDEN + 1],
            w_max: lit(50.0),
        }
    }

    /// The paper's vehicle input x_vehicle, cleaned up (18 inputs for NA = 2): v_c, vdot_c, e_c, nu_v,
    /// e_r, r, qdot_rd, qddot_rd, sgn(phidot). The printed vector lists q_vd, which flat-ground dynamics
    /// do not depend on, and rdot, a second difference of quantised positions; e_c and the measured
    /// velocity replace them. 18 hidden units, F = I.
    pub fn paper_vehicle() -> Self {
        use Signal::*;
        Self::with(&[Vc, VcDot, Ec, Nu, Er, R, QrdDot, QrdDDot, SgnWheel], 1)
    }

    /// The paper's arm input x_arm (18 inputs for NA = 2): v_c, vdot_c, e_c, edot_c, edot_r, qdot_r,
    /// qdot_rd, qddot_rd, sgn(qdot_r). 18 hidden units, F = I.
    pub fn paper_arm() -> Self {
        use Signal::*;
        Self::with(
            &[Vc, VcDot, Ec, EcDot, ErDot, QrDot, QrdDot, QrdDDot, SgnArm],
            2,
        )
    }

    /// Number of inputs n for `na` arm joints.
    pub fn input_len(&self, na: usize) -> usize {
        self.inputs.iter().flatten().map(|(s, _)| s.len(na)).sum()
    }

    /// Checks sizes, scales, rates and the projection radius.
    pub fn validate(&self, field: &'static str, na: usize) -> Result<(), Error> {
        let n = self.input_len(na);
        if n == 0 || n > MAX_INPUTS {
            return Err(Error::Config {
                field,
                problem: "input vector must have 1..=96 entries (nn::MAX_INPUTS)",
            });
        }
        if self.hidden == 0 || self.hidden > MAX_HIDDEN {
            return Err(Error::Config {
                field,
                problem: "hidden units must be 1..=48 (nn::MAX_HIDDEN)",
            });
        }
        let ok = |x: T| x.is_finite() && x > T::zero();
        if !self.inputs.iter().flatten().all(|(_, s)| s.is_finite())
            || !ok(self.v_scale)
            || !ok(self.w_max)
        {
            return Err(Error::Config {
                field,
                problem: "scales and w_max must be finite (w_max, v_scale positive)",
            });
        }
        if !self
            .learning_rate
            .iter()
            .take(self.hidden + 1)
            .all(|f| ok(*f))
        {
            return Err(Error::Config {
                field,
                problem: "learning rates must be finite and positive",
            });
        }
        Ok(())
    }
}

/// One row of the transposed first layer: the weights of one input (or the biases) for all hidden units,
/// in blocks of [`LANES`]. 16-byte aligned so that every f64 block starts on an SSE2 register boundary and
/// the loads fold into the multiplies.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(16))]
struct Row<T>([[T; LANES]; BLOCKS]);

/// One RVFL network with NO outputs.
#[derive(Clone, Debug)]
pub struct Rvfl<T, const NO: usize> {
    n_in: usize,
    n_hid: usize,
    /// V transposed: row 0 holds the biases of the hidden units, row j + 1 their weights for input j, each
    /// row cut into blocks of [`LANES`] units. The forward pass keeps the pre-activations of all blocks in
    /// use in registers (their number is a compile-time constant there), so that it is a sequence of
    /// independent, vectorised AXPYs over the inputs with several accumulator chains in flight; the
    /// unused lanes beyond L are zero.
    vt: [Row<T>; MAX_INPUTS + 1],
    /// Row 0: bias unit; row k + 1: hidden unit k.
    w: [[T; NO]; MAX_HIDDEN + 1],
    /// sigma of the last forward pass, (1, tanh(..)), with room for whole blocks of hidden units.
    sigma: [T; 1 + BLOCKS * LANES],
    f: [T; MAX_HIDDEN + 1],
    /// The common learning rate when all L + 1 rates are equal (F = f I), so that the update can hoist it.
    uniform_rate: Option<T>,
    w_max: T,
    /// ||W||_F after the last update.
    norm: T,
}

/// tanh(x) as the odd rational function x p(x^2) / q(x^2) of degrees 13/6 on |x| <= 7.9053 (beyond it,
/// tanh is 1 to within 1e-6), clamped to [-1, 1]. A NaN input gives the value at the lower bound,
/// within 1e-6 of -1: `max` returns its other operand when one is NaN, so the input clamp maps NaN to
/// -7.9053. The output is therefore always finite and in [-1, 1].
pub fn fast_tanh<T: RealField + Copy>(x: T) -> T {
    let bound = lit::<T>(7.905_311_107_635_498);
    // max/min rather than clamp: branch-free on f32/f64, so the hidden-layer loop does not branch.
    let x = x.max(-bound).min(bound);
    let u = x * x;
    // Estrin's scheme in u = x^2 rather than Horner's: the same polynomials with a dependency chain of
    // three multiply-add levels instead of six, so the lanes of the hidden layer overlap.
    let u2 = u * u;
    let u4 = u2 * u2;
    let p = ((lit::<T>(4.893_524_558_917_86e-3) + lit::<T>(6.372_619_288_754_36e-4) * u)
        + (lit::<T>(1.485_722_357_179_79e-5) + lit::<T>(5.122_297_090_371_14e-8) * u) * u2
        + ((lit::<T>(-8.604_671_522_137_35e-11) + lit::<T>(2.000_187_904_824_77e-13) * u)
            + lit::<T>(-2.760_768_477_423_55e-16) * u2)
            * u4)
        * x;
    let q = (lit::<T>(4.893_525_185_543_85e-3) + lit::<T>(2.268_434_632_439_e-3) * u)
        + (lit::<T>(1.185_347_056_866_54e-4) + lit::<T>(1.198_258_394_667_02e-6) * u) * u2;
    (p / q).max(-T::one()).min(T::one())
}

/// A uniform sample in [-1, 1) from the top 53 bits of a u64.
fn uniform<T: RealField + Copy>(rng: &mut ChaCha8Rng) -> T {
    let u = (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
    lit(2.0 * u - 1.0)
}

impl<T: RealField + Copy, const NO: usize> Rvfl<T, NO> {
    /// Draws V for `n_in` inputs (clamped to MAX_INPUTS) and sets W = 0.
    pub fn new(cfg: &NnConfig<T>, n_in: usize) -> Self {
        let n_in = n_in.min(MAX_INPUTS);
        let n_hid = cfg.hidden.clamp(1, MAX_HIDDEN);
        let mut rng = ChaCha8Rng::seed_from_u64(cfg.seed);
        let a = cfg.v_scale / nalgebra::convert::<f64, T>(n_in.max(1) as f64).sqrt();
        let mut vt = [Row([[T::zero(); LANES]; BLOCKS]); MAX_INPUTS + 1];
        // Drawn hidden unit by hidden unit (bias first, then the inputs) so a seed always gives the same network.
        for k in 0..n_hid {
            for Row(row) in vt.iter_mut().take(n_in + 1) {
                if let Some(x) = row.get_mut(k / LANES).and_then(|b| b.get_mut(k % LANES)) {
                    *x = a * uniform::<T>(&mut rng);
                }
            }
        }
        Self {
            n_in,
            n_hid,
            vt,
            w: [[T::zero(); NO]; MAX_HIDDEN + 1],
            sigma: [T::zero(); 1 + BLOCKS * LANES],
            f: cfg.learning_rate,
            uniform_rate: cfg
                .learning_rate
                .split_first()
                .and_then(|(f0, rest)| rest.iter().take(n_hid).all(|f| f == f0).then_some(*f0)),
            w_max: cfg.w_max,
            norm: T::zero(),
        }
    }

    /// Number of inputs and of hidden units.
    pub fn sizes(&self) -> (usize, usize) {
        (self.n_in, self.n_hid)
    }

    /// Forward pass y = W^T sigma(V^T (1, x)), NO outputs; x beyond n_in is ignored, missing entries are 0.
    pub fn forward(&mut self, x: &[T]) -> [T; NO] {
        if let Some(s0) = self.sigma.first_mut() {
            *s0 = T::one();
        }
        // Cut x to the inputs in use so that the loop over the inputs is a zip of two slices.
        let x = x.get(..self.n_in).unwrap_or(x);
        // The blocks in use, two at a time: the accumulators of a pair are a fixed-size array the compiler
        // keeps in six SSE2 registers and vectorises cleanly (three blocks at once it does not), and the
        // two blocks' add chains overlap. The first block is a const parameter as well: as a runtime offset
        // (one loop over the pairs instead of this table) the network took 277 ns instead of 142.
        match self.n_hid.div_ceil(LANES) {
            0 | 1 => self.hidden::<0, 1>(x),
            2 => self.hidden::<0, 2>(x),
            3 => {
                self.hidden::<0, 2>(x);
                self.hidden::<2, 1>(x);
            }
            4 => {
                self.hidden::<0, 2>(x);
                self.hidden::<2, 2>(x);
            }
            5 => {
                self.hidden::<0, 2>(x);
                self.hidden::<2, 2>(x);
                self.hidden::<4, 1>(x);
            }
            6 => {
                self.hidden::<0, 2>(x);
                self.hidden::<2, 2>(x);
                self.hidden::<4, 2>(x);
            }
            7 => {
                self.hidden::<0, 2>(x);
                self.hidden::<2, 2>(x);
                self.hidden::<4, 2>(x);
                self.hidden::<6, 1>(x);
            }
            _ => {
                self.hidden::<0, 2>(x);
                self.hidden::<2, 2>(x);
                self.hidden::<4, 2>(x);
                self.hidden::<6, 2>(x);
            }
        }
        let mut y = [T::zero(); NO];
        for (s, wrow) in self.sigma.iter().zip(self.w.iter()).take(self.n_hid + 1) {
            for (yi, wi) in y.iter_mut().zip(wrow.iter()) {
                *yi += *wi * *s;
            }
        }
        y
    }

    /// sigma_k = tanh(V^T (1, x))_k for the hidden units of blocks B0 .. B0 + NB.
    ///
    /// z is accumulated over the inputs in order, so every z_k is rounded exactly as a plain loop over the
    /// inputs would round it; the NB LANES accumulators are independent chains, so the adds overlap. tanh
    /// is branch-free and vectorises too. Lanes beyond L are computed and stored but never read.
    fn hidden<const B0: usize, const NB: usize>(&mut self, x: &[T]) {
        let mut rows = self.vt.iter();
        let Some(Row(bias)) = rows.next() else {
            return;
        };
        let mut z = [[T::zero(); LANES]; NB];
        for (zb, bb) in z.iter_mut().zip(bias.iter().skip(B0)) {
            *zb = *bb;
        }
        for (Row(row), xj) in rows.zip(x.iter()) {
            for (zb, vb) in z.iter_mut().zip(row.iter().skip(B0)) {
                for (zk, vk) in zb.iter_mut().zip(vb.iter()) {
                    *zk += *vk * *xj;
                }
            }
        }
        // Block by block rather than through a flattening iterator, which the compiler does not vectorise.
        let mut out = self.sigma.iter_mut().skip(1 + B0 * LANES);
        for zb in z.iter_mut() {
            for zk in zb.iter_mut() {
                *zk = fast_tanh(*zk);
            }
            // The block first: zip polls its left side first, and a shared iterator on the left would lose
            // one slot at the end of every block.
            for (zk, s) in zb.iter().zip(&mut out) {
                *s = *zk;
            }
        }
    }

    /// Tuning step over dt with error e (e_c or r) and ||E||: W+ = (W + dt F sigma e^T) / (1 + dt f k6 ||E||),
    /// then projection onto ||W||_F <= w_max. Uses sigma of the last forward pass. Non-finite inputs skip it.
    pub fn update(&mut self, e: &[T; NO], e_norm: T, k6: T, dt: T) {
        if !(e.iter().all(|x| x.is_finite())
            && e_norm.is_finite()
            && dt.is_finite()
            && dt > T::zero())
        {
            return;
        }
        let e_own = e.iter().fold(T::zero(), |a, x| a + *x * *x).sqrt();
        let e_norm = e_norm.max(e_own);
        // One squared-norm accumulator per output: NO short dependency chains instead of one of length
        // NO (L + 1), which dominated the latency of this loop.
        let mut norm2 = [T::zero(); NO];
        let rows = self.n_hid + 1;
        if let Some(f) = self.uniform_rate {
            // F = f I (the usual case): one gain and one leakage factor for all rows, hoisted out of the loop.
            let gain = dt * f;
            let leak = T::one() / (T::one() + gain * k6 * e_norm);
            for (wrow, s) in self.w.iter_mut().zip(self.sigma.iter()).take(rows) {
                let gs = gain * *s;
                for ((wi, ei), n2) in wrow.iter_mut().zip(e.iter()).zip(norm2.iter_mut()) {
                    *wi = (*wi + gs * *ei) * leak;
                    *n2 += *wi * *wi;
                }
            }
        } else {
            for ((wrow, s), f) in self
                .w
                .iter_mut()
                .zip(self.sigma.iter())
                .zip(self.f.iter())
                .take(rows)
            {
                let gain = dt * *f;
                let leak = T::one() / (T::one() + gain * k6 * e_norm);
                let gs = gain * *s;
                for ((wi, ei), n2) in wrow.iter_mut().zip(e.iter()).zip(norm2.iter_mut()) {
                    *wi = (*wi + gs * *ei) * leak;
                    *n2 += *wi * *wi;
                }
            }
        }
        let norm = norm2.iter().fold(T::zero(), |a, x| a + *x).sqrt();
        self.norm = norm;
        if !norm.is_finite() {
            self.reset();
        } else if norm > self.w_max {
            let k = self.w_max / norm;
            self.w.iter_mut().flatten().for_each(|w| *w *= k);
            self.norm = self.w_max;
        }
    }

    /// The guaranteed bound min(w_max, sqrt(L + 1) / k6) of ||W||_F (w_max when k6 = 0).
    pub fn weight_bound(&self, k6: T) -> T {
        let emod = nalgebra::convert::<f64, T>((self.n_hid + 1) as f64).sqrt() / k6;
        if k6 > T::zero() && emod < self.w_max {
            emod
        } else {
            self.w_max
        }
    }

    /// ||W||_F (kept from the last update, so reading it costs nothing).
    pub fn weight_norm(&self) -> T {
        self.norm
    }

    /// Sets W = 0.
    pub fn reset(&mut self) {
        self.w = [[T::zero(); NO]; MAX_HIDDEN + 1];
        self.norm = T::zero();
    }

    /// W row by row (bias unit first), for inspection.
    pub fn weights(&self) -> &[[T; NO]] {
        self.w.get(..self.n_hid + 1).unwrap_or(&[])
    }

    /// First-layer weight of hidden unit k for input j (j = 0 is the bias), None outside the sizes.
    pub fn first_layer(&self, k: usize, j: usize) -> Option<T> {
        if k < self.n_hid && j <= self.n_in {
            self.vt
                .get(j)
                .and_then(|r| r.0.get(k / LANES))
                .and_then(|b| b.get(k % LANES))
                .copied()
        } else {
            None
        }
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn fast_tanh_maps_nan_near_minus_one_and_stays_in_range() {
        assert!((super::fast_tanh(f64::NAN) + 1.0).abs() < 1e-6);
        assert!((super::fast_tanh(f32::NAN) + 1.0).abs() < 1e-6);
        for x in [f64::NEG_INFINITY, -1e300, -8.0, 8.0, 1e300, f64::INFINITY] {
            let y = super::fast_tanh(x);
            assert!(
                (-1.0..=1.0).contains(&y) && (y - x.signum()).abs() < 1e-6,
                "{x} -> {y}"
            );
        }
    }

    use super::*;
    // The crate is no_std without the `std` feature; the tests use the host's allocator.
    extern crate std;
    use std::vec::Vec;

    /// The blocked forward pass gives bit for bit the plain evaluation (inputs summed in order, the same
    /// tanh, outputs summed unit by unit) for every block count and partial last block.
    #[test]
    fn blocked_forward_equals_the_plain_loop() {
        for hidden in [
            1, 5, 6, 7, 12, 13, 18, 19, 24, 25, 31, 32, 36, 37, 42, 43, 48,
        ] {
            for n_in in [1, 7, 18, 32, 58, 96] {
                let mut cfg = NnConfig::<f64>::paper_vehicle();
                cfg.hidden = hidden;
                cfg.seed = (hidden * 100 + n_in) as u64;
                let mut net = Rvfl::<f64, 2>::new(&cfg, n_in);
                let x0: Vec<f64> = (0..n_in).map(|i| (i as f64 * 0.37).sin()).collect();
                for k in 0..20 {
                    net.forward(&x0);
                    net.update(&[0.3 * (k as f64).cos(), -0.2], 0.5, 0.1, 0.01);
                }
                for t in 0..50 {
                    let x: Vec<f64> = (0..n_in)
                        .map(|i| ((i * 7 + t) as f64 * 0.731).sin() * 3.0)
                        .collect();
                    let y = net.forward(&x);
                    let mut want = [0.0; 2];
                    let sigma = (0..hidden).map(|k| {
                        let mut z = net.first_layer(k, 0).unwrap();
                        for (j, xj) in x.iter().enumerate() {
                            z += net.first_layer(k, j + 1).unwrap() * xj;
                        }
                        fast_tanh(z)
                    });
                    for (s, w) in core::iter::once(1.0).chain(sigma).zip(net.weights()) {
                        for (yi, wi) in want.iter_mut().zip(w) {
                            *yi += wi * s;
                        }
                    }
                    assert_eq!(y, want, "hidden {hidden}, inputs {n_in}, sample {t}");
                }
            }
        }
    }
}

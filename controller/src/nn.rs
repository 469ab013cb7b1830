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
//! Wdot = F sigma e^T - k6 ||E|| F W, with F = f I > 0 (the paper takes F = I), discretised over
//! the control period dt as W+ = (W + dt f sigma e^T) / (1 + dt f k6 ||E||): the leakage term is
//! integrated implicitly, so it always contracts whatever dt.
//!
//! Bounds on the weights (W starts at 0), both hold for any excitation, step size and learning rate:
//! - e-modification: since |sigma_k| <= 1 and ||e|| <= ||E|| (enforced: ||E|| is raised to ||e|| if needed),
//!   row k obeys ||w_k+|| <= (||w_k|| + g ||E||) / (1 + g k6 ||E||), so ||w_k|| <= 1/k6 is invariant and
//!   ||W||_F <= sqrt(L + 1) / k6 for k6 > 0 (the discrete counterpart of eq. (74));
//! - projection: after each update W is scaled back onto ||W||_F <= w_max, a hard bound also for k6 = 0.
//!
//! Together: ||W||_F <= min(w_max, sqrt(L + 1) / k6) at every step ([`Rvfl::weight_bound`]).
//!
//! Storage is sized at compile time: a network [`Rvfl<T, NO, NI, NH>`] holds up to NI inputs and NH
//! hidden units (NH a multiple of [`LANES`]), and a configuration uses n <= NI of them and L <= NH.
//! The paper's networks for a robot with NA arm joints need [`input_capacity`]`(NA)` inputs and
//! [`hidden_units`]`(NA)` hidden units, which is what [`crate::Config::paper`] and
//! [`crate::Config::for_arm`] configure: 18 and 18 for the paper's two-joint arm (1 776 bytes per
//! f32 network), 43 and 48 for seven joints.

use crate::{Error, lit};
use nalgebra::RealField;
use rand_chacha::ChaCha8Rng;
use rand_core::{Rng, SeedableRng};

/// Largest number of signals in an input vector.
pub const MAX_SIGNALS: usize = 12;
/// Hidden units per block of the first layer: six f64 lanes are three SSE2 registers, and the paper's 18
/// hidden units fill exactly three blocks, so no lane is wasted on them. A network's hidden capacity NH
/// is a multiple of it.
pub const LANES: usize = 6;

/// The signals of the paper's vehicle network ([`NnConfig::paper_vehicle`]).
const VEHICLE_SIGNALS: [Signal; 9] = {
    use Signal::*;
    [Vc, VcDot, Ec, Nu, Er, R, QrdDot, QrdDDot, SgnWheel]
};
/// The signals of the paper's arm network ([`NnConfig::paper_arm`]).
const ARM_SIGNALS: [Signal; 9] = {
    use Signal::*;
    [Vc, VcDot, Ec, EcDot, ErDot, QrDot, QrdDot, QrdDDot, SgnArm]
};

/// Number of inputs of a list of signals for `na` arm joints: the sum of [`Signal::len`].
pub const fn signals_len(signals: &[Signal], na: usize) -> usize {
    let mut n = 0;
    let mut rest = signals;
    while let [first, tail @ ..] = rest {
        n += first.len(na);
        rest = tail;
    }
    n
}

/// The input capacity NI the paper's networks need for `na` arm joints: the larger of the vehicle
/// network's 10 + 4 na and the arm network's 8 + 5 na inputs (18 for the paper's arm, 43 for seven
/// joints, 58 for ten).
pub const fn input_capacity(na: usize) -> usize {
    let v = signals_len(&VEHICLE_SIGNALS, na);
    let a = signals_len(&ARM_SIGNALS, na);
    if v > a { v } else { a }
}

/// Hidden units L of both networks of [`crate::Config::for_arm`] for `na` arm joints, and the hidden
/// capacity NH they need: L = clamp(18 + 6 (na - 2), 18, 48), the paper's 18 up to two joints, 48 from
/// seven joints on (the vehicle network has to represent the arm's reaction on the base as well as
/// the friction). A multiple of [`LANES`].
pub const fn hidden_units(na: usize) -> usize {
    let l = 18 + 6 * na.saturating_sub(2);
    if l > 48 { 48 } else { l }
}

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
    pub const fn len(self, na: usize) -> usize {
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
    /// Hidden units L (1 up to the network's capacity NH).
    pub hidden: usize,
    /// Seed of the generator drawing V.
    pub seed: u64,
    /// Half-width factor of the uniform distribution of V (see the module documentation).
    pub v_scale: T,
    /// Learning rate f of F = f I, the same for every row of W (bias unit included).
    pub learning_rate: T,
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
            learning_rate: T::one(),
            w_max: lit(50.0),
        }
    }

    /// The paper's vehicle input x_vehicle, cleaned up (18 inputs for NA = 2): v_c, vdot_c, e_c, nu_v,
    /// e_r, r, qdot_rd, qddot_rd, sgn(phidot). The printed vector lists q_vd, which flat-ground dynamics
    /// do not depend on, and rdot, a second difference of quantised positions; e_c and the measured
    /// velocity replace them. 18 hidden units, F = I.
    pub fn paper_vehicle() -> Self {
        Self::with(&VEHICLE_SIGNALS, 1)
    }

    /// The paper's arm input x_arm (18 inputs for NA = 2): v_c, vdot_c, e_c, edot_c, edot_r, qdot_r,
    /// qdot_rd, qddot_rd, sgn(qdot_r). 18 hidden units, F = I.
    pub fn paper_arm() -> Self {
        Self::with(&ARM_SIGNALS, 2)
    }

    /// Number of inputs n for `na` arm joints.
    pub fn input_len(&self, na: usize) -> usize {
        self.inputs.iter().flatten().map(|(s, _)| s.len(na)).sum()
    }

    /// Checks sizes, scales, the learning rate and the projection radius (the sizes against the
    /// capacity of a network [`Rvfl<T, NO, NI, NH>`] is [`NnConfig::check_fits`]).
    pub fn validate(&self, field: &'static str, na: usize) -> Result<(), Error> {
        if self.input_len(na) == 0 {
            return Err(Error::Config {
                field,
                problem: "input vector must have at least one entry",
            });
        }
        if self.hidden == 0 {
            return Err(Error::Config {
                field,
                problem: "hidden units must be at least 1",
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
        if !ok(self.learning_rate) {
            return Err(Error::Config {
                field,
                problem: "learning rate must be finite and positive",
            });
        }
        Ok(())
    }

    /// Checks that the input vector (for `na` arm joints) and the hidden units fit a network of NI
    /// inputs and NH hidden units.
    pub fn check_fits(
        &self,
        field: &'static str,
        na: usize,
        ni: usize,
        nh: usize,
    ) -> Result<(), Error> {
        let inputs = self.input_len(na);
        if inputs > ni || self.hidden > nh {
            return Err(Error::NetworkSize {
                field,
                inputs,
                hidden: self.hidden,
                input_capacity: ni,
                hidden_capacity: nh,
            });
        }
        Ok(())
    }
}

/// One row of the transposed first layer: the weights of one input (or the biases) for all NH hidden
/// units, in blocks of [`LANES`]. 16-byte aligned so that every f64 block starts on an SSE2 register
/// boundary and the loads fold into the multiplies.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(16))]
struct Row<T, const NH: usize>([T; NH]);

impl<T, const NH: usize> Row<T, NH> {
    /// The row as NH / LANES blocks (NH is a multiple of LANES, checked when a network is built).
    fn blocks(&self) -> &[[T; LANES]] {
        self.0.as_chunks::<LANES>().0
    }
}

/// One RVFL network with NO outputs and room for NI inputs and NH hidden units (NH a multiple of
/// [`LANES`]), all stored inline: in f32 about 4 ((NI + 1) NH + (NH + 1) NO + NH) bytes, each
/// first-layer row padded to a multiple of 16 bytes.
#[derive(Clone, Debug)]
pub struct Rvfl<T, const NO: usize, const NI: usize, const NH: usize> {
    n_in: usize,
    n_hid: usize,
    /// Row 0 of V transposed: the biases of the hidden units.
    bias: Row<T, NH>,
    /// V transposed: row j holds the hidden units' weights for input j, cut into blocks of [`LANES`]
    /// units. The forward pass keeps the pre-activations of all blocks in use in registers (their
    /// number is a compile-time constant there), so that it is a sequence of independent, vectorised
    /// AXPYs over the inputs with several accumulator chains in flight; the unused lanes beyond L and
    /// the rows beyond n are zero.
    vt: [Row<T, NH>; NI],
    /// Row 0 of W: the bias unit's weights.
    w0: [T; NO],
    /// Row k of W here is hidden unit k's (row k + 1 of W).
    w: [[T; NO]; NH],
    /// tanh of the hidden units after the last forward pass (sigma without its leading 1).
    sigma: [T; NH],
    /// The learning rate f of F = f I.
    rate: T,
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

/// y += sum over the units k of w_k sigma_k, unit by unit in order. Inlined into the callers, so
/// that a call with whole arrays has a loop of compile-time length.
#[inline(always)]
fn output_layer<T: RealField + Copy, const NO: usize>(y: &mut [T; NO], sigma: &[T], w: &[[T; NO]]) {
    for (s, wrow) in sigma.iter().zip(w.iter()) {
        for (yi, wi) in y.iter_mut().zip(wrow.iter()) {
            *yi += *wi * *s;
        }
    }
}

/// The tuning step of the hidden units' rows of W: w_k = (w_k + gain sigma_k e) leak, and the squares
/// of the new weights added to `norm2`, output by output. Inlined like [`output_layer`].
#[inline(always)]
fn update_rows<T: RealField + Copy, const NO: usize>(
    w: &mut [[T; NO]],
    sigma: &[T],
    e: &[T; NO],
    gain: T,
    leak: T,
    norm2: &mut [T; NO],
) {
    for (wrow, s) in w.iter_mut().zip(sigma.iter()) {
        let gs = gain * *s;
        for ((wi, ei), n2) in wrow.iter_mut().zip(e.iter()).zip(norm2.iter_mut()) {
            *wi = (*wi + gs * *ei) * leak;
            *n2 += *wi * *wi;
        }
    }
}

/// A uniform sample in [-1, 1) from the top 53 bits of a u64.
fn uniform<T: RealField + Copy>(rng: &mut ChaCha8Rng) -> T {
    let u = (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
    lit(2.0 * u - 1.0)
}

impl<T: RealField + Copy, const NO: usize, const NI: usize, const NH: usize> Rvfl<T, NO, NI, NH> {
    /// The storage's shape, checked at compile time for every network type that is built: at least
    /// one input and one block of hidden units, whole blocks only.
    const SHAPE: () = assert!(
        NI > 0 && NH > 0 && NH.is_multiple_of(LANES),
        "an Rvfl needs NI >= 1 inputs and NH hidden units, a positive multiple of nn::LANES"
    );

    /// Draws V for `n_in` inputs (at most NI) and `cfg.hidden` hidden units (clamped to 1..=NH) and
    /// sets W = 0 (see [`Rvfl::init`]).
    pub fn new(cfg: &NnConfig<T>, n_in: usize) -> Self {
        let mut net = Self::zeroed();
        net.init(cfg, n_in);
        net
    }

    /// A network with no inputs and all weights zero, to be drawn by [`Rvfl::init`] where it lies.
    /// Out of line, so that it writes through its return slot into the field of the state it is
    /// for (see `Controller::new_in`).
    #[inline(never)]
    pub(crate) fn zeroed() -> Self {
        Self {
            n_in: 0,
            n_hid: 0,
            bias: Row([T::zero(); NH]),
            vt: [Row([T::zero(); NH]); NI],
            w0: [T::zero(); NO],
            w: [[T::zero(); NO]; NH],
            sigma: [T::zero(); NH],
            rate: T::one(),
            w_max: T::one(),
            norm: T::zero(),
        }
    }

    /// Re-initialises the network in place, without a temporary copy of its storage: V drawn for
    /// `n_in` inputs (at most NI) and `cfg.hidden` hidden units (clamped to 1..=NH), uniformly in
    /// [-a, a], a = v_scale / sqrt(n_in), hidden unit by hidden unit (bias first, then the inputs)
    /// so that a seed always gives the same network whatever the capacity; W = 0.
    pub fn init(&mut self, cfg: &NnConfig<T>, n_in: usize) {
        let () = Self::SHAPE;
        let n_in = n_in.min(NI);
        let n_hid = cfg.hidden.clamp(1, NH);
        let mut rng = ChaCha8Rng::seed_from_u64(cfg.seed);
        let a = cfg.v_scale / nalgebra::convert::<f64, T>(n_in.max(1) as f64).sqrt();
        self.bias.0 = [T::zero(); NH];
        for row in self.vt.iter_mut() {
            row.0 = [T::zero(); NH];
        }
        for k in 0..n_hid {
            for row in core::iter::once(&mut self.bias).chain(self.vt.iter_mut().take(n_in)) {
                if let Some(x) = row.0.get_mut(k) {
                    *x = a * uniform::<T>(&mut rng);
                }
            }
        }
        self.n_in = n_in;
        self.n_hid = n_hid;
        self.sigma = [T::zero(); NH];
        self.rate = cfg.learning_rate;
        self.w_max = cfg.w_max;
        self.reset();
    }

    /// Number of inputs and of hidden units.
    pub fn sizes(&self) -> (usize, usize) {
        (self.n_in, self.n_hid)
    }

    /// Forward pass y = W^T sigma(V^T (1, x)), NO outputs; x beyond n_in is ignored, missing entries are 0.
    pub fn forward(&mut self, x: &[T]) -> [T; NO] {
        // Cut x to the inputs in use so that the loop over the inputs is a zip of two slices.
        let x = x.get(..self.n_in).unwrap_or(x);
        // The blocks in use, two at a time: the accumulators of a pair are a fixed-size array the compiler
        // keeps in six SSE2 registers and vectorises cleanly (three blocks at once it does not), and the
        // two blocks' add chains overlap. The first block is a const parameter as well: as a runtime offset
        // (one loop over the pairs instead of this table) the network took 277 ns instead of 142. Beyond
        // eight blocks (48 hidden units) the remaining pairs take the runtime offset.
        // At most the NH / LANES blocks of the storage: the compiler then drops the arms beyond them.
        match self.n_hid.div_ceil(LANES).min(NH / LANES) {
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
            blocks => {
                self.hidden::<0, 2>(x);
                self.hidden::<2, 2>(x);
                self.hidden::<4, 2>(x);
                self.hidden::<6, 2>(x);
                let mut b0 = 8;
                while b0 < blocks {
                    self.hidden_at::<2>(x, b0);
                    b0 += 2;
                }
            }
        }
        // y = W^T (1, sigma), summed unit by unit from the bias unit on.
        let mut y = [T::zero(); NO];
        for (yi, wi) in y.iter_mut().zip(self.w0.iter()) {
            *yi += *wi * T::one();
        }
        // Every unit of the storage in use (the paper's networks): a loop of compile-time length,
        // unrolled, instead of one counted to L (the same sums in the same order).
        if self.n_hid == NH {
            output_layer(&mut y, &self.sigma, &self.w);
        } else {
            let n = self.n_hid.min(NH);
            output_layer(
                &mut y,
                self.sigma.get(..n).unwrap_or(&[]),
                self.w.get(..n).unwrap_or(&[]),
            );
        }
        y
    }

    /// sigma_k = tanh(V^T (1, x))_k for the hidden units of blocks B0 .. B0 + NB. Out of line: one
    /// copy per block pair, where inlining every pair into the forward pass (its loops unrolled over
    /// the compile-time number of inputs) made the 7-joint arm's firmware 50 KB larger.
    #[inline(never)]
    fn hidden<const B0: usize, const NB: usize>(&mut self, x: &[T]) {
        self.hidden_at::<NB>(x, B0);
    }

    /// sigma_k = tanh(V^T (1, x))_k for the hidden units of blocks b0 .. b0 + NB (blocks beyond NH are
    /// skipped).
    ///
    /// z is accumulated over the inputs in order, so every z_k is rounded exactly as a plain loop over the
    /// inputs would round it; the NB LANES accumulators are independent chains, so the adds overlap. tanh
    /// is branch-free and vectorises too. Lanes beyond L are computed and stored but never read.
    #[inline(always)]
    fn hidden_at<const NB: usize>(&mut self, x: &[T], b0: usize) {
        let mut z = [[T::zero(); LANES]; NB];
        for (zb, bb) in z.iter_mut().zip(self.bias.blocks().iter().skip(b0)) {
            *zb = *bb;
        }
        for (row, xj) in self.vt.iter().zip(x.iter()) {
            for (zb, vb) in z.iter_mut().zip(row.blocks().iter().skip(b0)) {
                for (zk, vk) in zb.iter_mut().zip(vb.iter()) {
                    *zk += *vk * *xj;
                }
            }
        }
        // Block by block rather than through a flattening iterator, which the compiler does not vectorise.
        let mut out = self.sigma.iter_mut().skip(b0 * LANES);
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

    /// Tuning step over dt with error e (e_c or r) and ||E||: W+ = (W + dt f sigma e^T) / (1 + dt f k6 ||E||),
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
        // F = f I: one gain and one leakage factor for all rows, hoisted out of the loop.
        let gain = dt * self.rate;
        let leak = T::one() / (T::one() + gain * k6 * e_norm);
        let gs = gain * T::one();
        for ((wi, ei), n2) in self.w0.iter_mut().zip(e.iter()).zip(norm2.iter_mut()) {
            *wi = (*wi + gs * *ei) * leak;
            *n2 += *wi * *wi;
        }
        // As in the forward pass: every unit of the storage in use is a loop of compile-time length.
        if self.n_hid == NH {
            update_rows(&mut self.w, &self.sigma, e, gain, leak, &mut norm2);
        } else {
            let n = self.n_hid.min(NH);
            update_rows(
                self.w.get_mut(..n).unwrap_or(&mut []),
                self.sigma.get(..n).unwrap_or(&[]),
                e,
                gain,
                leak,
                &mut norm2,
            );
        }
        let norm = norm2.iter().fold(T::zero(), |a, x| a + *x).sqrt();
        self.norm = norm;
        if !norm.is_finite() {
            self.reset();
        } else if norm > self.w_max {
            let k = self.w_max / norm;
            self.w0.iter_mut().for_each(|w| *w *= k);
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
        self.w0 = [T::zero(); NO];
        self.w = [[T::zero(); NO]; NH];
        self.norm = T::zero();
    }

    /// The L + 1 rows of W (bias unit first), for inspection.
    pub fn weights(&self) -> impl Iterator<Item = &[T; NO]> + '_ {
        core::iter::once(&self.w0).chain(self.w.iter().take(self.n_hid))
    }

    /// First-layer weight of hidden unit k for input j (j = 0 is the bias), None outside the sizes.
    pub fn first_layer(&self, k: usize, j: usize) -> Option<T> {
        if k < self.n_hid && j <= self.n_in {
            let row = match j.checked_sub(1) {
                None => Some(&self.bias),
                Some(i) => self.vt.get(i),
            };
            row.and_then(|r| r.0.get(k)).copied()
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
    /// tanh, outputs summed unit by unit) for every block count and partial last block, beyond eight
    /// blocks (the runtime-offset pairs) included.
    fn blocked_forward_equals_the_plain_loop_in<const NI: usize, const NH: usize>(
        hidden: &[usize],
    ) {
        for &hidden in hidden {
            for n_in in [1, 7, 18, 32, 58, 96].into_iter().filter(|n| *n <= NI) {
                let mut cfg = NnConfig::<f64>::paper_vehicle();
                cfg.hidden = hidden;
                cfg.seed = (hidden * 100 + n_in) as u64;
                let mut net = Rvfl::<f64, 2, NI, NH>::new(&cfg, n_in);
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
                    assert_eq!(net.weights().count(), hidden + 1);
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

    #[test]
    fn blocked_forward_equals_the_plain_loop() {
        blocked_forward_equals_the_plain_loop_in::<96, 48>(&[
            1, 5, 6, 7, 12, 13, 18, 19, 24, 25, 31, 32, 36, 37, 42, 43, 48,
        ]);
        blocked_forward_equals_the_plain_loop_in::<58, 66>(&[48, 49, 54, 55, 60, 61, 66]);
    }

    /// The capacity is storage only: a network drawn from the same configuration in a larger type
    /// has the same first layer and gives the same outputs and weights, bit for bit, step by step.
    #[test]
    fn capacity_does_not_change_the_network() {
        let cfg = NnConfig::<f32>::paper_arm();
        let mut small = Rvfl::<f32, 2, 18, 18>::new(&cfg, 18);
        let mut large = Rvfl::<f32, 2, 96, 48>::new(&cfg, 18);
        assert_eq!(small.sizes(), large.sizes());
        for k in 0..18 {
            for j in 0..=18 {
                assert_eq!(small.first_layer(k, j), large.first_layer(k, j));
            }
        }
        for t in 0..200 {
            let x: Vec<f32> = (0..18).map(|i| ((i * 5 + t) as f32 * 0.61).sin()).collect();
            let (a, b) = (small.forward(&x), large.forward(&x));
            assert_eq!(a.map(f32::to_bits), b.map(f32::to_bits), "step {t}");
            let e = [0.2 * (t as f32 * 0.1).cos(), -0.1];
            small.update(&e, 0.4, 0.1, 0.01);
            large.update(&e, 0.4, 0.1, 0.01);
            assert_eq!(small.weight_norm().to_bits(), large.weight_norm().to_bits());
        }
        // Re-initialising in place gives the freshly built network back.
        small.init(&cfg, 18);
        let fresh = Rvfl::<f32, 2, 18, 18>::new(&cfg, 18);
        assert!(small.weights().all(|w| *w == [0.0; 2]));
        for k in 0..18 {
            for j in 0..=18 {
                assert_eq!(small.first_layer(k, j), fresh.first_layer(k, j));
            }
        }
    }

    /// The paper's sizes: 18 inputs and 18 hidden units for two arm joints, the configuration's own
    /// input length for any joint count, 48 hidden units from seven joints on.
    #[test]
    fn paper_sizes_follow_the_configuration() {
        for na in 0..20 {
            let v = NnConfig::<f64>::paper_vehicle().input_len(na);
            let a = NnConfig::<f64>::paper_arm().input_len(na);
            assert_eq!(input_capacity(na), v.max(a), "{na} joints");
            assert!(hidden_units(na).is_multiple_of(LANES));
        }
        assert_eq!((input_capacity(2), hidden_units(2)), (18, 18));
        assert_eq!((input_capacity(7), hidden_units(7)), (43, 48));
        assert_eq!((input_capacity(10), hidden_units(10)), (58, 48));
        // The storage is what the sizes say: 19 first-layer rows of 18 f32 (72 bytes, padded to 80),
        // 19 x 2 output weights, 18 activations and five words.
        assert_eq!(core::mem::size_of::<Rvfl<f32, 2, 18, 18>>(), 1776);
    }
}

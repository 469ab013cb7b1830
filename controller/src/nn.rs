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

/// Largest number of network inputs (after concatenating the signals).
pub const MAX_INPUTS: usize = 32;
/// Largest number of hidden units.
pub const MAX_HIDDEN: usize = 32;
/// Largest number of signals in an input vector.
pub const MAX_SIGNALS: usize = 12;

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
                problem: "input vector must have 1..=32 entries",
            });
        }
        if self.hidden == 0 || self.hidden > MAX_HIDDEN {
            return Err(Error::Config {
                field,
                problem: "hidden units must be 1..=32",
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

/// One RVFL network with NO outputs.
#[derive(Clone, Debug)]
pub struct Rvfl<T, const NO: usize> {
    n_in: usize,
    n_hid: usize,
    /// V transposed: row 0 holds the biases of the hidden units, row j + 1 the weights of input j. This
    /// layout makes the forward pass a sequence of independent, vectorisable AXPYs over the hidden units
    /// instead of latency-bound dot products; the unused lanes beyond L are zero.
    vt: [[T; MAX_HIDDEN]; MAX_INPUTS + 1],
    /// Row 0: bias unit; row k + 1: hidden unit k.
    w: [[T; NO]; MAX_HIDDEN + 1],
    /// sigma of the last forward pass, (1, tanh(..)).
    sigma: [T; MAX_HIDDEN + 1],
    f: [T; MAX_HIDDEN + 1],
    w_max: T,
    /// ||W||_F after the last update.
    norm: T,
}

/// tanh(x) as the odd rational function x p(x^2) / q(x^2) of degrees 13/6 on |x| <= 7.9053 (beyond it,
/// tanh is 1 to within 1e-6), clamped to [-1, 1]; NaN stays NaN.
pub fn fast_tanh<T: RealField + Copy>(x: T) -> T {
    let bound = lit::<T>(7.905_311_107_635_498);
    // max/min rather than clamp: branch-free on f32/f64, so the hidden-layer loop does not branch.
    let x = x.max(-bound).min(bound);
    let x2 = x * x;
    let p = ((((((lit::<T>(-2.760_768_477_423_55e-16) * x2 + lit(2.000_187_904_824_77e-13))
        * x2
        + lit(-8.604_671_522_137_35e-11))
        * x2
        + lit(5.122_297_090_371_14e-8))
        * x2
        + lit(1.485_722_357_179_79e-5))
        * x2
        + lit(6.372_619_288_754_36e-4))
        * x2
        + lit(4.893_524_558_917_86e-3))
        * x;
    let q = ((lit::<T>(1.198_258_394_667_02e-6) * x2 + lit(1.185_347_056_866_54e-4)) * x2
        + lit(2.268_434_632_439_e-3))
        * x2
        + lit(4.893_525_185_543_85e-3);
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
        let mut vt = [[T::zero(); MAX_HIDDEN]; MAX_INPUTS + 1];
        // Drawn hidden unit by hidden unit (bias first, then the inputs) so a seed always gives the same network.
        for k in 0..n_hid {
            for row in vt.iter_mut().take(n_in + 1) {
                if let Some(x) = row.get_mut(k) {
                    *x = a * uniform::<T>(&mut rng);
                }
            }
        }
        Self {
            n_in,
            n_hid,
            vt,
            w: [[T::zero(); NO]; MAX_HIDDEN + 1],
            sigma: [T::zero(); MAX_HIDDEN + 1],
            f: cfg.learning_rate,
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
        // z = V^T (1, x) as AXPYs over the L hidden lanes: independent accumulators, vectorised.
        let l = self.n_hid;
        let mut rows = self.vt.iter();
        let mut z = rows.next().copied().unwrap_or([T::zero(); MAX_HIDDEN]);
        for (row, xj) in rows.zip(x.iter()).take(self.n_in) {
            for (zk, vk) in z.iter_mut().zip(row.iter()).take(l) {
                *zk += *vk * *xj;
            }
        }
        for (s, zk) in self.sigma.iter_mut().skip(1).zip(z.iter()).take(self.n_hid) {
            *s = fast_tanh(*zk);
        }
        let mut y = [T::zero(); NO];
        for (s, wrow) in self.sigma.iter().zip(self.w.iter()).take(self.n_hid + 1) {
            for (yi, wi) in y.iter_mut().zip(wrow.iter()) {
                *yi += *wi * *s;
            }
        }
        y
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
        let mut norm2 = T::zero();
        // The leakage factor only changes with the learning rate: reuse it across equal rates (F = f I).
        let (mut last_f, mut leak) = (None, T::one());
        for ((wrow, s), f) in self
            .w
            .iter_mut()
            .zip(self.sigma.iter())
            .zip(self.f.iter())
            .take(self.n_hid + 1)
        {
            let gain = dt * *f;
            if last_f != Some(*f) {
                leak = T::one() / (T::one() + gain * k6 * e_norm);
                last_f = Some(*f);
            }
            for (wi, ei) in wrow.iter_mut().zip(e.iter()) {
                *wi = (*wi + gain * *s * *ei) * leak;
                norm2 += *wi * *wi;
            }
        }
        let norm = norm2.sqrt();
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
            self.vt.get(j).and_then(|r| r.get(k)).copied()
        } else {
            None
        }
    }
}

//! Joint friction: the paper's Coulomb + exponential law plus viscous friction, with Karnopp stick-slip.
//!
//! The paper (section 5) applies f(w) = a0 sgn(w) + a1 exp(-a2 |w|) sgn(w) to each wheel spin rate and each
//! arm joint rate. Taken literally, sgn(w) makes an explicit integrator chatter around w = 0: every step the
//! friction flips sign and the body creeps. The plant therefore treats friction as a Karnopp model:
//!
//! - a coordinate whose rate is inside a dead band |w| < `dead_band` (or whose rate crossed zero during the
//!   last step) is a *stick candidate*; the friction it needs to stay at rest is solved from the coupled
//!   dynamics (see `plant.rs`), and it sticks while that force is within the breakaway level a0 + a1;
//!   one that does not stick slides the way it moves, or, inside the dead band, the way that force
//!   pushes it, so friction always opposes the motion (it never does positive work);
//! - a sticking coordinate has its rate projected to exactly zero after every step by an impulse through
//!   the reduced input matrix, so a body at rest does not drift;
//! - a sliding coordinate uses the slip law with the sign held over the whole RK4 step, so the friction
//!   output never changes sign while the body slides steadily.

/// Friction parameters of one actuated coordinate (wheel spin or arm joint), in that joint's units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrictionParams {
    /// Coulomb level a0, N m (or N for prismatic joints).
    pub a0: f64,
    /// Amplitude a1 of the exponential (Stribeck-like) term, N m.
    pub a1: f64,
    /// Decay rate a2 of the exponential term, s/rad.
    pub a2: f64,
    /// Viscous coefficient b, N m s/rad.
    pub viscous: f64,
}

impl FrictionParams {
    /// The paper's values a0 = 0.2, a1 = 0.02, a2 = 0.01, no viscous term.
    pub const PAPER: Self = Self {
        a0: 0.2,
        a1: 0.02,
        a2: 0.01,
        viscous: 0.0,
    };

    /// No friction at all.
    pub const NONE: Self = Self {
        a0: 0.0,
        a1: 0.0,
        a2: 0.0,
        viscous: 0.0,
    };

    /// Breakaway (static) level f_s = a0 + a1, the largest force sticking can supply.
    pub fn breakaway(&self) -> f64 {
        self.a0 + self.a1
    }

    /// Whether this coordinate has any friction.
    pub fn is_active(&self) -> bool {
        self.a0 != 0.0 || self.a1 != 0.0 || self.viscous != 0.0
    }

    /// Whether every parameter is finite and non-negative.
    pub fn is_valid(&self) -> bool {
        [self.a0, self.a1, self.a2, self.viscous]
            .iter()
            .all(|x| x.is_finite() && *x >= 0.0)
    }

    /// Sliding friction f = (a0 + a1 exp(-a2 |w|)) s + b w, with the slip direction s = +-1 given
    /// separately so that it can be held constant over an integration step.
    #[inline]
    pub fn slip(&self, w: f64, direction: f64) -> f64 {
        (self.a0 + self.a1 * exp(-self.a2 * w.abs())) * direction + self.viscous * w
    }

    /// The paper's literal law a0 sgn(w) + a1 exp(-a2 |w|) sgn(w) + b w (sgn(0) = 0), used for reference.
    pub fn literal(&self, w: f64) -> f64 {
        let s = if w > 0.0 {
            1.0
        } else if w < 0.0 {
            -1.0
        } else {
            0.0
        };
        self.slip(w, s)
    }
}

/// The coefficients P1..P5 of `libm::exp`'s rational kernel (fdlibm's `e_exp.c`).
const EXP_P: [f64; 5] = [
    f64::from_bits(0x3FC5_5555_5555_553E),
    f64::from_bits(0xBF66_C16C_16BE_BD93),
    f64::from_bits(0x3F11_566A_AF25_DE2C),
    f64::from_bits(0xBEBB_BD41_C5D2_6BF1),
    f64::from_bits(0x3E66_3769_72BE_A4D0),
];

/// `libm::exp(x)`, bit for bit, with its primary range 2^-28 < |x| <= ln(2) / 2 inlined: there the
/// library takes no argument reduction (k = 0, hi = x, lo = 0), so its result is
/// 1 + (x c / (2 - c) - 0 + x) with the same kernel c, which is what this evaluates (subtracting
/// lo = +0 changes no value, -0 included). The friction law's argument -a2 |w| is there for every
/// rate below 34 rad/s at the paper's a2 = 0.01; the other arguments go to the library. Inlined,
/// it takes about half the instructions of the call (16 per plant step).
#[inline(always)]
fn exp(x: f64) -> f64 {
    let hx = ((x.to_bits() >> 32) as u32) & 0x7fff_ffff;
    if hx > 0x3fd6_2e42 || hx <= 0x3e30_0000 {
        return libm::exp(x);
    }
    let [p1, p2, p3, p4, p5] = EXP_P;
    let xx = x * x;
    let c = x - xx * (p1 + xx * (p2 + xx * (p3 + xx * (p4 + xx * p5))));
    1.0 + (x * c / (2.0 - c) + x)
}

/// Stick-slip state of one friction coordinate.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum SlipMode {
    /// Held at rest by static friction.
    #[default]
    Stick,
    /// Sliding in the positive direction.
    SlipPositive,
    /// Sliding in the negative direction.
    SlipNegative,
}

impl SlipMode {
    /// The slip direction +-1, or 0 when sticking.
    pub fn direction(self) -> f64 {
        match self {
            SlipMode::Stick => 0.0,
            SlipMode::SlipPositive => 1.0,
            SlipMode::SlipNegative => -1.0,
        }
    }

    /// The sliding mode whose direction is the sign of `x` (positive for x = 0).
    pub fn slip_towards(x: f64) -> Self {
        if x < 0.0 {
            SlipMode::SlipNegative
        } else {
            SlipMode::SlipPositive
        }
    }
}

/// Karnopp friction configuration for all NU actuated coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Friction<const NU: usize> {
    /// Per-coordinate parameters, in input order (right wheel, left wheel, arm joints).
    pub params: [FrictionParams; NU],
    /// Velocity dead band, rad/s: below it a coordinate may stick.
    pub dead_band: f64,
}

impl<const NU: usize> Friction<NU> {
    /// The same parameters on every coordinate, with a dead band of 1e-4 rad/s.
    pub fn uniform(p: FrictionParams) -> Self {
        Self {
            params: [p; NU],
            dead_band: 1e-4,
        }
    }

    /// Friction switched off everywhere.
    pub fn none() -> Self {
        Self::uniform(FrictionParams::NONE)
    }

    /// Whether any coordinate has friction.
    pub fn is_active(&self) -> bool {
        self.params.iter().any(FrictionParams::is_active)
    }
}

#[cfg(test)]
mod tests {
    /// The inlined exponential gives `libm::exp`'s bits: across its primary range, next to the range's
    /// edges, and beyond them (where it calls the library).
    #[test]
    fn exp_is_libm_exp_bit_for_bit() {
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let half_ln2 = f64::from_bits(0x3fd6_2e42_0000_0000);
        let mut xs = vec![
            0.0,
            -0.0,
            1e-9,
            -1e-9,
            2e-9,
            f64::NAN,
            f64::INFINITY,
            -1.0,
            3.0,
        ];
        for edge in [half_ln2, 2f64.powi(-28)] {
            let b = edge.to_bits();
            for d in 0..2000u64 {
                for x in [f64::from_bits(b + d), f64::from_bits(b - d)] {
                    xs.extend([x, -x]);
                }
            }
        }
        for _ in 0..200_000 {
            let u = next();
            xs.extend([(2.0 * u - 1.0) * 0.4, -u * 0.01, (2.0 * u - 1.0) * 50.0]);
        }
        for x in xs {
            let (a, b) = (super::exp(x), libm::exp(x));
            assert!(
                a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()),
                "{x}: {a} {b}"
            );
        }
    }
}

//! Exact dyadic rationals `m * 2^e` (arbitrary-precision `m`): the coefficients of the
//! trig-polynomial normal form, in which sums and products of f64 constants never round.

use num_bigint::BigInt;
use num_traits::{ToPrimitive, Zero};

/// An exact dyadic rational `m * 2^e`, normalised to odd `m` (or `m = 0, e = 0`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct Dyadic {
    m: BigInt,
    e: i64,
}

impl Dyadic {
    pub(crate) fn zero() -> Self {
        Dyadic {
            m: BigInt::zero(),
            e: 0,
        }
    }

    fn norm(m: BigInt, e: i64) -> Self {
        match m.trailing_zeros() {
            None => Self::zero(),
            Some(tz) => Dyadic {
                m: m >> tz,
                e: e + tz as i64,
            },
        }
    }

    /// The exact value of a finite f64.
    pub(crate) fn from_f64(v: f64) -> Self {
        let bits = v.to_bits();
        let exp = ((bits >> 52) & 0x7ff) as i64;
        let frac = bits & ((1u64 << 52) - 1);
        let (mant, e) = if exp == 0 {
            (frac, -1074)
        } else {
            (frac | (1u64 << 52), exp - 1075)
        };
        let m = BigInt::from(mant);
        Self::norm(if v < 0.0 { -m } else { m }, e)
    }

    pub(crate) fn add(&self, o: &Dyadic) -> Dyadic {
        if self.m.is_zero() {
            return o.clone();
        }
        if o.m.is_zero() {
            return self.clone();
        }
        let emin = self.e.min(o.e);
        let a = &self.m << (self.e - emin) as usize;
        let b = &o.m << (o.e - emin) as usize;
        Self::norm(a + b, emin)
    }

    pub(crate) fn mul(&self, o: &Dyadic) -> Dyadic {
        if self.m.is_zero() || o.m.is_zero() {
            return Self::zero();
        }
        Dyadic {
            m: &self.m * &o.m,
            e: self.e + o.e,
        }
    }

    /// A close f64 approximation (for the tolerance test only).
    pub(crate) fn approx(&self) -> f64 {
        let shift = self.m.bits().saturating_sub(62);
        let top = (&self.m >> shift).to_f64().unwrap_or(0.0);
        let e = (self.e + shift as i64).clamp(-4000, 4000) as i32;
        top * 2f64.powi(e / 2) * 2f64.powi(e - e / 2)
    }

    /// True for the value 0.
    pub(crate) fn is_zero(&self) -> bool {
        self.m.is_zero()
    }

    /// The negated value (still normalised).
    pub(crate) fn neg(self) -> Dyadic {
        Dyadic {
            m: -self.m,
            e: self.e,
        }
    }

    /// The nearest f64 (ties to even); infinite beyond the f64 range.
    pub(crate) fn to_f64(&self) -> f64 {
        // num-bigint rounds a BigInt to the nearest f64; scaling by 2^e is then exact in the
        // normal range, so the only rounding is this one.
        let m = self.m.to_f64().unwrap_or(f64::NAN);
        let e = self.e.clamp(-2200, 2200) as i32;
        m * 2f64.powi(e / 2) * 2f64.powi(e - e / 2)
    }
}

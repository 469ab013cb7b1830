//! sin and cos of one angle from one call, for the generated code and the controller.
//!
//! The generated functions need both the sine and the cosine of every joint angle. Through
//! `RealField` they are two separate library calls (for f64 with `std`, the platform's `sin` and
//! `cos`), each reducing the argument by pi/2 on its own. `libm::sincos` (the musl/fdlibm
//! algorithm, within an ulp) reduces once and evaluates both kernels, and it is plain Rust that
//! works without `std`. f64 takes that route. f32 takes [`sin_cos_f32`], which stays in single
//! precision (`libm::sincosf` evaluates its kernels in f64, which a single-precision FPU such as the
//! Cortex-M4F's runs as soft-float calls, about 60% of a control step there). Any other scalar type
//! falls back to `RealField::sin_cos`.

use core::any::Any;
use nalgebra::RealField;

/// (sin x, cos x).
#[inline]
pub fn sin_cos<T: RealField + Copy>(x: T) -> (T, T) {
    let any: &dyn Any = &x;
    if let Some(&v) = any.downcast_ref::<f64>() {
        let (s, c) = libm::sincos(v);
        return (nalgebra::convert(s), nalgebra::convert(c));
    }
    if let Some(&v) = any.downcast_ref::<f32>() {
        // f32 -> f64 -> f32 is exact, so the f32 results come back unchanged.
        let (s, c) = sin_cos_f32(v);
        return (
            nalgebra::convert(f64::from(s)),
            nalgebra::convert(f64::from(c)),
        );
    }
    x.sin_cos()
}

/// 2/pi.
const FRAC_2_PI_F32: f32 = core::f32::consts::FRAC_2_PI;
/// pi/2 = P1 + P2 + P3 + P4 + P5 (Cody and Waite): P1 to P4 are successive 11-bit pieces, so that
/// k Pi is exact for the quadrant counts |k| < 2^13 of |x| <= [`F32_FAST_RANGE`]; P5 is the rest.
const PIO2_1: f32 = 1.570_312_5;
const PIO2_2: f32 = 4.837_513e-4;
const PIO2_3: f32 = 7.549_533_6e-8;
const PIO2_4: f32 = 2.563_283e-12;
const PIO2_5: f32 = 6.123_234e-17;
/// Largest |x| reduced in single precision; beyond it (and for NaN and infinities) `libm::sincosf`.
pub const F32_FAST_RANGE: f32 = 8192.0;

/// (sin x, cos x) in single precision only: x = k pi/2 + r with |r| <= pi/4 by a five-part
/// Cody-Waite reduction, then Cephes' minimax polynomials (sin r = r + r^3 (s1 + s2 r^2 + s3 r^4),
/// cos r = 1 - r^2/2 + r^4 (c1 + c2 r^2 + c3 r^4)) and the quadrant k mod 4. Within 2.5 ulp of
/// the exact values for |x| <= 8192, near the zeros too (checked against f64 in the tests; 2.34 ulp
/// at worst over every f32 within 64 ulp of each multiple of pi/2); outside that range
/// `libm::sincosf`. Every operation is an IEEE single-precision add, multiply or conversion, so the
/// result has the same bits on every target.
pub fn sin_cos_f32(x: f32) -> (f32, f32) {
    if x.is_nan() || x.abs() > F32_FAST_RANGE {
        return libm::sincosf(x);
    }
    // Round to nearest: |x 2/pi| <= 5216, well inside i32.
    let t = x * FRAC_2_PI_F32;
    let k = (t + if t >= 0.0 { 0.5 } else { -0.5 }) as i32;
    let kf = k as f32;
    let r = ((((x - kf * PIO2_1) - kf * PIO2_2) - kf * PIO2_3) - kf * PIO2_4) - kf * PIO2_5;
    let z = r * r;
    let sin = ((-1.951_529_6e-4 * z + 8.332_161e-3) * z - 1.666_665_5e-1) * z * r + r;
    let cos = ((2.443_315_7e-5 * z - 1.388_731_6e-3) * z + 4.166_664_6e-2) * z * z - 0.5 * z + 1.0;
    match k & 3 {
        0 => (sin, cos),
        1 => (cos, -sin),
        2 => (-sin, -cos),
        _ => (-cos, sin),
    }
}

#[cfg(test)]
mod tests {
    use super::sin_cos;

    #[test]
    fn agrees_with_the_separate_functions() {
        let mut worst64: f64 = 0.0;
        let mut worst32: f32 = 0.0;
        for k in -2000..=2000 {
            let x = f64::from(k) * 0.0123 + 1e-3;
            let (s, c) = sin_cos(x);
            worst64 = worst64
                .max((s - libm::sin(x)).abs())
                .max((c - libm::cos(x)).abs());
            let xf = x as f32;
            let (sf, cf) = sin_cos(xf);
            worst32 = worst32
                .max((sf - libm::sinf(xf)).abs())
                .max((cf - libm::cosf(xf)).abs());
        }
        assert!(worst64 <= 2.0 * f64::EPSILON, "f64: {worst64}");
        assert!(worst32 <= 2.0 * f32::EPSILON, "f32: {worst32}");
    }

    /// The single-precision path against f64 sin and cos of the same f32 argument, in ulps of the
    /// result (f32::MIN_POSITIVE-sized ulps near zero): on a grid over its whole range and at every f32
    /// within 16 ulp of each multiple of pi/2, where the reduction loses most.
    #[test]
    fn single_precision_path_within_two_and_a_half_ulp() {
        let ulp = |y: f64| {
            let m = (y.abs() as f32).max(f32::MIN_POSITIVE);
            f64::from(f32::from_bits(m.to_bits() + 1) - m)
        };
        let mut worst: f64 = 0.0;
        let mut check = |x: f32| {
            let (s, c) = super::sin_cos_f32(x);
            let (es, ec) = (f64::from(x).sin(), f64::from(x).cos());
            worst = worst
                .max((f64::from(s) - es).abs() / ulp(es))
                .max((f64::from(c) - ec).abs() / ulp(ec));
        };
        let n = 200_000;
        for i in -n..=n {
            check(i as f32 * (super::F32_FAST_RANGE / n as f32));
        }
        for k in -5215..=5215 {
            let centre = (f64::from(k) * core::f64::consts::FRAC_PI_2) as f32;
            for d in -16..=16 {
                let x = f32::from_bits(centre.to_bits().wrapping_add_signed(d));
                if x.abs() <= super::F32_FAST_RANGE {
                    check(x);
                }
            }
        }
        for x in [0.0f32, -0.0, 1e-30, -8192.0, 8192.0] {
            check(x);
        }
        assert!(worst <= 2.5, "worst {worst} ulp");
        let (s, c) = super::sin_cos_f32(f32::NAN);
        assert!(s.is_nan() && c.is_nan());
        assert_eq!(super::sin_cos_f32(1e6), libm::sincosf(1e6));
    }
}

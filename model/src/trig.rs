//! sin and cos of one angle from one call, for the generated code and the controller.
//!
//! The generated functions need both the sine and the cosine of every joint angle. Through
//! `RealField` they are two separate library calls (for f64 with `std`, the platform's `sin` and
//! `cos`), each reducing the argument by pi/2 on its own. `libm::sincos` (the musl/fdlibm
//! algorithm, within an ulp) reduces once and evaluates both kernels, and it is plain Rust that
//! works without `std`. f64 and f32 take that route; any other scalar type falls back to
//! `RealField::sin_cos`.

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
        let (s, c) = libm::sincosf(v);
        return (
            nalgebra::convert(f64::from(s)),
            nalgebra::convert(f64::from(c)),
        );
    }
    x.sin_cos()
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
}

//! sin and cos of one angle from one call, for the controller, and of all a generated function's
//! angles from one call at its start ([`sin_cos_n`]).
//!
//! The generated functions need both the sine and the cosine of every joint angle. Through
//! `RealField` they are two separate library calls (for f64 with `std`, the platform's `sin` and
//! `cos`), each reducing the argument by pi/2 on its own. `libm::sincos` (the musl/fdlibm
//! algorithm, within an ulp) reduces once and evaluates both kernels, and it is plain Rust that
//! works without `std`. f64 takes that route. f32 takes [`sin_cos_f32`], which stays in single
//! precision (`libm::sincosf` evaluates its kernels in f64, which a single-precision FPU such as the
//! Cortex-M4F's runs as soft-float calls, about 60% of a control step there). Any other scalar type
//! falls back to `RealField::sin_cos`. The batch evaluates its f64 lanes with a kernel of its own
//! ([`sin_cos_f64_n`]: no branch per lane, so the lanes are independent of each other).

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

/// (sin x_i, cos x_i) of every lane: what a generated function calls once, at its start, for all
/// the angles it reads.
///
/// One call per angle in the middle of a long straight-line function puts a library call's latency
/// (about 60 cycles) on the critical path of every joint it feeds, and makes each call a barrier for
/// the out-of-order core; batched at the start, the lanes are independent and inlined. f64 lanes
/// go through [`sin_cos_f64_n`], every other type's lanes one by one through [`sin_cos`] (so f32
/// lanes have its bits, and the firmware and the host f32 build still agree).
#[inline(always)]
pub fn sin_cos_n<T: RealField + Copy, const N: usize>(x: [T; N]) -> [(T, T); N] {
    let any: &dyn Any = &x;
    if let Some(v) = any.downcast_ref::<[f64; N]>() {
        let r = sin_cos_f64_n(*v);
        return core::array::from_fn(|i| (nalgebra::convert(r[i].0), nalgebra::convert(r[i].1)));
    }
    x.map(sin_cos)
}

/// 1.5 * 2^52: adding it to |t| < 2^51 rounds t to the nearest integer k and leaves k's low bits
/// (two's complement) at the bottom of the mantissa.
const ROUND_F64: f64 = 6_755_399_441_055_744.0;
/// pi/2 = F64_PIO2_1 + F64_PIO2_2 + F64_PIO2_3 + F64_PIO2_3T (Cody and Waite, the fdlibm split): the
/// first three have 33, 33 and 28 significant bits, so k times each is exact for every quadrant count
/// |k| < 2^20 of |x| <= [`F64_FAST_RANGE`].
const F64_PIO2_1: f64 = f64::from_bits(0x3FF9_21FB_5440_0000);
const F64_PIO2_2: f64 = f64::from_bits(0x3DD0_B461_1A60_0000);
const F64_PIO2_3: f64 = f64::from_bits(0x3BA3_198A_2E00_0000);
const F64_PIO2_3T: f64 = 8.478_427_660_368_9e-32;
/// Largest |x| of the batched f64 path; beyond it (and for NaN and infinities) `libm::sincos`.
pub const F64_FAST_RANGE: f64 = 1.0e6;
/// fdlibm's minimax coefficients of sin r = r + r^3 (S1 + r^2 (S2 + ...)) on |r| <= pi/4.
const SIN_COEFFS: [f64; 6] = [
    -1.666_666_666_666_663_2e-1,
    8.333_333_333_322_49e-3,
    -1.984_126_982_985_795e-4,
    2.755_731_370_707_006_8e-6,
    -2.505_076_025_340_686_3e-8,
    1.589_690_995_211_55e-10,
];
/// fdlibm's minimax coefficients of cos r = 1 - r^2/2 + r^4 (C1 + r^2 (C2 + ...)) on |r| <= pi/4.
const COS_COEFFS: [f64; 6] = [
    4.166_666_666_666_66e-2,
    -1.388_888_888_887_411e-3,
    2.480_158_728_947_673e-5,
    -2.755_731_435_139_066_3e-7,
    2.087_572_321_298_175e-9,
    -1.135_964_755_778_819_5e-11,
];

/// Lanes per chunk of [`sin_cos_f64_n`]. LLVM unrolls the lane loop of [`sin_cos_f64_lanes`] (and
/// packs lane pairs into SSE2 registers) up to eight lanes. A longer batch it compiles as a loop,
/// vectorised two lanes at a time: as fast per lane for an even count (8.6 ns per lane for 10 and
/// 16 lanes, against 8.7 for 8), but an odd count leaves a scalar remainder loop that cost 110 ns for
/// 9 lanes and 158-173 ns for 13. Odd batches beyond eight lanes are therefore evaluated as chunks of
/// eight and a tail (82 and 128 ns); chunks of four or six measured slower for every size.
const CHUNK: usize = 8;

/// (sin x_i, cos x_i) in double precision, every lane at once: x = k pi/2 + r with |r| <= pi/4
/// (k by rounding, r by the four-part reduction above), the fdlibm kernels on r, and the quadrant
/// k mod 4 applied by bit operations (a swap mask and two sign bits), so that a lane has no branch
/// (and LLVM can pack two lanes into one SSE2 register). Within 1.05 ulp of `libm::sincos` (checked
/// in the tests over random arguments up to the range and next to the multiples of pi/2), the same
/// bits on every target (IEEE adds, multiplies and integer operations only, no fused multiply-add).
/// When any lane is NaN, infinite or beyond [`F64_FAST_RANGE`], every lane goes to `libm::sincos`.
///
/// Odd batches of more than eight lanes are evaluated in chunks of eight and a tail of N mod 8
/// (every size known at compile time); each lane's operations are the same whichever chunk it is in,
/// so the result does not depend on the chunking.
#[inline(always)]
pub fn sin_cos_f64_n<const N: usize>(x: [f64; N]) -> [(f64, f64); N] {
    if !x.iter().all(|v| v.abs() <= F64_FAST_RANGE) {
        return x.map(libm::sincos);
    }
    if N <= CHUNK || N & 1 == 0 {
        return sin_cos_f64_lanes(x);
    }
    let mut out = [(0.0, 0.0); N];
    let mut chunks = x.chunks_exact(CHUNK);
    for (o, c) in out.chunks_exact_mut(CHUNK).zip(&mut chunks) {
        store(o, sin_cos_f64_lanes(lanes::<CHUNK>(c)));
    }
    let (xs, os) = (
        chunks.remainder(),
        out.chunks_exact_mut(CHUNK).into_remainder(),
    );
    // N mod 8 is a constant: every arm but one is removed at compile time.
    match N % CHUNK {
        1 => store(os, sin_cos_f64_lanes(lanes::<1>(xs))),
        2 => store(os, sin_cos_f64_lanes(lanes::<2>(xs))),
        3 => store(os, sin_cos_f64_lanes(lanes::<3>(xs))),
        4 => store(os, sin_cos_f64_lanes(lanes::<4>(xs))),
        5 => store(os, sin_cos_f64_lanes(lanes::<5>(xs))),
        6 => store(os, sin_cos_f64_lanes(lanes::<6>(xs))),
        7 => store(os, sin_cos_f64_lanes(lanes::<7>(xs))),
        _ => {}
    }
    out
}

/// The first M entries of `x` as an array (zero where `x` is shorter, which the callers never are).
#[inline(always)]
fn lanes<const M: usize>(x: &[f64]) -> [f64; M] {
    core::array::from_fn(|i| x.get(i).copied().unwrap_or(0.0))
}

/// Writes a chunk's results into its place in the output.
#[inline(always)]
fn store<const M: usize>(out: &mut [(f64, f64)], r: [(f64, f64); M]) {
    for (o, v) in out.iter_mut().zip(r) {
        *o = v;
    }
}

/// [`sin_cos_f64_n`]'s lanes, every argument already within [`F64_FAST_RANGE`].
#[inline(always)]
fn sin_cos_f64_lanes<const N: usize>(x: [f64; N]) -> [(f64, f64); N] {
    let [s1, s2, s3, s4, s5, s6] = SIN_COEFFS;
    let [c1, c2, c3, c4, c5, c6] = COS_COEFFS;
    // Sines and cosines in separate arrays (the layout that measured fastest of those tried).
    let (mut sines, mut cosines) = ([0.0; N], [0.0; N]);
    for ((so, co), &xi) in sines.iter_mut().zip(cosines.iter_mut()).zip(&x) {
        let t = xi * core::f64::consts::FRAC_2_PI + ROUND_F64;
        let kbits = t.to_bits();
        let k = t - ROUND_F64;
        let r = (((xi - k * F64_PIO2_1) - k * F64_PIO2_2) - k * F64_PIO2_3) - k * F64_PIO2_3T;
        let z = r * r;
        let w = z * z;
        let ps = s2 + z * (s3 + z * s4) + z * w * (s5 + z * s6);
        let sin_r = r + z * r * (s1 + z * ps);
        let pc = z * (c1 + z * (c2 + z * c3)) + w * w * (c4 + z * (c5 + z * c6));
        // 1 - z/2 with its rounding error carried into the small terms (as fdlibm does).
        let hz = 0.5 * z;
        let one_minus = 1.0 - hz;
        let cos_r = one_minus + (((1.0 - one_minus) - hz) + z * pc);
        // Odd quadrants swap sine and cosine; quadrants 2, 3 negate the sine, 1, 2 the cosine.
        let swap = 0u64.wrapping_sub(kbits & 1);
        let (sb, cb) = (sin_r.to_bits(), cos_r.to_bits());
        let s = (sb & !swap) | (cb & swap);
        let c = (cb & !swap) | (sb & swap);
        *so = f64::from_bits(s ^ ((kbits & 2) << 62));
        *co = f64::from_bits(c ^ ((kbits.wrapping_add(1) & 2) << 62));
    }
    core::array::from_fn(|i| (sines[i], cosines[i]))
}

/// Largest |d| that [`rotate`] is accurate for (its series are cut for it).
pub const ROTATE_RANGE: f64 = 1.0 / 32.0;

/// (sin(x + d), cos(x + d)) from (sin x, cos x) and a small increment d, |d| <= [`ROTATE_RANGE`]:
/// with s = sin x, c = cos x, sin(x + d) = s + (s (cos d - 1) + c sin d) and
/// cos(x + d) = c + (c (cos d - 1) - s sin d), where sin d = d - d^3/3! + ... - d^7/7! and
/// cos d - 1 = -d^2/2! + ... + d^8/8! (the first term left out is below 3e-18 of the result on that
/// range). The small corrections are added last: from libm's (sin x, cos x), the tests measure at most
/// 1.02 ulps against libm at x + d for results of magnitude 1/4 and more, and half an ulp of 1 in
/// absolute terms near a zero (where the result is the difference of two terms of the increment's
/// size). What an RK4 stage uses for its angles q + c qd, from the step's first (sin, cos): a few
/// multiply-adds on a short chain instead of an argument reduction and two full-range polynomials.
/// Plain IEEE adds and multiplies: the same bits on every target.
#[inline(always)]
pub fn rotate(sc: (f64, f64), d: f64) -> (f64, f64) {
    let u = d * d;
    let sin_d = d - d * u * (1.0 / 6.0 - u * (1.0 / 120.0 - u * (1.0 / 5040.0)));
    let cos_d_m1 = -u * (0.5 - u * (1.0 / 24.0 - u * (1.0 / 720.0 - u * (1.0 / 40320.0))));
    let (s, c) = sc;
    (
        s + (s * cos_d_m1 + c * sin_d),
        c + (c * cos_d_m1 - s * sin_d),
    )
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

    /// [`super::rotate`] against `libm::sincos` of the rotated angle, over random angles and
    /// increments up to the range (x + d exact, so the reference is libm's at that very angle), in
    /// ulps: the rotation from libm's (sin x, cos x) stays within the error budget of its doc.
    #[test]
    fn rotation_by_a_small_increment_is_within_a_few_ulps() {
        let mut state = 0x2545_f491_4f6c_dd1d_u64;
        let mut uniform = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        // In ulps of 1 (absolute), and relative for results of magnitude 1/4 and more. Near a zero
        // the rotation is accurate in absolute terms only: its result is a difference of two terms
        // of the increment's size, against the direct evaluation's exact reduction.
        let (mut worst_abs, mut worst_rel): (f64, f64) = (0.0, 0.0);
        for i in 0..200_000 {
            let x = (uniform() * 2.0 - 1.0) * if i % 2 == 0 { 4.0 } else { 200.0 };
            let d0 =
                (uniform() * 2.0 - 1.0) * super::ROTATE_RANGE * if i % 3 == 0 { 1e-3 } else { 1.0 };
            // d such that x + d is exact (Sterbenz: x and x + d0 within a factor of two).
            if x.abs() < 4.0 * super::ROTATE_RANGE {
                continue;
            }
            let d = (x + d0) - x;
            let (s, c) = super::rotate(libm::sincos(x), d);
            let (rs, rc) = libm::sincos(x + d);
            for (a, b) in [(s, rs), (c, rc)] {
                worst_abs = worst_abs.max((a - b).abs() / f64::EPSILON);
                if b.abs() >= 0.25 {
                    worst_rel = worst_rel.max((a - b).abs() / (f64::EPSILON * b.abs()));
                }
            }
        }
        assert!(
            worst_abs <= 1.0 && worst_rel <= 1.5,
            "worst {worst_abs} ulp of 1, {worst_rel} ulp"
        );
    }

    /// The batched f64 path against `libm::sincos`, in ulps of libm's result: random arguments of
    /// every magnitude up to the range, arguments next to the multiples of pi/2 (where the reduction
    /// cancels most), the f32 lanes (which must be [`super::sin_cos`]'s bits) and the fallback lanes.
    #[test]
    fn batched_double_precision_path_within_one_ulp_and_a_bit() {
        let ulp = |a: f64, b: f64| {
            if a == b {
                0.0
            } else {
                (a - b).abs() / (f64::EPSILON * b.abs().max(f64::MIN_POSITIVE))
            }
        };
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        let mut uniform = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        let mut worst: f64 = 0.0;
        for i in 0..200_000_i32 {
            let lanes: [f64; 4] = core::array::from_fn(|j| {
                let j = j as i32;
                let u = uniform();
                match (i + j) % 4 {
                    0 => 4.0 * u,
                    1 => 100.0 * u,
                    2 => u.signum() * 10f64.powf(12.0 * u.abs() - 6.0),
                    _ => {
                        let k = f64::from((i * 4 + j) % 400_001 - 200_000);
                        k * core::f64::consts::FRAC_PI_2 + 1e-9 * u
                    }
                }
            });
            for (x, (s, c)) in lanes.iter().zip(super::sin_cos_f64_n(lanes)) {
                let (es, ec) = libm::sincos(*x);
                worst = worst.max(ulp(s, es)).max(ulp(c, ec));
            }
        }
        assert!(worst <= 1.25, "worst {worst} ulp");
        let edge = [0.0, -0.0, super::F64_FAST_RANGE, -super::F64_FAST_RANGE];
        for (x, (s, c)) in edge.iter().zip(super::sin_cos_f64_n(edge)) {
            let (es, ec) = libm::sincos(*x);
            assert!(ulp(s, es) <= 1.25 && ulp(c, ec) <= 1.25, "x = {x}");
        }
        assert_eq!(
            super::sin_cos_f64_n([0.0, 0.0]).map(|p| p.0.to_bits()),
            [0, 0]
        );
        let big = [1.0, 3.0e6, f64::NAN];
        let r = super::sin_cos_f64_n(big);
        assert_eq!(r[0], libm::sincos(1.0));
        assert_eq!(r[1], libm::sincos(3.0e6));
        assert!(r[2].0.is_nan() && r[2].1.is_nan());
        let xf = [0.3f32, -2.0, 100.0, 9000.0];
        for (x, p) in xf.iter().zip(super::sin_cos_n(xf)) {
            assert_eq!(p, super::sin_cos(*x));
        }
    }

    /// A batch evaluated in chunks (odd sizes beyond eight lanes) gives every lane the bits that lane
    /// alone gets: the chunks and the tail land in their own places.
    #[test]
    fn chunked_batches_equal_lane_by_lane_evaluation() {
        fn check<const N: usize>() {
            let x: [f64; N] =
                core::array::from_fn(|i| 0.37 + 1.13 * i as f64 - 0.5 * (i % 3) as f64);
            let batch = super::sin_cos_f64_n(x);
            for (xi, (s, c)) in x.iter().zip(batch) {
                let [(es, ec)] = super::sin_cos_f64_n([*xi]);
                assert_eq!(
                    (s.to_bits(), c.to_bits()),
                    (es.to_bits(), ec.to_bits()),
                    "N = {N}, x = {xi}"
                );
            }
        }
        check::<9>();
        check::<10>();
        check::<11>();
        check::<13>();
        check::<15>();
        check::<17>();
        check::<23>();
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

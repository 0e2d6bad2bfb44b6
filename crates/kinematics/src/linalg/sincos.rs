//! Sines and cosines of joint angles for the hot loop: the numbers of `f64::sin_cos` to within
//! `2^-52` (an ulp of 1, what matters for the entries of a rotation), written so the compiler
//! evaluates a whole chunk of angles in SIMD with no call into libm (whose calls would be a large
//! share of a differential step).
//!
//! The method is fdlibm's (Sun Microsystems, also FreeBSD's and musl's libm): `x = k pi/2 + r`
//! with `k` the nearest integer and `r` in `[-pi/4, pi/4]`, by Cody and Waite's three-part
//! `pi/2` (each part 33 bits, so `k` times a part is exact for `|k| < 2^20`); then the kernels
//! `__kernel_sin` and `__kernel_cos` (minimax polynomials, error below one ulp) and the quadrant
//! `k mod 4`. Angles beyond [`LIMIT`] and non-finite ones take `f64::sin_cos`.

/// Largest `|x|` this evaluates itself; beyond, `f64::sin_cos`. Far inside the range where
/// the three-part reduction is exact (`|k| < 2^20`, `|x| < 1.6e6`).
const LIMIT: f64 = 1.0e5;

/// `2 / pi`.
const TWO_OVER_PI: f64 = std::f64::consts::FRAC_2_PI;
/// Adding and subtracting it rounds a number below 2^51 to the nearest integer.
const ROUND: f64 = 6_755_399_441_055_744.0; // 1.5 * 2^52
// Bit patterns, as fdlibm gives them next to the decimals (checked against the decimals in
// the tests). pi/2 in three 33-bit parts (fdlibm's pio2_1, pio2_2, pio2_3) and what is left
// (pio2_3t).
const PIO2_1: f64 = f64::from_bits(0x3FF921FB54400000);
const PIO2_2: f64 = f64::from_bits(0x3DD0B4611A600000);
const PIO2_3: f64 = f64::from_bits(0x3BA3198A2E000000);
const PIO2_3T: f64 = f64::from_bits(0x397B839A252049C1);
// fdlibm __kernel_sin.
const S1: f64 = f64::from_bits(0xBFC5555555555549);
const S2: f64 = f64::from_bits(0x3F8111111110F8A6);
const S3: f64 = f64::from_bits(0xBF2A01A019C161D5);
const S4: f64 = f64::from_bits(0x3EC71DE357B1FE7D);
const S5: f64 = f64::from_bits(0xBE5AE5E68A2B9CEB);
const S6: f64 = f64::from_bits(0x3DE5D93A5ACFD57C);
// fdlibm __kernel_cos.
const C1: f64 = f64::from_bits(0x3FA555555555554C);
const C2: f64 = f64::from_bits(0xBF56C16C16C15177);
const C3: f64 = f64::from_bits(0x3EFA01A019CB1590);
const C4: f64 = f64::from_bits(0xBE927E4F809C52AD);
const C5: f64 = f64::from_bits(0x3E21EE9EBDB4B1C4);
const C6: f64 = f64::from_bits(0xBDA8FAE9BE8838D4);

/// The nearest integer to `x` (ties to even), for `|x| < 2^51`.
#[inline(always)]
fn round(x: f64) -> f64 {
    (x + ROUND) - ROUND
}

/// `(sin x, cos x)` for `|x| <= LIMIT`, branch-free.
#[inline(always)]
fn reduced(x: f64) -> (f64, f64) {
    let k = round(x * TWO_OVER_PI);
    // x - k pi/2: the first two products are exact and the first difference is exact
    // (Sterbenz); the tail of pi/2 beyond the three parts adds |k| 8.5e-32 at most.
    let r = ((x - k * PIO2_1) - k * PIO2_2) - (k * PIO2_3 + k * PIO2_3T);
    let z = r * r;
    let w = z * z;
    // __kernel_sin(r, 0, 0).
    let p = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    let sin = r + (z * r) * (S1 + z * p);
    // __kernel_cos(r, 0).
    let q = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    let hz = 0.5 * z;
    let one_minus_hz = 1.0 - hz;
    let cos = one_minus_hz + (((1.0 - one_minus_hz) - hz) + z * q);
    // The quadrant n = k mod 4 as the bits b1 + 2 b2, in floating point so it vectorises:
    // floor(k / 4) = round(k / 4 - 3/8), and the like for b2 (no ties: exact).
    let n = k - 4.0 * round(0.25 * k - 0.375);
    let b2 = round(0.5 * n - 0.25);
    let b1 = n - 2.0 * b2;
    // Odd quadrants swap sine and cosine; each product below is exact (a factor is 0 or 1).
    let (s, c) = (sin * (1.0 - b1) + cos * b1, cos * (1.0 - b1) + sin * b1);
    // sin: - in quadrants 2, 3; cos: - in quadrants 1, 2.
    let sin_sign = 1.0 - 2.0 * b2;
    let cos_sign = 1.0 - 2.0 * (b1 + b2 - 2.0 * b1 * b2);
    (s * sin_sign, c * cos_sign)
}

/// `(sin x, cos x)` of every entry of `x`, into `out`.
#[inline(always)]
pub(crate) fn sin_cos_all<const N: usize>(x: &[f64; N], out: &mut [(f64, f64); N]) {
    if x.iter().all(|x| x.abs() <= LIMIT) {
        for (o, &x) in out.iter_mut().zip(x) {
            *o = reduced(x);
        }
    } else {
        for (o, &x) in out.iter_mut().zip(x) {
            *o = x.sin_cos();
        }
    }
}

#[cfg(test)]
mod tests {
    use super as sincos;

    /// Distance in units of `2^-53` (half an ulp of 1): the accuracy that matters for entries of
    /// a rotation matrix.
    fn error(got: f64, want: f64) -> f64 {
        (got - want).abs() / f64::EPSILON * 2.0
    }

    #[test]
    fn the_constants_are_fdlibms() {
        let decimals = [
            (sincos::PIO2_1, "1.57079632673412561417e+00"),
            (sincos::PIO2_2, "6.07710050630396597660e-11"),
            (sincos::PIO2_3, "2.02226624871116645580e-21"),
            (sincos::PIO2_3T, "8.47842766036889956997e-32"),
            (sincos::S1, "-1.66666666666666324348e-01"),
            (sincos::S2, "8.33333333332248946124e-03"),
            (sincos::S3, "-1.98412698298579493134e-04"),
            (sincos::S4, "2.75573137070700676789e-06"),
            (sincos::S5, "-2.50507602534068634195e-08"),
            (sincos::S6, "1.58969099521155010221e-10"),
            (sincos::C1, "4.16666666666666019037e-02"),
            (sincos::C2, "-1.38888888888741095749e-03"),
            (sincos::C3, "2.48015872894767294178e-05"),
            (sincos::C4, "-2.75573143513906633035e-07"),
            (sincos::C5, "2.08757232129817482790e-09"),
            (sincos::C6, "-1.13596475577881948265e-11"),
        ];
        for (value, text) in decimals {
            assert_eq!(value, text.parse::<f64>().unwrap(), "{text}");
        }
    }

    #[test]
    fn sines_and_cosines_agree_with_libm_to_an_ulp() {
        let mut rng = coop_testkit::SplitMix64::new(0x2545_F491_4F6C_DD1D);
        let mut next = || rng.next_f64();
        let mut angles: Vec<f64> = (0..200_000).map(|_| (next() - 0.5) * 20.0).collect();
        angles.extend((0..20_000).map(|_| (next() - 0.5) * 2.0 * sincos::LIMIT));
        // Multiples of pi/4 and their neighbours (reduction and quadrant boundaries).
        for k in -400..=400 {
            let x = f64::from(k) * std::f64::consts::FRAC_PI_4;
            angles.extend([x, x.next_up(), x.next_down()]);
        }
        angles.extend([
            0.0,
            -0.0,
            1e-300,
            -1e-300,
            1e-8,
            -1e-8,
            sincos::LIMIT,
            -sincos::LIMIT,
        ]);
        for &x in &angles {
            let (s, c) = sincos::reduced(x);
            let (s0, c0) = x.sin_cos();
            // Within an ulp of 1 absolutely, and of the value itself away from zeros.
            assert!(error(s, s0) <= 2.0, "sin({x:e}) = {s:e}, libm {s0:e}");
            assert!(error(c, c0) <= 2.0, "cos({x:e}) = {c:e}, libm {c0:e}");
            if s0.abs() > 1e-3 {
                assert!(
                    (s - s0).abs() <= 2.0 * f64::EPSILON * s0.abs(),
                    "sin({x:e})"
                );
            }
            if c0.abs() > 1e-3 {
                assert!(
                    (c - c0).abs() <= 2.0 * f64::EPSILON * c0.abs(),
                    "cos({x:e})"
                );
            }
        }
    }

    #[test]
    fn small_angles_keep_their_relative_accuracy() {
        for e in 1..300 {
            let x = 10f64.powi(-e);
            let (s, c) = sincos::reduced(x);
            assert!((s - x.sin()).abs() <= f64::EPSILON * x, "sin({x:e})");
            assert_eq!(c, x.cos(), "cos({x:e})");
        }
    }

    #[test]
    fn large_and_non_finite_angles_fall_back_to_libm() {
        let x = [0.5, 2.0e5, f64::NAN, f64::INFINITY];
        let mut out = [(0.0, 0.0); 4];
        sincos::sin_cos_all(&x, &mut out);
        assert_eq!(out[1], 2.0e5f64.sin_cos());
        assert!(out[2].0.is_nan() && out[3].1.is_nan());
        let [a, b] = [[0.5, 1.0], [0.5, 2.0e6]].map(|x: [f64; 2]| {
            let mut out = [(0.0, 0.0); 2];
            sincos::sin_cos_all(&x, &mut out);
            out[0]
        });
        assert!((a.0 - b.0).abs() <= f64::EPSILON && (a.1 - b.1).abs() <= f64::EPSILON);
    }
}

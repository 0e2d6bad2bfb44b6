//! The text `{:?}` gives an `f64`, written without `core::fmt`: the CSV files of
//! `coop plan --out` hold some thirty numbers per instant, and formatting them through `{:?}`
//! cost several times the plan itself.

/// Appends to `out` the text of `format!("{value:?}")`: the shortest digits that read back to
/// `value`, as decimals from `1e-4` up to `1e16` (`0.001234`, `12.5`, `1.0`), in scientific
/// notation outside (`1.5e-5`, `1e16`), and `NaN`, `inf`, `-inf`.
///
/// The digits come from `zmij` (Schubfach), which finds the shortest digits closest to `value`
/// as the standard library's Grisu and Dragon do (tested on millions of values). Where two are
/// equally close, zmij takes the even one and `{:?}` the one of larger magnitude: such a tie
/// (found exactly, in integers) is left to `{:?}`. zmij's layout differs in two places,
/// put right here: its exponents have a sign (`1e+16`), and it writes decimals down to `1e-5`
/// where `{:?}` switches to scientific below `1e-4`.
pub fn push_f64(out: &mut Vec<u8>, value: f64) {
    if !value.is_finite() {
        out.extend_from_slice(match value {
            v if v.is_nan() => b"NaN",
            v if v > 0.0 => b"inf",
            _ => b"-inf",
        });
        return;
    }
    let mut buffer = zmij::Buffer::new();
    let text = buffer.format_finite(value).as_bytes();
    let (m, e) = odd_significand(value);
    // A tie needs `M 5^-k = 2 D + 1 < 2 10^17` ([`ties_below`]; D has at most 17 digits), so
    // `-k <= 24` and `E = k - 1 >= -25`: most values (any with more than 25 fraction bits) are
    // cleared by their exponent alone.
    if e >= -25 && ties_below(m, e, digits_of(text)) {
        use std::io::Write as _;
        // Writing into a Vec cannot fail.
        let _ = write!(out, "{value:?}");
        return;
    }
    let size = value.abs();
    if size >= 1e16 {
        // zmij's `d.ddde+X`: `{:?}` writes no `+`.
        match text.iter().rposition(|&c| c == b'+') {
            Some(plus) => {
                out.extend_from_slice(&text[..plus]);
                out.extend_from_slice(&text[plus + 1..]);
            }
            None => out.extend_from_slice(text),
        }
    } else if size < 1e-4 && size != 0.0 && !text.contains(&b'e') {
        // zmij writes decimals down to 10^-5, so below 1e-4 and without an exponent its text
        // is `[-]0.0000ddd`, the first digit that of 10^-5; `{:?}` writes `[-]d.dde-5`.
        let (sign, rest) = match text.split_first() {
            Some((b'-', rest)) => (&b"-"[..], rest),
            _ => (&b""[..], text),
        };
        let digits = rest.strip_prefix(b"0.0000").unwrap_or(rest);
        out.extend_from_slice(sign);
        if let Some((first, more)) = digits.split_first() {
            out.push(*first);
            if !more.is_empty() {
                out.push(b'.');
                out.extend_from_slice(more);
            }
        }
        out.extend_from_slice(b"e-5");
    } else {
        out.extend_from_slice(text);
    }
}

/// `(M, E)` with `|value| = M 2^E` and `M` odd (`(0, 0)` for zero).
fn odd_significand(value: f64) -> (u64, i32) {
    let bits = value.to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i32;
    let fraction = bits & ((1 << 52) - 1);
    let (m, e) = if biased == 0 {
        (fraction, -1074)
    } else {
        (fraction | 1 << 52, biased - 1075)
    };
    if m == 0 {
        return (0, 0);
    }
    let zeros = m.trailing_zeros();
    (m >> zeros, e + zeros as i32)
}

/// The number `text` writes, as `(D, k)` with `|value| = D 10^k` and no trailing zero in `D`
/// (zmij's text: a sign, at most 17 significant digits, zeros that place the point, an
/// exponent).
fn digits_of(text: &[u8]) -> (u64, i32) {
    let (mut digits, mut exponent) = (0u64, 0i32);
    let mut fraction = false;
    for (i, &c) in text.iter().enumerate() {
        match c {
            b'0'..=b'9' => {
                digits = digits * 10 + u64::from(c - b'0');
                exponent -= i32::from(fraction);
            }
            b'.' => fraction = true,
            b'e' => {
                let written = std::str::from_utf8(&text[i + 1..]).unwrap_or("0");
                exponent += written.parse::<i32>().unwrap_or(0);
                break;
            }
            _ => {}
        }
    }
    while digits != 0 && digits % 10 == 0 {
        digits /= 10;
        exponent += 1;
    }
    (digits, exponent)
}

/// Whether `|value| = M 2^E` (`M` odd) lies exactly half-way between `D 10^k` and
/// `(D + 1) 10^k`, where `{:?}` writes the upper one: `M 2^(E + 1) = (2 D + 1) 10^k` with
/// `2 D + 1` odd, that is `E = k - 1` and `M 5^-k = 2 D + 1` (for `k < 0`) or
/// `M = (2 D + 1) 5^k` (for `k >= 0`).
fn ties_below(m: u64, e: i32, (digits, k): (u64, i32)) -> bool {
    if m == 0 || e != k - 1 {
        return false;
    }
    let (m, odd) = (u128::from(m), 2 * u128::from(digits) + 1);
    let power = 5u128.checked_pow(k.unsigned_abs());
    if k < 0 {
        power.and_then(|p| p.checked_mul(m)) == Some(odd)
    } else {
        power.and_then(|p| p.checked_mul(odd)) == Some(m)
    }
}

#[cfg(test)]
mod tests {
    use coop_testkit::SplitMix64;

    use super::push_f64;

    fn ours(value: f64) -> String {
        let mut out = Vec::new();
        push_f64(&mut out, value);
        String::from_utf8(out).unwrap_or_default()
    }

    #[track_caller]
    fn same(value: f64) {
        assert_eq!(
            ours(value),
            format!("{value:?}"),
            "bits {:#x}",
            value.to_bits()
        );
    }

    #[test]
    fn every_layout_and_special_value_is_written_as_debug_writes_it() {
        for value in [
            0.0,
            -0.0,
            1.0,
            -2.5,
            0.1,
            1e-4,
            9.999999999999999e-5,
            1e-5,
            1.5e-5,
            -2.564916162740511e-6,
            9.99999999999999e-6,
            1e15,
            9999999999999998.0,
            1e16,
            1.2345e20,
            5e-324,
            f64::MIN_POSITIVE,
            f64::MAX,
            f64::MIN,
            f64::EPSILON,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ] {
            same(value);
        }
        assert_eq!(ours(1.5e-5), "1.5e-5");
        assert_eq!(ours(1e16), "1e16");
    }

    /// Doubles half-way between two shortest texts: `{:?}` takes the one of larger magnitude,
    /// zmij the even one.
    #[test]
    fn ties_take_the_larger_magnitude_as_debug_does() {
        // 1083822479705719.25 exactly: M = 4335289918822877, E = -2.
        let tie = 4335289918822877.0 / 4.0;
        assert_eq!(format!("{tie:?}"), "1083822479705719.3");
        assert_eq!(
            zmij::Buffer::new().format_finite(tie),
            "1083822479705719.2",
            "zmij breaks the tie the other way, so the check is needed"
        );
        let (m, e) = super::odd_significand(tie);
        assert!(super::ties_below(m, e, (10838224797057192, -1)));
        assert!(!super::ties_below(m, e, (10838224797057193, -1)));
        let mut found = 0;
        // Quarters of 2^49 to 2^50 (spacing 1/8): half of them end in .25 or .75.
        for i in 0..20_000u64 {
            let value = (1u64 << 49) as f64 + i as f64 * 0.125 + 0.125;
            let text = zmij::Buffer::new().format_finite(value).to_owned();
            let (m, e) = super::odd_significand(value);
            found += usize::from(super::ties_below(m, e, super::digits_of(text.as_bytes())));
            same(value);
            same(-value);
        }
        assert!(found > 1000, "{found} ties");
    }

    /// Every power of ten a double reaches and its neighbours: where the layout switches and
    /// where the shortest digits are shortest.
    #[test]
    fn powers_of_ten_and_their_neighbours_are_written_as_debug_writes_them() {
        for exponent in -323..=308 {
            let Ok(power) = format!("1e{exponent}").parse::<f64>() else {
                continue;
            };
            let mut value = f64::from_bits(power.to_bits().saturating_sub(4));
            for _ in 0..9 {
                same(value);
                same(-value);
                value = f64::from_bits(value.to_bits() + 1);
            }
        }
    }

    /// Random bit patterns (every exponent, subnormals included) and random values of the sizes
    /// a plan writes (joint values, times, errors of 1e-16 to 1 m).
    #[test]
    fn random_values_are_written_as_debug_writes_them() {
        let mut rng = SplitMix64::new(0xF10A7);
        for _ in 0..1_000_000 {
            same(f64::from_bits(rng.next_u64()));
            same(10f64.powf(rng.uniform(-17.0, 4.0)) * rng.uniform(-1.0, 1.0).signum());
            same(rng.uniform(-3.2, 3.2));
        }
    }
}

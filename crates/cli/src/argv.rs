//! The command line before clap reads it: negative numbers in any notation are values.
//!
//! clap takes `-1`, `-0.5` and `-1e3` as values of an argument that allows negative numbers, but
//! reads `-1e-3`, `-.5` and `-1E+2` (as numpy prints them) as short flags (`-1`, `-.`). Each such
//! word is rewritten as the same number in a notation clap reads as one (`-0.001`, `-0.5`,
//! `-100`): Rust's `Display` for `f64` is the shortest decimal that parses back to the same bits,
//! so the value is unchanged. Words after `--` are left as they are.

use std::ffi::OsString;

/// The arguments with every negative number clap would read as a flag rewritten as a value.
pub fn negative_numbers_as_values(args: impl IntoIterator<Item = OsString>) -> Vec<OsString> {
    let mut escaped = false;
    args.into_iter()
        .map(|arg| {
            if escaped {
                return arg;
            }
            if arg == "--" {
                escaped = true;
                return arg;
            }
            match arg.to_str().and_then(negative_number) {
                Some(value) => OsString::from(value),
                None => arg,
            }
        })
        .collect()
}

/// `word` as a plain decimal clap reads as a negative number, if it is a finite negative number
/// (or -0) that clap would otherwise read as a flag.
fn negative_number(word: &str) -> Option<String> {
    let digits = word.strip_prefix('-')?;
    // Only numbers: not `-inf`, `-nan`, nor flags such as `-h`.
    if !digits.starts_with(|c: char| c.is_ascii_digit() || c == '.') {
        return None;
    }
    let value: f64 = word.parse().ok()?;
    if !value.is_finite() || clap_reads_as_number(digits) {
        return None;
    }
    Some(format!("{value}"))
}

/// Whether clap (clap_lex's `is_number`) reads `-DIGITS` as a negative number: digits, at most
/// one `.` after the first character and before an exponent, and an unsigned exponent.
fn clap_reads_as_number(digits: &str) -> bool {
    let (mantissa, exponent) = match digits.find(['e', 'E']) {
        Some(i) => (&digits[..i], Some(&digits[i + 1..])),
        None => (digits, None),
    };
    let mantissa_ok = !mantissa.starts_with('.')
        && mantissa.matches('.').count() <= 1
        && mantissa.chars().all(|c| c.is_ascii_digit() || c == '.');
    let exponent_ok =
        exponent.is_none_or(|e| !e.is_empty() && e.chars().all(|c| c.is_ascii_digit()));
    mantissa_ok && exponent_ok
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rewritten(word: &str) -> String {
        negative_numbers_as_values([OsString::from(word)])[0]
            .to_str()
            .map(str::to_owned)
            .unwrap_or_default()
    }

    #[test]
    fn numpy_notations_become_plain_decimals_of_the_same_value() {
        for word in ["-1e-3", "-.5", "-1E+2", "-2.5e-300", "-1.e-3"] {
            let new = rewritten(word);
            assert_eq!(
                new.parse::<f64>().ok(),
                word.parse::<f64>().ok(),
                "{word} -> {new}"
            );
            assert!(clap_reads_as_number(&new[1..]), "{word} -> {new}");
        }
    }

    #[test]
    fn flags_words_and_escaped_arguments_are_left_alone() {
        for word in [
            "-1", "-0.0", "-1e3", "--deg", "-h", "-inf", "-nan", "-x1", "1e-3", "-",
        ] {
            assert_eq!(rewritten(word), word);
        }
        let escaped = negative_numbers_as_values(["--", "-1e-3"].map(OsString::from));
        assert_eq!(escaped[1], "-1e-3");
    }
}

//! Numbers in mesh text files, parsed from bytes: a fast exact path for the plain decimals
//! that exporters write, and the standard library's parser for everything else, so that every
//! value is the correctly rounded f32 that `str::parse` gives.

/// Exact powers of ten in f64: every product or quotient with one is correctly rounded.
const POWERS_OF_TEN: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18,
    1e19, 1e20, 1e21, 1e22,
];
/// Decimal digits whose value always fits in f64's 53-bit significand.
const EXACT_DIGITS: usize = 15;

/// The f32 nearest to `text`, as `str::parse::<f32>` reads it; `None` if it is not a number.
pub fn parse_f32(text: &[u8]) -> Option<f32> {
    fast_f32(text).or_else(|| std::str::from_utf8(text).ok()?.parse().ok())
}

/// `[sign] digits [. digits] [e [sign] digits]` with at most 15 significant digits and a small
/// exponent: one correctly rounded f64 operation (Clinger's fast path), then to f32. Rounding
/// twice is exact unless the f64 lands on a tie between two f32s; those go the slow way.
fn fast_f32(text: &[u8]) -> Option<f32> {
    let (negative, rest) = match text.split_first()? {
        (b'-', rest) => (true, rest),
        (b'+', rest) => (false, rest),
        _ => (false, text),
    };
    let mut mantissa: u64 = 0;
    let mut digits = 0;
    let mut exponent: i32 = 0;
    let mut position = 0;
    let mut seen_point = false;
    while let Some(&byte) = rest.get(position) {
        match byte {
            b'0'..=b'9' => {
                if mantissa == 0 && byte == b'0' {
                    // Leading zeros are not significant digits.
                } else {
                    digits += 1;
                    if digits > EXACT_DIGITS {
                        return None;
                    }
                    mantissa = mantissa * 10 + u64::from(byte - b'0');
                }
                exponent -= i32::from(seen_point);
            }
            b'.' if !seen_point => seen_point = true,
            _ => break,
        }
        position += 1;
    }
    let digit_bytes = position - usize::from(seen_point);
    if digit_bytes == 0 {
        return None;
    }
    if position < rest.len() {
        exponent += explicit_exponent(&rest[position..])?;
    }
    let magnitude = scale(mantissa as f64, exponent)?;
    let is_f32_tie = magnitude.to_bits() & 0x1fff_ffff == 0x1000_0000;
    if is_f32_tie {
        return None;
    }
    let value = magnitude as f32;
    Some(if negative { -value } else { value })
}

/// `e` or `E`, an optional sign and at most 3 digits: the rest of the number.
fn explicit_exponent(text: &[u8]) -> Option<i32> {
    let rest = match text.first()? {
        b'e' | b'E' => &text[1..],
        _ => return None,
    };
    let (sign, digits) = match rest.first()? {
        b'-' => (-1, &rest[1..]),
        b'+' => (1, &rest[1..]),
        _ => (1, rest),
    };
    if digits.is_empty() || digits.len() > 3 || !digits.iter().all(u8::is_ascii_digit) {
        return None;
    }
    Some(sign * digits.iter().fold(0, |value, &d| value * 10 + i32::from(d - b'0')))
}

fn scale(mantissa: f64, exponent: i32) -> Option<f64> {
    let power = *POWERS_OF_TEN.get(exponent.unsigned_abs() as usize)?;
    Some(if exponent >= 0 { mantissa * power } else { mantissa / power })
}

/// A decimal integer with an optional sign, as `str::parse::<i64>` reads it.
pub fn parse_index(text: &[u8]) -> Option<i64> {
    let (negative, digits) = match text.split_first()? {
        (b'-', rest) => (true, rest),
        (b'+', rest) => (false, rest),
        _ => (false, text),
    };
    if digits.is_empty() {
        return None;
    }
    let mut value: i64 = 0;
    for &byte in digits {
        if !byte.is_ascii_digit() {
            return None;
        }
        value = value.checked_mul(10)?.checked_add(i64::from(byte - b'0'))?;
    }
    Some(if negative { -value } else { value })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn std_f32(text: &str) -> Option<f32> {
        text.parse().ok()
    }

    #[test]
    fn agrees_with_the_standard_parser() {
        let cases = [
            "0",
            "-0",
            "+1",
            "1.",
            ".5",
            "-.5",
            "0.17719674",
            "-0.99910593",
            "1e10",
            "1E-7",
            "3.4e38",
            "3.5e38",
            "1e-45",
            "7e-46",
            "123456789012345",
            "1234567890123456789",
            "0.000000000000001",
            "16777217",
            "33554433",
            "1.00000006",
            "inf",
            "-infinity",
            "NaN",
            "1e",
            "e5",
            ".",
            "-",
            "",
            "1.2.3",
            "0x10",
            "1e+",
            "00000000000000000001.5",
            "9007199254740993",
            "1e400",
        ];
        for case in cases {
            let ours = parse_f32(case.as_bytes());
            let theirs = std_f32(case);
            match (ours, theirs) {
                (Some(a), Some(b)) if a.is_nan() && b.is_nan() => {}
                _ => assert_eq!(ours.map(f32::to_bits), theirs.map(f32::to_bits), "{case:?}"),
            }
        }
    }

    /// Random decimals of up to 9 digits with exponents around ±10: the fast path's domain,
    /// with the ties that rounding twice would get wrong among them.
    #[test]
    fn agrees_on_random_decimals() {
        let mut rng = crate::sampling::Rng::new(5, 0);
        for _ in 0..200_000 {
            let digits = 1 + rng.next_u32() % 9;
            let mantissa = rng.next_u32() as u64 % 10u64.pow(digits);
            let exponent = (rng.next_u32() % 24) as i32 - 12;
            let text = format!("{mantissa}e{exponent}");
            assert_eq!(
                parse_f32(text.as_bytes()).map(f32::to_bits),
                std_f32(&text).map(f32::to_bits),
                "{text}"
            );
            let point = format!("{}.{:03}", mantissa / 1000, mantissa % 1000);
            assert_eq!(
                parse_f32(point.as_bytes()).map(f32::to_bits),
                std_f32(&point).map(f32::to_bits),
                "{point}"
            );
        }
    }

    /// f32 ties written out exactly: 1 + 2^-24 has 25 significant bits, so f64 holds it and
    /// must not round it to f32 a second time.
    #[test]
    fn exact_f32_ties_round_to_even() {
        for text in ["1.000000059604644775390625", "16777217", "16777219", "0.500000029802322387695312"] {
            assert_eq!(
                parse_f32(text.as_bytes()).map(f32::to_bits),
                std_f32(text).map(f32::to_bits),
                "{text}"
            );
        }
    }

    #[test]
    fn indices() {
        for case in ["1", "-1", "+7", "0", "123456789", "9223372036854775807", "-9223372036854775807"] {
            assert_eq!(parse_index(case.as_bytes()), case.parse().ok(), "{case}");
        }
        for case in ["", "-", "1.0", "1a", "99999999999999999999", "--1"] {
            assert_eq!(parse_index(case.as_bytes()), None, "{case}");
        }
    }
}

//! Fast paths for OBJ's numbers: decimals as exporters write them (`-1.234567`, `0.5e-3`) and
//! vertex indices ([`scan_f32`]: the plain decimal read straight from a line's bytes). Each returns `None` outside its fast path, and the caller falls back to
//! `str::parse` (which also words the errors), so the result is always `str::parse`'s, bit for bit.
//!
//! Decimals (Clinger's fast path, widened to f32 through f64): with the significant digits `m`
//! below 2^53 and the decimal exponent within ±22, `m` and `10^|e|` are exact in f64, so one
//! multiply or divide gives the exact value rounded once to f64. Rounding that to f32 is
//! rounding the exact value to f32 unless the f64 result sits exactly on an f32 midpoint (every
//! f32 midpoint is an f64, and rounding is monotone, so it cannot be crossed, only landed on):
//! that one case goes to the slow path. The range (1e-22 to 9e37) is inside f32's normal range.

/// Powers of ten exact in f64 (5^22 < 2^53).
const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20,
    1e21, 1e22,
];

/// `token.parse::<f32>()` for `[+-]digits[.digits][(e|E)[+-]digits]`, when exact (see above).
#[inline]
pub fn fast_f32(token: &str) -> Option<f32> {
    let b = token.as_bytes();
    let (negative, mut i) = match b.first()? {
        b'-' => (true, 1),
        b'+' => (false, 1),
        _ => (false, 0),
    };
    let mut m: u64 = 0;
    // Significant digits so far (leading zeros do not count): at most 19 fit a u64.
    let mut significant = 0u32;
    let mut digits = 0usize;
    let mut exponent: i32 = 0;
    let mut after_point = false;
    while i < b.len() {
        let c = b[i];
        if c.is_ascii_digit() {
            if m > 0 || c != b'0' {
                if significant == 19 {
                    return None;
                }
                significant += 1;
            }
            m = m * 10 + u64::from(c - b'0');
            exponent -= i32::from(after_point);
            digits += 1;
        } else if c == b'.' && !after_point {
            after_point = true;
        } else {
            break;
        }
        i += 1;
    }
    if digits == 0 {
        return None;
    }
    if i < b.len() {
        if b[i] | 0x20 != b'e' {
            return None;
        }
        i += 1;
        let negative_exponent = match b.get(i) {
            Some(b'-') => {
                i += 1;
                true
            }
            Some(b'+') => {
                i += 1;
                false
            }
            _ => false,
        };
        let start = i;
        let mut e: i32 = 0;
        while i < b.len() && b[i].is_ascii_digit() {
            if i - start == 4 {
                return None;
            }
            e = e * 10 + i32::from(b[i] - b'0');
            i += 1;
        }
        if i == start || i < b.len() {
            return None;
        }
        exponent += if negative_exponent { -e } else { e };
    }
    exact_f32(negative, m, exponent)
}

/// `±m · 10^exponent` rounded once to f32, when the fast path above is exact.
#[inline]
fn exact_f32(negative: bool, m: u64, exponent: i32) -> Option<f32> {
    let magnitude = if m == 0 {
        0.0
    } else {
        if m >= 1 << 53 || !(-22..=22).contains(&exponent) {
            return None;
        }
        let exact = m as f64;
        let v = if exponent >= 0 { exact * POW10[exponent as usize] } else { exact / POW10[(-exponent) as usize] };
        // An f32 midpoint: the 29 bits below f32's mantissa are exactly one half.
        if v.to_bits() & ((1 << 29) - 1) == 1 << 28 {
            return None;
        }
        v as f32
    };
    Some(if negative { -magnitude } else { magnitude })
}

/// The decimal `-?d+(.d+)?` (as exporters write coordinates: `-1.234567`) starting at
/// `b[*at]`, read up to the first byte not of that form (`*at` moves there): `str::parse`'s
/// f32 for those bytes, when exact as above. `None` for any other start, more than 19 digits
/// or an inexact case, and the caller reads the token through [`fast_f32`] / `str::parse`.
/// One loop per digit run and no per-digit bookkeeping: the form the quick line reader takes.
#[inline]
pub fn scan_f32(b: &[u8], at: &mut usize) -> Option<f32> {
    let mut i = *at;
    let negative = b.get(i) == Some(&b'-');
    i += usize::from(negative);
    let int_start = i;
    let mut m: u64 = 0;
    while let Some(d) = b.get(i).map(|c| c.wrapping_sub(b'0')).filter(|&d| d < 10) {
        m = m.wrapping_mul(10).wrapping_add(u64::from(d));
        i += 1;
    }
    let mut digits = i - int_start;
    if digits == 0 {
        return None;
    }
    let mut fraction = 0usize;
    if b.get(i) == Some(&b'.') {
        let frac_start = i + 1;
        i = frac_start;
        while let Some(d) = b.get(i).map(|c| c.wrapping_sub(b'0')).filter(|&d| d < 10) {
            m = m.wrapping_mul(10).wrapping_add(u64::from(d));
            i += 1;
        }
        fraction = i - frac_start;
        if fraction == 0 {
            return None;
        }
        digits += fraction;
    }
    // 19 digits always fit a u64 (leading zeros included), so `m` did not wrap.
    if digits > 19 || fraction > 22 {
        return None;
    }
    let value = exact_f32(negative, m, -(fraction as i32))?;
    *at = i;
    Some(value)
}

/// `token.parse::<i64>()` for `[-]digits` of at most 18 digits (cannot overflow).
#[inline]
pub fn fast_index(token: &str) -> Option<i64> {
    let b = token.as_bytes();
    let (negative, digits) = match b.first()? {
        b'-' => (true, &b[1..]),
        _ => (false, b),
    };
    if digits.is_empty() || digits.len() > 18 {
        return None;
    }
    let mut n: i64 = 0;
    for &c in digits {
        if !c.is_ascii_digit() {
            return None;
        }
        n = n * 10 + i64::from(c - b'0');
    }
    Some(if negative { -n } else { n })
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn same(token: &str) {
        if let Some(fast) = fast_f32(token) {
            let slow: f32 = token.parse().unwrap_or_else(|_| panic!("fast path took '{token}'"));
            assert_eq!(fast.to_bits(), slow.to_bits(), "'{token}': fast {fast:e}, parse {slow:e}");
        }
    }

    #[test]
    fn common_forms_take_the_fast_path() {
        for t in ["-2.123456", "0.600000", "1", "+3.5", "1.5e-3", "2E+4", "-0.0", "0", ".5", "5.", "000123.4500"] {
            assert!(fast_f32(t).is_some(), "{t}");
            same(t);
        }
        assert_eq!(fast_f32("-0.0").unwrap().to_bits(), (-0.0f32).to_bits());
        for t in
            ["", "-", ".", "e5", "1e", "1e+", "1.2.3", "nan", "inf", "1x", "1e99999", "1e40", "12345678901234567890"]
        {
            assert!(fast_f32(t).is_none(), "{t}");
        }
        for (t, end) in [("-2.123456 ", 9), ("0.600000\n", 8), ("1", 1), ("7 8", 1), ("-0.000000", 9), ("12.5/", 4)] {
            let mut at = 0;
            let v = scan_f32(t.as_bytes(), &mut at).unwrap_or_else(|| panic!("{t}"));
            assert_eq!((at, v.to_bits()), (end, t[..end].parse::<f32>().unwrap().to_bits()), "{t}");
        }
        for t in ["", "-", ".5", "+1", "5.", "5.x", "-.5", "12345678901234567890", "1.0000000000000000000001"] {
            let mut at = 0;
            assert!(scan_f32(t.as_bytes(), &mut at).is_none() && at == 0, "{t}");
        }
        assert_eq!(fast_index("-12"), Some(-12));
        assert_eq!(fast_index("7"), Some(7));
        for t in ["", "-", "+1", "1/2", "1234567890123456789", "1.0"] {
            assert_eq!(fast_index(t), None, "{t}");
        }
    }

    /// A decimal exactly halfway between two f32s (1 + 2^-24: 17 significant digits) rounds to
    /// even; the fast path must not double-round it.
    #[test]
    fn midpoints_are_exact() {
        same("1.000000059604644775390625");
        same("1.0000000596046448");
        same("16777217");
        same("33554435");
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(20_000))]

        /// Any decimal of the accepted shape parses to `str::parse`'s bits, or falls back.
        #[test]
        fn fast_f32_is_parse(
            sign in prop::sample::select(vec!["", "-", "+"]),
            int in "[0-9]{0,12}",
            frac in prop::option::of("[0-9]{0,12}"),
            exp in prop::option::of((prop::sample::select(vec!["e", "E"]), prop::sample::select(vec!["", "-", "+"]), 0u32..40)),
        ) {
            let mut t = format!("{sign}{int}");
            if let Some(f) = &frac {
                t.push('.');
                t.push_str(f);
            }
            if let Some((e, s, n)) = &exp {
                t.push_str(&format!("{e}{s}{n}"));
            }
            let fast = fast_f32(&t);
            let slow = t.parse::<f32>().ok();
            if let Some(v) = fast {
                prop_assert_eq!(Some(v.to_bits()), slow.map(f32::to_bits), "{}", t);
            }
        }

        /// Every f32, printed shortest or with 6–9 decimals as exporters do, reads back as `parse`.
        #[test]
        fn printed_f32_round_trip(bits in any::<u32>(), decimals in 0usize..10) {
            let x = f32::from_bits(bits);
            prop_assume!(x.is_finite());
            for t in [format!("{x}"), format!("{x:.decimals$}"), format!("{x:e}"), format!("{:.6}", f64::from(x))] {
                if let Some(v) = fast_f32(&t) {
                    prop_assert_eq!(v.to_bits(), t.parse::<f32>().unwrap().to_bits(), "{}", t);
                }
            }
        }

        /// The quick scan reads `str::parse`'s bits, or declines; and stops where its form ends.
        #[test]
        fn scan_f32_is_parse(
            sign in prop::sample::select(vec!["", "-", "+"]),
            int in "[0-9]{0,12}",
            frac in prop::option::of("[0-9]{0,12}"),
            tail in prop::sample::select(vec!["", " ", "\t1", "e5", "x", "\n", "/"]),
        ) {
            let mut t = format!("{sign}{int}");
            if let Some(f) = &frac {
                t.push('.');
                t.push_str(f);
            }
            let token_len = t.len();
            t.push_str(tail);
            let mut at = 0;
            if let Some(v) = scan_f32(t.as_bytes(), &mut at) {
                prop_assert_eq!(at, token_len, "{}", t);
                prop_assert_eq!(Some(v.to_bits()), t[..at].parse::<f32>().ok().map(f32::to_bits), "{}", t);
            } else {
                prop_assert_eq!(at, 0);
            }
        }

        /// Every f32 as exporters print it (6–9 decimals, shortest) scans to `parse`'s bits.
        #[test]
        fn printed_f32_scans_as_parse(x in -1.0e7f32..1.0e7f32, decimals in 1usize..10) {
            for t in [format!("{x}"), format!("{x:.decimals$}"), format!("{:.6}", f64::from(x))] {
                let mut at = 0;
                if let Some(v) = scan_f32(t.as_bytes(), &mut at) {
                    prop_assert_eq!(v.to_bits(), t.parse::<f32>().unwrap().to_bits(), "{}", t);
                    prop_assert_eq!(at, t.len());
                }
            }
        }

        #[test]
        fn fast_index_is_parse(t in "-?[0-9]{1,20}") {
            if let Some(v) = fast_index(&t) {
                prop_assert_eq!(Some(v), t.parse::<i64>().ok());
            }
        }
    }
}

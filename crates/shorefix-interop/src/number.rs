//! Numbers as the formats write them.

/// A decimal number as OpenCV and MATLAB write it, correctly rounded to f64:
/// `2200.`, `-1.2e-01`, `.5`, `1920`, and YAML's and OpenCV's spellings of
/// the non-finite values (`.nan`, `.Nan`, `.inf`, `-.Inf`), which the lens
/// check then refuses by name. `None` for anything else.
pub(crate) fn parse(text: &str) -> Option<f64> {
    let t = text.trim();
    let (sign, body) = match t.as_bytes().first() {
        Some(b'-') => (-1.0, &t[1..]),
        Some(b'+') => (1.0, &t[1..]),
        _ => (1.0, t),
    };
    match body.to_ascii_lowercase().as_str() {
        ".nan" => return Some(f64::NAN),
        ".inf" => return Some(sign * f64::INFINITY),
        _ => {}
    }
    // Rust's parser also takes "inf", "nan" and "infinity": not numbers in
    // these files.
    if !body.bytes().any(|b| b.is_ascii_digit()) {
        return None;
    }
    t.parse::<f64>().ok()
}

/// f64 in the shortest decimal form that reads back to the same value
/// (Rust's `{:?}`), always with a decimal point or an exponent so that
/// OpenCV reads a real number: `2200.0`, `-0.12`, `1e-7`.
pub(crate) fn format(x: f64) -> String {
    let s = format!("{x:?}");
    if s.contains(['.', 'e', 'E']) || !x.is_finite() {
        s
    } else {
        format!("{s}.0")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn opencv_spellings() {
        assert_eq!(parse("2200."), Some(2200.0));
        assert_eq!(parse("-1.2e-01"), Some(-0.12));
        assert_eq!(parse(".5"), Some(0.5));
        assert_eq!(parse("0.029999999999999999"), Some(0.03));
        assert!(parse(".Nan").is_some_and(f64::is_nan));
        assert_eq!(parse("-.Inf"), Some(f64::NEG_INFINITY));
        assert_eq!(parse("inf"), None);
        assert_eq!(parse("abc"), None);
        assert_eq!(parse(""), None);
        assert_eq!(parse("1.5x"), None);
    }

    #[test]
    fn shortest_round_trip() {
        for x in [2200.0, -0.12, 1e-7, 0.1 + 0.2, -0.0, 1.5e300, 5e-324] {
            let s = format(x);
            assert!(s.contains(['.', 'e']), "{s}");
            assert_eq!(parse(&s).map(f64::to_bits), Some(x.to_bits()), "{s}");
        }
    }
}

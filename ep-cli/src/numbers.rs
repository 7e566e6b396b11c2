//! Numbers as the program prints them in text and messages: short, and in scientific notation
//! outside `1e-4 ..= 1e6`, so that a value like `1e300` stays one short word.

/// A number for people: at most 6 significant digits, no trailing zeros.
pub fn short(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let mag = v.abs().log10().floor() as i32;
    if !(-4..6).contains(&mag) {
        return format!("{v:.5e}").replace(".00000e", "e");
    }
    let decimals = (5 - mag).max(0) as usize;
    let s = format!("{v:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// `name=value` pairs for people, the values [`short`].
pub fn assignments(pairs: &[(&str, f64)]) -> String {
    pairs
        .iter()
        .map(|(n, v)| format!("{n}={}", short(*v)))
        .collect::<Vec<_>>()
        .join(" ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_numbers() {
        assert_eq!(short(1.0), "1");
        assert_eq!(short(2.0 / 3.0), "0.666667");
        assert_eq!(short(1.5), "1.5");
        assert_eq!(short(-0.1), "-0.1");
        assert_eq!(short(123456.0), "123456");
        assert_eq!(short(1234567.0), "1.23457e6");
        assert_eq!(short(1e-12), "1e-12");
        assert_eq!(short(0.0), "0");
        assert_eq!(assignments(&[("i1", 2.0), ("m", 0.5)]), "i1=2 m=0.5");
    }
}

//! Exact rational numbers for structure constants, representation matrices and the symbolic
//! engine's coefficients.
//!
//! Numerator and denominator are `i128`, always reduced, denominator positive. Arithmetic is
//! checked: an overflow is reported (`None` from the `checked_*` methods) rather than wrapped,
//! so a result is exact or absent, never silently wrong. The operators panic on overflow; the
//! macro uses the checked forms wherever user input can make numbers large.

use std::cmp::Ordering;
use std::fmt;

/// An exact rational number `num / den` in lowest terms with `den > 0`.
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
pub struct Rational {
    num: i128,
    den: i128,
}

/// Greatest common divisor of the absolute values. Computed in `u128` so that `i128::MIN`
/// (whose absolute value does not fit in `i128`) cannot overflow; the result only fails to fit
/// back for gcd(MIN, MIN) or gcd(MIN, 0), where the `as` cast gives MIN and the callers' exact
/// divisions by it are still correct.
fn gcd(a: i128, b: i128) -> i128 {
    let (mut a, mut b) = (a.unsigned_abs(), b.unsigned_abs());
    while b != 0 {
        let t = a % b;
        a = b;
        b = t;
    }
    a as i128
}

impl Rational {
    /// Zero.
    pub const ZERO: Rational = Rational { num: 0, den: 1 };
    /// One.
    pub const ONE: Rational = Rational { num: 1, den: 1 };

    /// `num / den`, reduced; `None` if `den == 0` or on overflow.
    pub fn new(num: i128, den: i128) -> Option<Rational> {
        if den == 0 {
            return None;
        }
        let g = gcd(num, den);
        let (mut n, mut d) = if g == 0 { (0, 1) } else { (num / g, den / g) };
        if d < 0 {
            n = n.checked_neg()?;
            d = d.checked_neg()?;
        }
        Some(Rational { num: n, den: d })
    }

    /// The integer `n`.
    pub const fn int(n: i128) -> Rational {
        Rational { num: n, den: 1 }
    }

    /// Numerator (sign carrier).
    pub fn numer(self) -> i128 {
        self.num
    }

    /// Denominator (always positive).
    pub fn denom(self) -> i128 {
        self.den
    }

    /// Whether this is zero.
    pub fn is_zero(self) -> bool {
        self.num == 0
    }

    /// Whether this is one.
    pub fn is_one(self) -> bool {
        self.num == 1 && self.den == 1
    }

    /// Whether this is an integer.
    pub fn is_integer(self) -> bool {
        self.den == 1
    }

    /// Whether this is negative.
    pub fn is_negative(self) -> bool {
        self.num < 0
    }

    /// Absolute value.
    pub fn abs(self) -> Rational {
        Rational {
            num: self.num.abs(),
            den: self.den,
        }
    }

    /// Checked sum.
    pub fn checked_add(self, o: Rational) -> Option<Rational> {
        let g = gcd(self.den, o.den);
        let lhs = self.num.checked_mul(o.den / g)?;
        let rhs = o.num.checked_mul(self.den / g)?;
        let den = (self.den / g).checked_mul(o.den)?;
        Rational::new(lhs.checked_add(rhs)?, den)
    }

    /// Checked difference.
    pub fn checked_sub(self, o: Rational) -> Option<Rational> {
        self.checked_add(o.checked_neg()?)
    }

    /// Checked negation.
    pub fn checked_neg(self) -> Option<Rational> {
        Some(Rational {
            num: self.num.checked_neg()?,
            den: self.den,
        })
    }

    /// Checked product.
    pub fn checked_mul(self, o: Rational) -> Option<Rational> {
        let g1 = gcd(self.num, o.den).max(1);
        let g2 = gcd(o.num, self.den).max(1);
        let num = (self.num / g1).checked_mul(o.num / g2)?;
        let den = (self.den / g2).checked_mul(o.den / g1)?;
        Rational::new(num, den)
    }

    /// Checked quotient; `None` on division by zero or overflow.
    pub fn checked_div(self, o: Rational) -> Option<Rational> {
        self.checked_mul(o.checked_recip()?)
    }

    /// Reciprocal; `None` for zero.
    pub fn checked_recip(self) -> Option<Rational> {
        if self.num == 0 {
            return None;
        }
        Rational::new(self.den, self.num)
    }

    /// Integer power (negative exponents allowed for nonzero values).
    pub fn checked_powi(self, e: i32) -> Option<Rational> {
        let base = if e < 0 { self.checked_recip()? } else { self };
        let mut acc = Rational::ONE;
        for _ in 0..e.unsigned_abs() {
            acc = acc.checked_mul(base)?;
        }
        Some(acc)
    }

    /// The nearest `f64` (correctly rounded when numerator and denominator are exact in f64,
    /// otherwise within a few ulps).
    pub fn to_f64(self) -> f64 {
        self.num as f64 / self.den as f64
    }

    /// Parse a Rust numeric literal's digits exactly: `2`, `0.5`, `1.25e-3`, `3e2`, `1_000`.
    /// `None` if the text is not a plain decimal literal or does not fit.
    pub fn parse_decimal(text: &str) -> Option<Rational> {
        let t: String = text.chars().filter(|c| *c != '_').collect();
        let (mantissa, exp) = match t.find(['e', 'E']) {
            Some(i) => (&t[..i], t[i + 1..].parse::<i32>().ok()?),
            None => (&t[..], 0),
        };
        let (int_part, frac_part) = match mantissa.find('.') {
            Some(i) => (&mantissa[..i], &mantissa[i + 1..]),
            None => (mantissa, ""),
        };
        if int_part.is_empty() && frac_part.is_empty() {
            return None;
        }
        if !int_part.chars().all(|c| c.is_ascii_digit())
            || !frac_part.chars().all(|c| c.is_ascii_digit())
        {
            return None;
        }
        let digits = format!("{int_part}{frac_part}");
        let mut num: i128 = 0;
        for c in digits.chars() {
            num = num.checked_mul(10)?.checked_add(c.to_digit(10)? as i128)?;
        }
        let scale = exp.checked_sub(frac_part.len() as i32)?;
        let ten = Rational::int(10);
        Rational::int(num).checked_mul(ten.checked_powi(scale)?)
    }
}

impl Default for Rational {
    fn default() -> Self {
        Rational::ZERO
    }
}

impl From<i64> for Rational {
    fn from(n: i64) -> Self {
        Rational::int(n as i128)
    }
}

impl PartialOrd for Rational {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Rational {
    fn cmp(&self, other: &Self) -> Ordering {
        // Compare a/b with c/d as a*d with c*b; fall back to f64 only if that overflows,
        // which needs numbers far beyond anything the macro produces.
        match (
            self.num.checked_mul(other.den),
            other.num.checked_mul(self.den),
        ) {
            (Some(l), Some(r)) => l.cmp(&r),
            _ => self
                .to_f64()
                .partial_cmp(&other.to_f64())
                .unwrap_or(Ordering::Equal),
        }
    }
}

impl fmt::Display for Rational {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.den == 1 {
            write!(f, "{}", self.num)
        } else {
            write!(f, "{}/{}", self.num, self.den)
        }
    }
}

impl fmt::Debug for Rational {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(self, f)
    }
}

macro_rules! op {
    ($tr:ident, $m:ident, $checked:ident, $what:literal) => {
        impl std::ops::$tr for Rational {
            type Output = Rational;
            fn $m(self, o: Rational) -> Rational {
                self.$checked(o)
                    .expect(concat!("rational ", $what, " overflowed"))
            }
        }
    };
}
op!(Add, add, checked_add, "addition");
op!(Sub, sub, checked_sub, "subtraction");
op!(Mul, mul, checked_mul, "multiplication");
op!(Div, div, checked_div, "division");

impl std::ops::Neg for Rational {
    type Output = Rational;
    fn neg(self) -> Rational {
        self.checked_neg().expect("rational negation overflowed")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn r(n: i128, d: i128) -> Rational {
        Rational::new(n, d).unwrap()
    }

    #[test]
    fn reduces_and_normalizes_sign() {
        assert_eq!(r(2, -4), r(-1, 2));
        assert_eq!(r(0, -7), Rational::ZERO);
        assert_eq!(r(-6, -9).to_string(), "2/3");
        assert!(Rational::new(1, 0).is_none());
    }

    #[test]
    fn arithmetic_is_exact() {
        assert_eq!(r(1, 3) + r(1, 6), r(1, 2));
        assert_eq!(r(1, 3) - r(1, 2), r(-1, 6));
        assert_eq!(r(2, 3) * r(9, 4), r(3, 2));
        assert_eq!(r(2, 3) / r(4, 9), r(3, 2));
        assert_eq!(r(2, 3).checked_powi(-2), Some(r(9, 4)));
        assert!(Rational::ZERO.checked_recip().is_none());
        assert!(r(1, 2) < r(2, 3));
    }

    #[test]
    fn overflow_is_reported_not_wrapped() {
        let big = Rational::int(i128::MAX / 2 + 1);
        assert!(big.checked_mul(Rational::int(4)).is_none());
        assert!(big.checked_add(big).is_none());
    }

    #[test]
    fn parses_decimal_literals_exactly() {
        assert_eq!(Rational::parse_decimal("0.5"), Some(r(1, 2)));
        assert_eq!(Rational::parse_decimal("2"), Some(Rational::int(2)));
        assert_eq!(Rational::parse_decimal("1.25e-3"), Some(r(1, 800)));
        assert_eq!(Rational::parse_decimal("3E2"), Some(Rational::int(300)));
        assert_eq!(
            Rational::parse_decimal("1_000.0"),
            Some(Rational::int(1000))
        );
        assert_eq!(Rational::parse_decimal("0.1"), Some(r(1, 10)));
        assert_eq!(Rational::parse_decimal("abc"), None);
        assert_eq!(Rational::parse_decimal("."), None);
    }
}

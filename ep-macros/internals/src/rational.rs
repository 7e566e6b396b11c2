//! Exact rational numbers of any size, for structure constants, representation matrices and the
//! symbolic engine's coefficients.
//!
//! The fast path is a pair of `i128`s, reduced, denominator positive. A value that does not fit
//! (a physical constant such as `6.62607015e-34 = 662607015 / 10^42`, an intermediate
//! coefficient of an expansion) moves to big integers (`num-bigint`) and back as soon as it fits
//! again, so arithmetic never overflows and never loses exactness.
//!
//! The type stays `Copy` and 32 bytes, which the hash-consed symbolic engine relies on: a big
//! value is interned in a per-thread table and the `Rational` holds its index, marked by a zero
//! denominator (a small value's denominator is never zero). Because every value has exactly one
//! representation (small whenever it fits, one table entry per big value), equality and hashing
//! stay structural. The table lives as long as the thread (the compiler's), and grows only with
//! the distinct big numbers the declarations being expanded contain.

use std::cell::RefCell;
use std::cmp::Ordering;
use std::collections::HashMap;
use std::fmt;

use num_bigint::BigInt;
use num_integer::Integer;
use num_traits::{One, Signed, ToPrimitive, Zero};

/// An exact rational number in lowest terms with a positive denominator.
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
pub struct Rational {
    /// The numerator, or for a big value (`den == 0`) its index in the table.
    num: i128,
    /// The denominator (> 0), or 0 for a big value.
    den: i128,
}

/// The big values, `(numerator, denominator)` reduced with a positive denominator, each once.
#[derive(Default)]
struct BigTable {
    values: Vec<(BigInt, BigInt)>,
    index: HashMap<(BigInt, BigInt), i128>,
}

thread_local! {
    static BIG: RefCell<BigTable> = RefCell::new(BigTable::default());
}

/// Greatest common divisor of the absolute values, in `u128` so that `i128::MIN` cannot
/// overflow.
fn gcd(a: i128, b: i128) -> u128 {
    let (mut a, mut b) = (a.unsigned_abs(), b.unsigned_abs());
    while b != 0 {
        let t = a % b;
        a = b;
        b = t;
    }
    a
}

impl Rational {
    /// Zero.
    pub const ZERO: Rational = Rational { num: 0, den: 1 };
    /// One.
    pub const ONE: Rational = Rational { num: 1, den: 1 };

    /// `num / den`, reduced; `None` if `den == 0`.
    pub fn new(num: i128, den: i128) -> Option<Rational> {
        if den == 0 {
            return None;
        }
        Some(Rational::small_or_big(num, den))
    }

    /// The integer `n`.
    pub const fn int(n: i128) -> Rational {
        Rational { num: n, den: 1 }
    }

    /// `num / den` (`den != 0`) reduced, small if it fits.
    fn small_or_big(num: i128, den: i128) -> Rational {
        let g = gcd(num, den);
        if let Ok(g) = i128::try_from(g) {
            let (n, d) = (num / g, den / g);
            if d > 0 {
                return Rational { num: n, den: d };
            }
            if let (Some(n), Some(d)) = (n.checked_neg(), d.checked_neg()) {
                return Rational { num: n, den: d };
            }
        }
        Rational::from_big(BigInt::from(num), BigInt::from(den))
    }

    /// `num / den` for big integers (`den != 0`), reduced, small if it fits.
    pub fn from_big(num: BigInt, den: BigInt) -> Rational {
        debug_assert!(!den.is_zero(), "a rational's denominator is nonzero");
        let g = num.gcd(&den);
        let (mut n, mut d) = if g.is_zero() {
            (BigInt::zero(), BigInt::one())
        } else {
            (num / &g, den / &g)
        };
        if d.is_negative() {
            n = -n;
            d = -d;
        }
        if let (Some(sn), Some(sd)) = (n.to_i128(), d.to_i128()) {
            return Rational { num: sn, den: sd };
        }
        BIG.with(|table| {
            let mut table = table.borrow_mut();
            if let Some(&i) = table.index.get(&(n.clone(), d.clone())) {
                return Rational { num: i, den: 0 };
            }
            let i = table.values.len() as i128;
            table.values.push((n.clone(), d.clone()));
            table.index.insert((n, d), i);
            Rational { num: i, den: 0 }
        })
    }

    fn is_big(self) -> bool {
        self.den == 0
    }

    /// Numerator and denominator as big integers (the denominator positive).
    pub fn to_big(self) -> (BigInt, BigInt) {
        if self.is_big() {
            BIG.with(|table| table.borrow().values[self.num as usize].clone())
        } else {
            (BigInt::from(self.num), BigInt::from(self.den))
        }
    }

    /// Numerator and denominator if both fit `i128` (the fast path of callers that reduce
    /// modulo a prime, say).
    pub fn small_parts(self) -> Option<(i128, i128)> {
        (!self.is_big()).then_some((self.num, self.den))
    }

    /// The numerator (sign carrier).
    pub fn numer(self) -> BigInt {
        self.to_big().0
    }

    /// The denominator (always positive).
    pub fn denom(self) -> BigInt {
        self.to_big().1
    }

    /// Whether this is zero.
    pub fn is_zero(self) -> bool {
        self.num == 0 && self.den == 1
    }

    /// Whether this is one.
    pub fn is_one(self) -> bool {
        self.num == 1 && self.den == 1
    }

    /// Whether this is an integer.
    pub fn is_integer(self) -> bool {
        self.den == 1 || (self.is_big() && self.denom().is_one())
    }

    /// Whether this is negative.
    pub fn is_negative(self) -> bool {
        if self.is_big() {
            self.numer().is_negative()
        } else {
            self.num < 0
        }
    }

    /// The number of bits of the larger of numerator and denominator (its size).
    pub fn bits(self) -> u64 {
        let (n, d) = self.to_big();
        n.bits().max(d.bits())
    }

    /// Absolute value.
    pub fn abs(self) -> Rational {
        if self.is_negative() {
            -self
        } else {
            self
        }
    }

    /// `self + o` as an `Option`, for the checks that thread exact arithmetic through
    /// `Option`s: arithmetic has no overflow, so this is always `Some`.
    pub fn checked_add(self, o: Rational) -> Option<Rational> {
        Some(self + o)
    }

    /// `self - o`, always `Some` (see [`Rational::checked_add`]).
    pub fn checked_sub(self, o: Rational) -> Option<Rational> {
        Some(self - o)
    }

    /// `self * o`, always `Some` (see [`Rational::checked_add`]).
    pub fn checked_mul(self, o: Rational) -> Option<Rational> {
        Some(self * o)
    }

    /// `-self`, always `Some` (see [`Rational::checked_add`]).
    pub fn checked_neg(self) -> Option<Rational> {
        Some(-self)
    }

    /// Quotient; `None` on division by zero.
    pub fn checked_div(self, o: Rational) -> Option<Rational> {
        Some(self * o.checked_recip()?)
    }

    /// Reciprocal; `None` for zero.
    pub fn checked_recip(self) -> Option<Rational> {
        if self.is_zero() {
            return None;
        }
        if !self.is_big() {
            return Rational::new(self.den, self.num);
        }
        let (n, d) = self.to_big();
        Some(Rational::from_big(d, n))
    }

    /// Integer power by squaring (negative exponents for nonzero values); `None` for `0^n` with
    /// `n < 0`. The caller bounds the exponent (the size of the result grows with it).
    pub fn checked_powi(self, e: i32) -> Option<Rational> {
        let base = if e < 0 { self.checked_recip()? } else { self };
        if base.is_zero() || base.is_one() || e == 0 {
            return Some(if e == 0 { Rational::ONE } else { base });
        }
        let mut result = Rational::ONE;
        let mut square = base;
        let mut n = e.unsigned_abs();
        while n > 0 {
            if n & 1 == 1 {
                result = result * square;
            }
            n >>= 1;
            if n > 0 {
                square = square * square;
            }
        }
        Some(result)
    }

    /// The nearest `f64` (within a few ulps; `±inf` or 0 beyond the range of `f64`).
    pub fn to_f64(self) -> f64 {
        if !self.is_big() {
            return self.num as f64 / self.den as f64;
        }
        let (n, d) = self.to_big();
        // Scale the quotient to about 64 significant bits, then scale back by powers of two.
        let shift = 64 - (n.bits() as i64 - d.bits() as i64);
        let q = if shift >= 0 {
            (n << shift as usize) / d
        } else {
            n / (d << (-shift) as usize)
        };
        let mut v = q.to_f64().unwrap_or(f64::NAN);
        let mut s = -shift;
        while s != 0 {
            let step = s.clamp(-1000, 1000);
            v *= 2f64.powi(step as i32);
            s -= step;
        }
        v
    }

    /// Parse a Rust numeric literal's digits exactly: `2`, `0.5`, `1.25e-3`, `3e2`, `1_000`,
    /// `6.62607015e-34`. `None` if the text is not a plain decimal literal.
    pub fn parse_decimal(text: &str) -> Option<Rational> {
        let t: String = text.chars().filter(|c| *c != '_').collect();
        let (mantissa, exp) = match t.find(['e', 'E']) {
            Some(i) => (&t[..i], t[i + 1..].parse::<i64>().ok()?),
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
        let digits: BigInt = format!("0{int_part}{frac_part}").parse().ok()?;
        let scale = exp.checked_sub(frac_part.len() as i64)?;
        let power = BigInt::from(10).pow(u32::try_from(scale.unsigned_abs()).ok()?);
        Some(if scale >= 0 {
            Rational::from_big(digits * power, BigInt::one())
        } else {
            Rational::from_big(digits, power)
        })
    }

    /// The exact square root, if this is the square of a rational.
    pub fn sqrt_exact(self) -> Option<Rational> {
        if self.is_negative() {
            return None;
        }
        let (n, d) = self.to_big();
        let (rn, rd) = (n.sqrt(), d.sqrt());
        (&rn * &rn == n && &rd * &rd == d).then(|| Rational::from_big(rn, rd))
    }

    /// `f(a, b)` on small values if it does not overflow, else `g` on big ones.
    fn small_or(
        self,
        o: Rational,
        small: impl Fn(i128, i128, i128, i128) -> Option<Rational>,
        big: impl Fn(BigInt, BigInt, BigInt, BigInt) -> Rational,
    ) -> Rational {
        if !self.is_big() && !o.is_big() {
            if let Some(r) = small(self.num, self.den, o.num, o.den) {
                return r;
            }
        }
        let ((a, b), (c, d)) = (self.to_big(), o.to_big());
        big(a, b, c, d)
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
        if !self.is_big() && !other.is_big() {
            if let (Some(l), Some(r)) = (
                self.num.checked_mul(other.den),
                other.num.checked_mul(self.den),
            ) {
                return l.cmp(&r);
            }
        }
        let ((a, b), (c, d)) = (self.to_big(), other.to_big());
        (a * d).cmp(&(c * b))
    }
}

impl fmt::Display for Rational {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (n, d) = self.to_big();
        if d.is_one() {
            write!(f, "{n}")
        } else {
            write!(f, "{n}/{d}")
        }
    }
}

impl fmt::Debug for Rational {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(self, f)
    }
}

impl std::ops::Add for Rational {
    type Output = Rational;
    fn add(self, o: Rational) -> Rational {
        self.small_or(
            o,
            |a, b, c, d| {
                let g = gcd(b, d) as i128;
                let lhs = a.checked_mul(d / g)?;
                let rhs = c.checked_mul(b / g)?;
                let den = (b / g).checked_mul(d)?;
                Rational::new(lhs.checked_add(rhs)?, den)
            },
            |a, b, c, d| Rational::from_big(a * &d + c * &b, b * d),
        )
    }
}

impl std::ops::Sub for Rational {
    type Output = Rational;
    fn sub(self, o: Rational) -> Rational {
        self + (-o)
    }
}

impl std::ops::Neg for Rational {
    type Output = Rational;
    fn neg(self) -> Rational {
        match (self.is_big(), self.num.checked_neg()) {
            (false, Some(n)) => Rational {
                num: n,
                den: self.den,
            },
            _ => {
                let (n, d) = self.to_big();
                Rational::from_big(-n, d)
            }
        }
    }
}

impl std::ops::Mul for Rational {
    type Output = Rational;
    fn mul(self, o: Rational) -> Rational {
        self.small_or(
            o,
            |a, b, c, d| {
                let g1 = (gcd(a, d) as i128).max(1);
                let g2 = (gcd(c, b) as i128).max(1);
                let num = (a / g1).checked_mul(c / g2)?;
                let den = (b / g2).checked_mul(d / g1)?;
                Rational::new(num, den)
            },
            |a, b, c, d| Rational::from_big(a * c, b * d),
        )
    }
}

impl std::ops::Div for Rational {
    type Output = Rational;
    /// Panics on division by zero (use [`Rational::checked_div`] for user input).
    fn div(self, o: Rational) -> Rational {
        self.checked_div(o).expect("rational division by zero")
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
        assert_eq!(
            r(i128::MIN, -1).to_string(),
            "170141183460469231731687303715884105728"
        );
    }

    #[test]
    fn arithmetic_is_exact() {
        assert_eq!(r(1, 3) + r(1, 6), r(1, 2));
        assert_eq!(r(1, 3) - r(1, 2), r(-1, 6));
        assert_eq!(r(2, 3) * r(9, 4), r(3, 2));
        assert_eq!(r(2, 3) / r(4, 9), r(3, 2));
        assert_eq!(r(2, 3).checked_powi(-2), Some(r(9, 4)));
        assert!(Rational::ZERO.checked_recip().is_none());
        assert!(Rational::ZERO.checked_powi(-1).is_none());
        assert!(r(1, 2) < r(2, 3));
        assert_eq!(r(9, 4).sqrt_exact(), Some(r(3, 2)));
        assert_eq!(r(2, 1).sqrt_exact(), None);
    }

    /// Past i128 the values move to big integers and come back when they fit again; the
    /// expected values are written out in decimal (independent of the code).
    #[test]
    fn no_overflow_past_i128() {
        let big = Rational::int(i128::MAX / 2 + 1);
        let four_times = big * Rational::int(4);
        assert_eq!(
            four_times.to_string(),
            "340282366920938463463374607431768211456"
        );
        assert_eq!(four_times / Rational::int(4), big);
        assert_eq!((big + big) - big, big);
        let tiny = Rational::parse_decimal("1e-40").unwrap();
        assert_eq!(tiny.to_string(), format!("1/1{}", "0".repeat(40)));
        assert_eq!(
            tiny * Rational::parse_decimal("1e40").unwrap(),
            Rational::ONE
        );
        assert!(tiny < big && -big < tiny && tiny > Rational::ZERO);
        assert_eq!(Rational::int(2).checked_powi(200).unwrap().bits(), 201);
        // Equal big values are equal as values, built two ways.
        let a = Rational::int(10).checked_powi(50).unwrap();
        let b = Rational::parse_decimal("1e50").unwrap();
        assert_eq!(a, b);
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
        let h = Rational::parse_decimal("6.62607015e-34").unwrap();
        // 662607015 / 10^42 in lowest terms (662607015 = 5 · 132521403).
        assert_eq!(h.to_string(), format!("132521403/2{}", "0".repeat(41)));
        // Planck's constant as f64 is the literal's own f64 (CODATA 2018, exact by definition).
        assert_eq!(h.to_f64(), 6.62607015e-34);
        assert_eq!(
            Rational::parse_decimal("9.1093837015e-31")
                .unwrap()
                .to_f64(),
            9.1093837015e-31
        );
        assert_eq!(Rational::parse_decimal("2e200").unwrap().to_f64(), 2e200);
        assert_eq!(Rational::parse_decimal("1e40").unwrap().to_f64(), 1e40);
    }
}

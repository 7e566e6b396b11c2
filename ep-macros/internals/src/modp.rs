//! Arithmetic modulo the Mersenne prime `2^61 - 1`: the one copy, used by the symbolic engine's
//! evaluation (the randomized exact zero test) and by the derivation's linear algebra over the
//! prime (ranks and solves at random points).
//!
//! Evaluating a nonzero rational function of total degree `d` at a uniformly random point
//! modulo `p` gives zero with probability at most `d / p` (Schwartz–Zippel); with
//! `p = 2^61 - 1` and the degrees met here one trial errs with probability below 1e-15, and
//! every test uses several independent trials.

use crate::rational::Rational;

/// The modulus, `2^61 - 1`.
pub const PRIME: u64 = (1u64 << 61) - 1;

/// `a + b mod PRIME` (for `a, b < PRIME`).
pub fn add(a: u64, b: u64) -> u64 {
    (a + b) % PRIME
}

/// `a - b mod PRIME` (for `a, b < PRIME`).
pub fn sub(a: u64, b: u64) -> u64 {
    (a + PRIME - b) % PRIME
}

/// `a * b mod PRIME`.
pub fn mul(a: u64, b: u64) -> u64 {
    ((a as u128 * b as u128) % PRIME as u128) as u64
}

/// `a^n mod PRIME` by squaring.
pub fn pow(a: u64, mut n: u64) -> u64 {
    let mut result = 1u64;
    let mut base = a % PRIME;
    while n > 0 {
        if n & 1 == 1 {
            result = mul(result, base);
        }
        base = mul(base, base);
        n >>= 1;
    }
    result
}

/// `a^-1 mod PRIME` (Fermat), `None` for zero.
pub fn inv(a: u64) -> Option<u64> {
    let a = a % PRIME;
    (a != 0).then(|| pow(a, PRIME - 2))
}

/// `r mod PRIME`; `None` if the prime divides the denominator.
pub fn from_rational(r: Rational) -> Option<u64> {
    let p = PRIME as i128;
    let (n, d) = match r.small_parts() {
        Some((n, d)) => (n.rem_euclid(p) as u64, d.rem_euclid(p) as u64),
        None => {
            let (n, d) = r.to_big();
            let big_p = num_bigint::BigInt::from(PRIME);
            let reduce = |x: num_bigint::BigInt| {
                num_traits::ToPrimitive::to_u64(&num_integer::Integer::mod_floor(&x, &big_p))
                    .expect("a residue is below the prime")
            };
            (reduce(n), reduce(d))
        }
    };
    Some(mul(n, inv(d)?))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn field_identities() {
        let a = 123_456_789u64;
        assert_eq!(mul(a, inv(a).unwrap()), 1);
        assert!(inv(0).is_none());
        assert!(inv(PRIME).is_none());
        assert_eq!(add(PRIME - 1, 2), 1);
        assert_eq!(sub(1, 2), PRIME - 1);
        assert_eq!(pow(2, 61), 1, "2^61 = 1 mod 2^61 - 1");
        // 1/2 mod p is (p + 1) / 2.
        let half = Rational::new(1, 2).unwrap();
        assert_eq!(from_rational(half), Some(PRIME.div_ceil(2)));
        let minus_one = Rational::int(-1);
        assert_eq!(from_rational(minus_one), Some(PRIME - 1));
    }
}

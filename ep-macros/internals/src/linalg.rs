//! Exact linear algebra over [`Rational`] for the compile-time checks: matrix products and
//! commutators (representation property, built-in structure constants) and a linear solve
//! (expressing a commutator back in a basis of matrices).
//!
//! Every operation is checked: `None` means an intermediate number left `i128`, which can only
//! happen for absurdly large user coefficients and is reported as a compile error by the caller,
//! never as a panic.

use crate::checked::Matrix;
use crate::rational::Rational;

/// The `rows × cols` zero matrix.
pub fn zeros(rows: usize, cols: usize) -> Matrix {
    vec![vec![Rational::ZERO; cols]; rows]
}

/// Whether every entry is zero.
pub fn is_zero(m: &Matrix) -> bool {
    m.iter().all(|row| row.iter().all(|x| x.is_zero()))
}

/// `a * b` for square matrices of the same size.
pub fn mul(a: &Matrix, b: &Matrix) -> Option<Matrix> {
    let n = a.len();
    let mut out = zeros(n, n);
    for i in 0..n {
        for k in 0..n {
            let aik = a[i][k];
            if aik.is_zero() {
                continue;
            }
            for j in 0..n {
                out[i][j] = out[i][j].checked_add(aik.checked_mul(b[k][j])?)?;
            }
        }
    }
    Some(out)
}

/// `a - b`.
pub fn sub(a: &Matrix, b: &Matrix) -> Option<Matrix> {
    a.iter()
        .zip(b)
        .map(|(ra, rb)| ra.iter().zip(rb).map(|(x, y)| x.checked_sub(*y)).collect())
        .collect()
}

/// `a b - b a`.
pub fn commutator(a: &Matrix, b: &Matrix) -> Option<Matrix> {
    sub(&mul(a, b)?, &mul(b, a)?)
}

/// `sum_k coeffs[k] * mats[k]` (all `n × n`; `n` given for an empty list).
pub fn combination(coeffs: &[Rational], mats: &[Matrix], n: usize) -> Option<Matrix> {
    let mut out = zeros(n, n);
    for (c, m) in coeffs.iter().zip(mats) {
        if c.is_zero() {
            continue;
        }
        for i in 0..n {
            for j in 0..n {
                out[i][j] = out[i][j].checked_add(c.checked_mul(m[i][j])?)?;
            }
        }
    }
    Some(out)
}

/// The outcome of solving `sum_k x_k basis[k] = target`.
#[derive(Debug, PartialEq)]
pub enum Solve {
    /// The unique (or a particular, if the basis is dependent) solution.
    Solution(Vec<Rational>),
    /// `target` is not in the span of the basis.
    NotInSpan,
    /// An intermediate number overflowed.
    Overflow,
}

/// Solve `sum_k x_k basis[k] = target` exactly, the matrices flattened to vectors, by Gaussian
/// elimination. Free variables (a dependent basis) are set to zero.
pub fn express_in_basis(basis: &[Matrix], target: &Matrix) -> Solve {
    let flat = |m: &Matrix| m.iter().flatten().copied().collect::<Vec<_>>();
    let cols: Vec<Vec<Rational>> = basis.iter().map(flat).collect();
    let rhs = flat(target);
    let rows = rhs.len();
    let n = cols.len();
    // Augmented matrix, row-major: rows × (n + 1).
    let mut a: Vec<Vec<Rational>> = (0..rows)
        .map(|r| {
            let mut row: Vec<Rational> = cols.iter().map(|c| c[r]).collect();
            row.push(rhs[r]);
            row
        })
        .collect();
    let mut pivots = Vec::new();
    let mut r = 0;
    for c in 0..n {
        let Some(p) = (r..rows).find(|&i| !a[i][c].is_zero()) else {
            continue;
        };
        a.swap(r, p);
        let Some(inv) = a[r][c].checked_recip() else {
            return Solve::Overflow;
        };
        for x in a[r].iter_mut() {
            match x.checked_mul(inv) {
                Some(v) => *x = v,
                None => return Solve::Overflow,
            }
        }
        for i in 0..rows {
            if i == r || a[i][c].is_zero() {
                continue;
            }
            let f = a[i][c];
            let pivot_row = a[r].clone();
            for (x, p) in a[i].iter_mut().zip(&pivot_row) {
                let Some(v) = f.checked_mul(*p).and_then(|t| x.checked_sub(t)) else {
                    return Solve::Overflow;
                };
                *x = v;
            }
        }
        pivots.push(c);
        r += 1;
    }
    if a[r..].iter().any(|row| !row[n].is_zero()) {
        return Solve::NotInSpan;
    }
    let mut x = vec![Rational::ZERO; n];
    for (row, &c) in pivots.iter().enumerate() {
        x[c] = a[row][n];
    }
    Solve::Solution(x)
}

/// A matrix printed as `[[a, b], [c, d]]` for error messages.
pub fn format_matrix(m: &Matrix) -> String {
    let rows: Vec<String> = m
        .iter()
        .map(|row| {
            let entries: Vec<String> = row.iter().map(|x| x.to_string()).collect();
            format!("[{}]", entries.join(", "))
        })
        .collect();
    format!("[{}]", rows.join(", "))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn m(rows: &[&[i128]]) -> Matrix {
        rows.iter()
            .map(|r| r.iter().map(|&x| Rational::int(x)).collect())
            .collect()
    }

    #[test]
    fn products_and_commutators() {
        let a = m(&[&[0, 1], &[0, 0]]);
        let b = m(&[&[0, 0], &[1, 0]]);
        assert_eq!(mul(&a, &b).unwrap(), m(&[&[1, 0], &[0, 0]]));
        assert_eq!(commutator(&a, &b).unwrap(), m(&[&[1, 0], &[0, -1]]));
        assert!(is_zero(&commutator(&a, &a).unwrap()));
    }

    #[test]
    fn solves_in_a_basis() {
        let basis = [m(&[&[1, 0], &[0, 0]]), m(&[&[0, 1], &[1, 0]])];
        let target = m(&[&[3, -2], &[-2, 0]]);
        assert_eq!(
            express_in_basis(&basis, &target),
            Solve::Solution(vec![Rational::int(3), Rational::int(-2)])
        );
        let outside = m(&[&[0, 1], &[0, 0]]);
        assert_eq!(express_in_basis(&basis, &outside), Solve::NotInSpan);
    }

    #[test]
    fn products_past_i128_are_exact() {
        let big = Rational::int(i128::MAX / 2);
        let a = vec![vec![big, big], vec![big, big]];
        let product = mul(&a, &a).expect("exact arithmetic has no overflow");
        // Each entry is 2·big², far past i128.
        assert_eq!(product[0][1] / big / big, Rational::int(2));
    }

    #[test]
    fn formats() {
        let a = vec![vec![Rational::new(1, 2).unwrap(), Rational::int(-1)]];
        assert_eq!(format_matrix(&a), "[[1/2, -1]]");
    }
}

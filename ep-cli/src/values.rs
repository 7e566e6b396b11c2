//! Parsers for the values the command line takes: numbers in their domains, `NAME=VALUE`
//! assignments, states, sweeps and equilibrium specifications. Each returns a message that
//! names the offending text, which clap puts on the one error line.

use crate::errors::closest;
use ep_core::Method;

/// A finite number.
pub fn number(s: &str) -> Result<f64, String> {
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("`{s}` is not a number"))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("`{s}` is not finite"))
    }
}

/// A finite number `> 0` (step sizes, tolerances).
pub fn positive(s: &str) -> Result<f64, String> {
    let v = number(s)?;
    if v > 0.0 {
        Ok(v)
    } else {
        Err(format!("must be > 0, got {v}"))
    }
}

/// A finite number `>= 0` (end times).
pub fn non_negative(s: &str) -> Result<f64, String> {
    let v = number(s)?;
    if v >= 0.0 {
        Ok(v)
    } else {
        Err(format!("must be >= 0, got {v}"))
    }
}

/// A count `>= 1` (`--record-every`, `--max-steps`); `1e7` is accepted for a whole number.
pub fn count(s: &str) -> Result<usize, String> {
    let t = s.trim();
    let v: usize = match t.parse() {
        Ok(v) => v,
        Err(_) => match t.parse::<f64>() {
            Ok(x) if x.is_finite() && x >= 0.0 && x.fract() == 0.0 && x < usize::MAX as f64 => {
                x as usize
            }
            Ok(x) if x.is_finite() && x.fract() == 0.0 && x > 0.0 => {
                return Err(format!("`{s}` is too large"))
            }
            _ => return Err(format!("`{s}` is not a whole number")),
        },
    };
    if v >= 1 {
        Ok(v)
    } else {
        Err("must be >= 1".to_string())
    }
}

/// `X,Y`: two names (state components, for `ep section --axes`).
pub fn name_pair(s: &str) -> Result<(String, String), String> {
    match s.split(',').map(str::trim).collect::<Vec<_>>().as_slice() {
        [x, y] if !x.is_empty() && !y.is_empty() => Ok((x.to_string(), y.to_string())),
        _ => Err(format!("`{s}` is not two names X,Y")),
    }
}

/// `NAME=VALUE` with a finite number as the value.
pub fn assignment(s: &str) -> Result<(String, f64), String> {
    let (name, value) = s
        .split_once('=')
        .ok_or_else(|| format!("expected NAME=VALUE, got `{s}`"))?;
    let name = name.trim();
    if name.is_empty() {
        return Err(format!("missing name in `{s}`"));
    }
    let value = number(value).map_err(|e| format!("{e} (in `{s}`)"))?;
    Ok((name.to_string(), value))
}

/// Comma-separated finite numbers, e.g. `0.4,-0.3,2`.
pub fn state(s: &str) -> Result<Vec<f64>, String> {
    s.split(',').map(number).collect()
}

/// An integration method by name, with the closest names on a typo.
pub fn method(s: &str) -> Result<Method, String> {
    s.parse::<Method>().map_err(|_| {
        let names: Vec<&str> = Method::ALL.iter().map(|m| m.name()).collect();
        let hint = match closest(s, &names).as_slice() {
            [] => String::new(),
            close => format!("; did you mean `{}`?", close.join("` or `")),
        };
        format!("unknown method `{s}`{hint} (valid: {})", names.join(", "))
    })
}

/// `--sweep NAME=FROM..TO`.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepSpec {
    /// The parameter swept: a system parameter or one of the equilibrium family's.
    pub name: String,
    /// One end of the interval.
    pub from: f64,
    /// The other end.
    pub to: f64,
}

/// Parse `NAME=FROM..TO` (ends finite and distinct).
pub fn sweep(s: &str) -> Result<SweepSpec, String> {
    let (name, range) = s
        .split_once('=')
        .ok_or_else(|| format!("expected NAME=FROM..TO, got `{s}`"))?;
    let (from, to) = range
        .split_once("..")
        .ok_or_else(|| format!("expected a range FROM..TO after `=`, got `{range}`"))?;
    // `0...10` would otherwise read as 0..0.1: a dot next to `..` is a malformed range.
    if from.trim_end().ends_with('.') || to.trim_start().starts_with('.') || to.contains("..") {
        return Err(format!(
            "malformed range `{range}`: expected FROM..TO with two dots, e.g. 0..10"
        ));
    }
    let (from, to) = (number(from)?, number(to)?);
    if from == to {
        return Err(format!("the ends of `{range}` must differ"));
    }
    let name = name.trim();
    if name.is_empty() {
        return Err(format!("missing parameter name in `{s}`"));
    }
    Ok(SweepSpec {
        name: name.to_string(),
        from,
        to,
    })
}

/// `--equilibrium [FAMILY][,NAME=VALUE]...`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct EquilibriumSpec {
    /// The family's name; `None` means the system's first (default) family.
    pub family: Option<String>,
    /// Values for the family's parameters.
    pub args: Vec<(String, f64)>,
}

/// Parse `upright`, `upright,spin=5`, `axis=2,spin=1` (no family name: the default family).
pub fn equilibrium(s: &str) -> Result<EquilibriumSpec, String> {
    let mut spec = EquilibriumSpec::default();
    for (k, item) in s.split(',').map(str::trim).enumerate() {
        if item.contains('=') {
            spec.args.push(assignment(item)?);
        } else if k == 0 && !item.is_empty() {
            spec.family = Some(item.to_string());
        } else {
            return Err(format!(
                "expected NAME=VALUE after the family name, got `{item}` in `{s}`"
            ));
        }
    }
    Ok(spec)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_and_domains() {
        assert_eq!(number(" 1e-3 "), Ok(1e-3));
        assert!(number("abc").unwrap_err().contains("`abc` is not a number"));
        assert!(number("nan").unwrap_err().contains("not finite"));
        assert!(positive("0").is_err() && positive("-1").is_err() && positive("2").is_ok());
        assert!(non_negative("0").is_ok() && non_negative("-0.5").is_err());
        assert_eq!(count("3"), Ok(3));
        assert!(count("0").is_err() && count("1.5").is_err());
        assert_eq!(count("1e7"), Ok(10_000_000));
        assert!(count("1e300").unwrap_err().contains("too large"));
        assert!(count("-3").is_err() && count("nan").is_err() && count("inf").is_err());
    }

    #[test]
    fn assignments_states_methods() {
        assert_eq!(assignment("chi1=-0.1"), Ok(("chi1".to_string(), -0.1)));
        assert!(assignment("i1").unwrap_err().contains("NAME=VALUE"));
        assert!(assignment("i1=x")
            .unwrap_err()
            .contains("`x` is not a number"));
        assert_eq!(state("1,-2, 3e0"), Ok(vec![1.0, -2.0, 3.0]));
        assert!(state("1,,2").is_err());
        assert_eq!(method("gauss6"), Ok(Method::Gauss6));
        assert!(method("gauss5")
            .unwrap_err()
            .contains("did you mean `gauss4` or `gauss6`?"));
    }

    #[test]
    fn sweeps_and_equilibria() {
        let s = sweep("spin=0..10").unwrap();
        assert_eq!((s.name.as_str(), s.from, s.to), ("spin", 0.0, 10.0));
        assert_eq!(sweep("i1=-1.5..2.5").unwrap().from, -1.5);
        assert!(sweep("spin=1..1").is_err());
        assert!(sweep("spin=0-10").is_err());
        // Three dots once read as 0..0.1: a dot next to `..` is refused.
        for bad in [
            "spin=0...10",
            "spin=0. ..10",
            "spin=0..10..20",
            "spin=0....10",
        ] {
            assert!(sweep(bad).unwrap_err().contains("malformed range"), "{bad}");
        }
        assert_eq!(sweep("spin=-10..-0.5").unwrap().to, -0.5);
        let e = equilibrium("upright,spin=5").unwrap();
        assert_eq!(e.family.as_deref(), Some("upright"));
        assert_eq!(e.args, vec![("spin".to_string(), 5.0)]);
        let e = equilibrium("axis=2,spin=1").unwrap();
        assert_eq!(e.family, None);
        assert_eq!(e.args.len(), 2);
        assert!(equilibrium("upright,hanging").is_err());
    }
}

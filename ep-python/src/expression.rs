//! Event expressions: a string such as `"p2"` or `"p1 * p1 / i1 - 0.5 * t"` compiled once
//! into a tree over the state's components (by index), the system's parameters (their values
//! when the run starts) and the time `t`, then evaluated at every step with no allocation and
//! no call into Python.
//!
//! The syntax is the attribute language's (`+ - * /`, unary minus, parentheses, numeric
//! literals, `.powi(n)`, `.sqrt()`, `.sin()`, `.cos()`, `.exp()`, `.ln()`), so an event reads
//! like the declaration it watches; a mistake is a `ValueError` naming the column and, for an
//! unknown name, the names there are.

use crate::errors::bad_input;
use pyo3::PyResult;

/// A compiled expression.
#[derive(Debug, Clone, PartialEq)]
pub enum Expr {
    /// A number (a literal, or a parameter's value).
    Const(f64),
    /// The state's component `k`.
    State(usize),
    /// The time.
    Time,
    /// `-a`.
    Neg(Box<Expr>),
    /// `a op b`.
    Binary(BinOp, Box<Expr>, Box<Expr>),
    /// `a.powi(n)`.
    Powi(Box<Expr>, i32),
    /// `a.f()`.
    Call(Func, Box<Expr>),
}

/// The four operations.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BinOp {
    Add,
    Sub,
    Mul,
    Div,
}

/// The functions (methods) of the language, but `powi`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Func {
    Sqrt,
    Sin,
    Cos,
    Exp,
    Ln,
}

impl Expr {
    /// The value at `(t, x)`.
    pub fn eval(&self, t: f64, x: &[f64]) -> f64 {
        match self {
            Expr::Const(v) => *v,
            Expr::State(k) => x[*k],
            Expr::Time => t,
            Expr::Neg(a) => -a.eval(t, x),
            Expr::Binary(op, a, b) => {
                let (a, b) = (a.eval(t, x), b.eval(t, x));
                match op {
                    BinOp::Add => a + b,
                    BinOp::Sub => a - b,
                    BinOp::Mul => a * b,
                    BinOp::Div => a / b,
                }
            }
            Expr::Powi(a, n) => a.eval(t, x).powi(*n),
            Expr::Call(f, a) => {
                let a = a.eval(t, x);
                match f {
                    Func::Sqrt => a.sqrt(),
                    Func::Sin => a.sin(),
                    Func::Cos => a.cos(),
                    Func::Exp => a.exp(),
                    Func::Ln => a.ln(),
                }
            }
        }
    }
}

/// The names an expression may use: the state's components (by position) and the
/// parameters with their values; `t` is the time unless the state has a component `t`.
pub struct Scope<'a> {
    /// The state components' names.
    pub state: &'a [&'a str],
    /// The parameters and their values.
    pub parameters: &'a [(&'a str, f64)],
}

impl Scope<'_> {
    fn lookup(&self, name: &str) -> Option<Expr> {
        if let Some(k) = self.state.iter().position(|s| *s == name) {
            return Some(Expr::State(k));
        }
        if let Some((_, v)) = self.parameters.iter().find(|(p, _)| *p == name) {
            return Some(Expr::Const(*v));
        }
        (name == "t").then_some(Expr::Time)
    }

    fn names(&self) -> String {
        let params: Vec<&str> = self.parameters.iter().map(|(p, _)| *p).collect();
        format!(
            "the state components ({}), the parameters ({}) and the time t",
            self.state.join(", "),
            if params.is_empty() {
                "none".to_string()
            } else {
                params.join(", ")
            }
        )
    }
}

/// `text` compiled in `scope`; `what` (e.g. "event `up`") opens an error's message.
pub fn compile(text: &str, scope: &Scope<'_>, what: &str) -> PyResult<Expr> {
    let mut p = Parser {
        chars: text.chars().collect(),
        at: 0,
        scope,
    };
    let fail = |e: ParseError| {
        bad_input(format!(
            "{what}: {} at column {} of `{text}`",
            e.message,
            e.at + 1
        ))
    };
    let expr = p.sum().map_err(fail)?;
    p.skip_space();
    if p.at < p.chars.len() {
        return Err(fail(ParseError {
            at: p.at,
            message: format!("unexpected `{}`", p.chars[p.at]),
        }));
    }
    Ok(expr)
}

struct ParseError {
    at: usize,
    message: String,
}

struct Parser<'a> {
    chars: Vec<char>,
    at: usize,
    scope: &'a Scope<'a>,
}

type Parsed = Result<Expr, ParseError>;

impl Parser<'_> {
    fn skip_space(&mut self) {
        while self.chars.get(self.at).is_some_and(|c| c.is_whitespace()) {
            self.at += 1;
        }
    }

    fn peek(&mut self) -> Option<char> {
        self.skip_space();
        self.chars.get(self.at).copied()
    }

    fn error<T>(&self, message: impl Into<String>) -> Result<T, ParseError> {
        Err(ParseError {
            at: self.at,
            message: message.into(),
        })
    }

    fn expect(&mut self, c: char) -> Result<(), ParseError> {
        if self.peek() == Some(c) {
            self.at += 1;
            Ok(())
        } else {
            self.error(format!("expected `{c}`"))
        }
    }

    /// `term (('+' | '-') term)*`, left to right.
    fn sum(&mut self) -> Parsed {
        let mut acc = self.product()?;
        while let Some(c @ ('+' | '-')) = self.peek() {
            self.at += 1;
            let op = if c == '+' { BinOp::Add } else { BinOp::Sub };
            acc = Expr::Binary(op, Box::new(acc), Box::new(self.product()?));
        }
        Ok(acc)
    }

    /// `unary (('*' | '/') unary)*`, left to right.
    fn product(&mut self) -> Parsed {
        let mut acc = self.unary()?;
        while let Some(c @ ('*' | '/')) = self.peek() {
            self.at += 1;
            let op = if c == '*' { BinOp::Mul } else { BinOp::Div };
            acc = Expr::Binary(op, Box::new(acc), Box::new(self.unary()?));
        }
        Ok(acc)
    }

    fn unary(&mut self) -> Parsed {
        if self.peek() == Some('-') {
            self.at += 1;
            return Ok(Expr::Neg(Box::new(self.unary()?)));
        }
        self.postfix()
    }

    /// A primary followed by method calls.
    fn postfix(&mut self) -> Parsed {
        let mut acc = self.primary()?;
        while self.peek() == Some('.') {
            self.at += 1;
            let name = self.word();
            self.expect('(')?;
            acc = match name.as_str() {
                "powi" => {
                    let n = self.integer()?;
                    Expr::Powi(Box::new(acc), n)
                }
                "sqrt" => Expr::Call(Func::Sqrt, Box::new(acc)),
                "sin" => Expr::Call(Func::Sin, Box::new(acc)),
                "cos" => Expr::Call(Func::Cos, Box::new(acc)),
                "exp" => Expr::Call(Func::Exp, Box::new(acc)),
                "ln" => Expr::Call(Func::Ln, Box::new(acc)),
                other => {
                    return self.error(format!(
                        "unknown method `.{other}()`: the methods are .powi(n), .sqrt(), .sin(), .cos(), .exp() and .ln()"
                    ))
                }
            };
            self.expect(')')?;
        }
        Ok(acc)
    }

    fn word(&mut self) -> String {
        self.skip_space();
        let start = self.at;
        while self
            .chars
            .get(self.at)
            .is_some_and(|c| c.is_alphanumeric() || *c == '_')
        {
            self.at += 1;
        }
        self.chars[start..self.at].iter().collect()
    }

    fn integer(&mut self) -> Result<i32, ParseError> {
        let negative = self.peek() == Some('-');
        if negative {
            self.at += 1;
        }
        let start = self.at;
        let digits = self.word();
        match digits.parse::<i32>() {
            Ok(n) if digits.chars().all(|c| c.is_ascii_digit()) => {
                Ok(if negative { -n } else { n })
            }
            _ => {
                self.at = start;
                self.error(".powi takes a whole number")
            }
        }
    }

    fn number(&mut self) -> Parsed {
        let start = self.at;
        let mut seen_exponent = false;
        while let Some(&c) = self.chars.get(self.at) {
            let sign_of_exponent = (c == '+' || c == '-')
                && seen_exponent
                && matches!(self.chars.get(self.at - 1), Some('e' | 'E'));
            if c.is_ascii_digit() || c == '.' || c == '_' || sign_of_exponent {
                self.at += 1;
            } else if (c == 'e' || c == 'E') && !seen_exponent {
                seen_exponent = true;
                self.at += 1;
            } else {
                break;
            }
        }
        // `2.powi(3)` is not a literal `2.` followed by `powi`: give the dot back.
        if self.chars.get(self.at - 1) == Some(&'.')
            && self.chars.get(self.at).is_some_and(|c| c.is_alphabetic())
        {
            self.at -= 1;
        }
        let text: String = self.chars[start..self.at]
            .iter()
            .filter(|c| **c != '_')
            .collect();
        match text.parse::<f64>() {
            Ok(v) => Ok(Expr::Const(v)),
            Err(_) => {
                self.at = start;
                self.error(format!("`{text}` is not a number"))
            }
        }
    }

    fn primary(&mut self) -> Parsed {
        match self.peek() {
            Some('(') => {
                self.at += 1;
                let inner = self.sum()?;
                self.expect(')')?;
                Ok(inner)
            }
            Some(c) if c.is_ascii_digit() || c == '.' => self.number(),
            Some(c) if c.is_alphabetic() || c == '_' => {
                let start = self.at;
                let name = self.word();
                self.scope.lookup(&name).ok_or_else(|| ParseError {
                    at: start,
                    message: format!(
                        "unknown name `{name}`: an event may use {}",
                        self.scope.names()
                    ),
                })
            }
            Some(c) => self.error(format!("unexpected `{c}`")),
            None => self.error("the expression ends too early"),
        }
    }
}

/// Whether `text` is a well-formed expression, whatever its names mean (checked when an
/// `ep.Event` is made, so a typo is reported at once; the names are checked against the
/// system when the run starts).
pub fn check_syntax(text: &str, what: &str) -> PyResult<()> {
    let words: Vec<&str> = text
        .split(|c: char| !(c.is_alphanumeric() || c == '_'))
        .filter(|w| w.starts_with(|c: char| c.is_alphabetic() || c == '_'))
        .collect();
    let scope = Scope {
        state: &words,
        parameters: &[],
    };
    compile(text, &scope, what).map(|_| ())
}

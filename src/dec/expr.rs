//! A small expression language for exact solutions `u(x, y)` (`poisson --exact "EXPR"`),
//! evaluated in any [`Elementary`] type, so that `f = −Δu` comes from second-order jets and
//! never from a hand derivation ([`super::norms::Solution`]), and so that its values can be
//! bounded rigorously. A decimal literal that is not exactly an f64 (`0.1`), `pi` and `e` are
//! constants within one ulp of their f64 roundings: the bounds are on the expression as written.
//!
//! Grammar (usual precedence; `^` binds tighter than unary minus and is right-associative):
//!
//! ```text
//! expr   := term (('+' | '-') term)*
//! term   := unary (('*' | '/') unary)*
//! unary  := '-' unary | power
//! power  := atom ('^' unary)?
//! atom   := number | 'x' | 'y' | 'r' | 'theta' | 'pi' | 'e' | name '(' expr (',' expr)? ')' | '(' expr ')'
//! ```
//!
//! Functions: `sin cos tan exp log sqrt sinh cosh tanh atan abs` and `pow(a, b)`. `r = √(x²+y²)`,
//! `theta` the polar angle in `[0, 2π)` ([`super::norms::polar_angle`]). `a^b` with a constant
//! integer `b` is an integer power (defined for negative `a`); otherwise `exp(b·log a)`.

use super::elementary::Elementary;
use std::f64::consts::PI;

#[derive(Clone, Debug, PartialEq)]
enum Node {
    /// A constant: its f64 value and whether that is exactly the number written.
    Num(f64, bool),
    X,
    Y,
    R,
    Theta,
    Neg(Box<Node>),
    Bin(char, Box<Node>, Box<Node>),
    Call(&'static str, Vec<Node>),
}

/// A parsed expression in `x`, `y` (and `r`, `theta`).
#[derive(Clone, Debug, PartialEq)]
pub struct Expr {
    source: String,
    root: Node,
}

const FUNCTIONS: [(&str, usize); 12] = [
    ("sin", 1),
    ("cos", 1),
    ("tan", 1),
    ("exp", 1),
    ("log", 1),
    ("sqrt", 1),
    ("sinh", 1),
    ("cosh", 1),
    ("tanh", 1),
    ("atan", 1),
    ("abs", 1),
    ("pow", 2),
];

struct Parser<'a> {
    s: &'a [u8],
    at: usize,
}

impl Parser<'_> {
    fn skip(&mut self) {
        while self.s.get(self.at).is_some_and(|c| c.is_ascii_whitespace()) {
            self.at += 1;
        }
    }
    fn peek(&mut self) -> Option<u8> {
        self.skip();
        self.s.get(self.at).copied()
    }
    fn eat(&mut self, c: u8) -> bool {
        if self.peek() == Some(c) {
            self.at += 1;
            true
        } else {
            false
        }
    }
    fn error<T>(&self, what: &str) -> Result<T, String> {
        Err(format!("column {}: {what}", self.at + 1))
    }
    /// A left-associative chain of `next`s joined by the operators in `ops`.
    fn chain(&mut self, ops: &[u8], next: fn(&mut Self) -> Result<Node, String>) -> Result<Node, String> {
        let mut left = next(self)?;
        while let Some(op) = self.peek().filter(|c| ops.contains(c)) {
            self.at += 1;
            left = Node::Bin(op as char, Box::new(left), Box::new(next(self)?));
        }
        Ok(left)
    }
    fn expr(&mut self) -> Result<Node, String> {
        self.chain(b"+-", Self::term)
    }
    fn term(&mut self) -> Result<Node, String> {
        self.chain(b"*/", Self::unary)
    }
    fn unary(&mut self) -> Result<Node, String> {
        if self.eat(b'-') {
            return Ok(Node::Neg(Box::new(self.unary()?)));
        }
        let base = self.atom()?;
        if self.eat(b'^') {
            return Ok(Node::Bin('^', Box::new(base), Box::new(self.unary()?)));
        }
        Ok(base)
    }
    fn atom(&mut self) -> Result<Node, String> {
        match self.peek() {
            None => self.error("unexpected end of the expression"),
            Some(b'(') => {
                self.at += 1;
                let e = self.expr()?;
                if !self.eat(b')') {
                    return self.error("expected ')'");
                }
                Ok(e)
            }
            Some(c) if c.is_ascii_digit() || c == b'.' => {
                let start = self.at;
                while self.s.get(self.at).is_some_and(|c| c.is_ascii_digit() || *c == b'.') {
                    self.at += 1;
                }
                // An exponent: 1e-3, 2.5E+4.
                if self.s.get(self.at).is_some_and(|c| *c == b'e' || *c == b'E')
                    && self.s.get(self.at + 1).is_some_and(|c| c.is_ascii_digit() || *c == b'-' || *c == b'+')
                {
                    self.at += 2;
                    while self.s.get(self.at).is_some_and(|c| c.is_ascii_digit()) {
                        self.at += 1;
                    }
                }
                let text = std::str::from_utf8(&self.s[start..self.at]).unwrap_or("");
                match text.parse::<f64>() {
                    Ok(v) => Ok(Node::Num(v, decimal_is_exactly(text, v))),
                    Err(_) => {
                        self.at = start;
                        self.error(&format!("{text:?} is not a number"))
                    }
                }
            }
            Some(c) if c.is_ascii_alphabetic() => {
                let start = self.at;
                while self.s.get(self.at).is_some_and(|c| c.is_ascii_alphanumeric() || *c == b'_') {
                    self.at += 1;
                }
                let name = std::str::from_utf8(&self.s[start..self.at]).unwrap_or("");
                match name {
                    "x" => return Ok(Node::X),
                    "y" => return Ok(Node::Y),
                    "r" => return Ok(Node::R),
                    "theta" => return Ok(Node::Theta),
                    "pi" => return Ok(Node::Num(PI, false)),
                    "e" => return Ok(Node::Num(std::f64::consts::E, false)),
                    _ => {}
                }
                let Some(&(f, arity)) = FUNCTIONS.iter().find(|(f, _)| *f == name) else {
                    self.at = start;
                    return self.error(&format!(
                        "unknown name {name:?} (variables x, y, r, theta; constants pi, e; functions {})",
                        FUNCTIONS.iter().map(|f| f.0).collect::<Vec<_>>().join(", ")
                    ));
                };
                if !self.eat(b'(') {
                    return self.error(&format!("expected '(' after {f}"));
                }
                let mut args = vec![self.expr()?];
                while self.eat(b',') {
                    args.push(self.expr()?);
                }
                if !self.eat(b')') {
                    return self.error("expected ')'");
                }
                if args.len() != arity {
                    return self.error(&format!("{f} takes {arity} argument(s), got {}", args.len()));
                }
                Ok(Node::Call(f, args))
            }
            Some(c) => self.error(&format!("unexpected {:?}", c as char)),
        }
    }
}

impl std::str::FromStr for Expr {
    type Err = crate::Failure;
    fn from_str(s: &str) -> Result<Expr, crate::Failure> {
        let mut p = Parser { s: s.as_bytes(), at: 0 };
        let root = p.expr().map_err(|e| format!("{s:?}: {e}"))?;
        if p.peek().is_some() {
            return Err(crate::Failure(format!("{s:?}: column {}: unexpected {:?} after the expression", p.at + 1, p.s[p.at] as char)));
        }
        Ok(Expr { source: s.to_string(), root })
    }
}

impl std::fmt::Display for Expr {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.source)
    }
}

/// Whether the decimal `text` (digits, an optional point, an optional exponent) is exactly `v`.
fn decimal_is_exactly(text: &str, v: f64) -> bool {
    use rug::{Integer, Rational};
    let lower = text.to_ascii_lowercase();
    let (mantissa, exponent) = lower.split_once('e').unwrap_or((&lower, "0"));
    let Ok(exponent) = exponent.parse::<i32>() else { return false };
    let (whole, fraction) = mantissa.split_once('.').unwrap_or((mantissa, ""));
    let Ok(digits) = format!("{whole}{fraction}").parse::<Integer>() else { return false };
    let Some(shift) = exponent.checked_sub(fraction.len() as i32).filter(|s| s.abs() <= 400) else { return false };
    let ten = Rational::from(rug::ops::Pow::pow(Integer::from(10), shift.unsigned_abs()));
    let value = if shift >= 0 { Rational::from(digits) * ten } else { Rational::from(digits) / ten };
    Rational::from_f64(v).is_some_and(|f| f == value)
}

fn eval<D: Elementary>(n: &Node, x: D, y: D) -> D {
    match n {
        Node::Num(v, true) => D::constant(*v),
        Node::Num(v, false) => D::approx_constant(*v),
        Node::X => x,
        Node::Y => y,
        Node::R => D::radius(x, y),
        Node::Theta => super::norms::polar_angle(x, y),
        Node::Neg(a) => -eval(a, x, y),
        Node::Bin(op, a, b) => {
            let u = eval(a, x.clone(), y.clone());
            match (op, &**b) {
                ('^', Node::Num(k, true)) if k.fract() == 0.0 && k.abs() <= 64.0 => u.powi(*k as i32),
                ('^', b) => (eval(b, x, y) * u.ln()).exp(),
                (op, b) => {
                    let v = eval(b, x, y);
                    match op {
                        '+' => u + v,
                        '-' => u - v,
                        '*' => u * v,
                        _ => u / v,
                    }
                }
            }
        }
        Node::Call(f, args) => {
            let a = eval(&args[0], x.clone(), y.clone());
            match *f {
                "sin" => a.sin(),
                "cos" => a.cos(),
                "tan" => a.tan(),
                "exp" => a.exp(),
                "log" => a.ln(),
                "sqrt" => a.sqrt(),
                "sinh" => a.sinh(),
                "cosh" => a.cosh(),
                "tanh" => a.tanh(),
                "atan" => a.atan(),
                "abs" => a.abs(),
                // pow: an integer power where the exponent is a constant integer, as for `^`.
                _ => match &args[1] {
                    Node::Num(k, true) if k.fract() == 0.0 && k.abs() <= 64.0 => a.powi(*k as i32),
                    b => (eval(b, x, y) * a.ln()).exp(),
                },
            }
        }
    }
}

impl Expr {
    /// The expression at `(x, y)` in any [`Elementary`] type.
    pub fn at<D: Elementary>(&self, x: D, y: D) -> D {
        eval(&self.root, x, y)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(s: &str, x: f64, y: f64) -> f64 {
        s.parse::<Expr>().unwrap().at(x, y)
    }

    #[test]
    fn precedence_and_functions() {
        assert_eq!(at("1 + 2 * 3", 0.0, 0.0), 7.0);
        assert_eq!(at("-2^2", 0.0, 0.0), -4.0);
        assert!((at("2^3^2", 0.0, 0.0) - 512.0).abs() < 1e-12); // right-associative: 2^(3^2)
        assert_eq!(at("(1 + 2) * 3 - 4 / 2", 0.0, 0.0), 7.0);
        assert_eq!(at("x^2 + y^2", 3.0, 4.0), 25.0);
        assert_eq!(at("r", 3.0, 4.0), 5.0);
        assert_eq!(at("pow(x, 2)", -3.0, 0.0), 9.0);
        assert!((at("pow(x, 0.5)", 4.0, 0.0) - 2.0).abs() < 1e-15);
        assert!((at("sin(pi*x)*sinh(pi*y)/sinh(pi)", 0.5, 1.0) - 1.0).abs() < 1e-15);
        assert!((at("theta", 1.0, -1e-9) - 2.0 * PI).abs() < 1e-8 && (at("theta", -1.0, 0.0) - PI).abs() < 1e-15);
        assert_eq!(at("1.5e-3 * 2E+2", 0.0, 0.0), 0.3);
        assert_eq!(at("abs(x - 5)", 2.0, 0.0), 3.0);
    }

    #[test]
    fn literals_know_whether_they_are_exact() {
        for (text, exact) in [("3", true), ("0.25", true), ("2.5E+4", true), ("1e-3", false), ("0.1", false), ("1.5e-3", false), ("0.5e1", true), ("123456789012345678901", false)] {
            let v: f64 = text.parse().unwrap();
            assert_eq!(decimal_is_exactly(text, v), exact, "{text}");
        }
    }

    #[test]
    fn errors_name_the_column() {
        for (s, says) in [
            ("sin(x", "column 6: expected ')'"),
            ("foo(x)", "column 1: unknown name \"foo\""),
            ("x +", "unexpected end"),
            ("pow(x)", "pow takes 2 argument(s), got 1"),
            ("x y", "column 3: unexpected 'y'"),
            ("1..2", "\"1..2\" is not a number"),
        ] {
            let e = s.parse::<Expr>().unwrap_err();
            assert!(e.0.contains(says), "{s}: {e}");
        }
    }
}

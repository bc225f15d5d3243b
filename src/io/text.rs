//! Shared helpers for line-oriented text formats: tokenized lines with their numbers, and
//! number parsing that names what was expected.

use super::{IoError, ParseError, ParseErrorKind};
use std::path::{Path, PathBuf};

/// One non-blank line: its 1-based number and its whitespace-separated tokens.
#[derive(Debug, Clone)]
pub(crate) struct Line<'a> {
    pub no: usize,
    pub tokens: Vec<&'a str>,
}

/// The non-blank lines of a text, with comments (from `comment` to the end of the line)
/// removed when `comment` is given. Any Unicode whitespace separates tokens.
pub(crate) struct Lines<'a> {
    pub path: PathBuf,
    lines: Vec<Line<'a>>,
    pos: usize,
    /// The number one past the last line, for "unexpected end of file".
    pub end_line: usize,
}

impl<'a> Lines<'a> {
    pub fn new(path: &Path, text: &'a str, comment: Option<char>) -> Self {
        let mut lines = Vec::new();
        let mut count = 0;
        for (i, raw) in text.lines().enumerate() {
            count = i + 1;
            let body = match comment {
                Some(c) => raw.split(c).next().unwrap_or(""),
                None => raw,
            };
            let tokens: Vec<&str> = body.split_whitespace().collect();
            if !tokens.is_empty() {
                lines.push(Line { no: i + 1, tokens });
            }
        }
        let end_line = if text.ends_with('\n') || count == 0 {
            count + 1
        } else {
            count.max(1)
        };
        Lines {
            path: path.to_path_buf(),
            lines,
            pos: 0,
            end_line,
        }
    }

    /// The next non-blank line, or an "unexpected end of file" error naming `expected`.
    pub fn next_or(&mut self, expected: &str) -> Result<Line<'a>, IoError> {
        match self.next() {
            Some(l) => Ok(l),
            None => Err(self.eof(expected)),
        }
    }

    pub fn eof(&self, expected: &str) -> IoError {
        self.error(
            self.end_line,
            ParseErrorKind::UnexpectedEof {
                expected: expected.to_string(),
            },
        )
    }

    pub fn error(&self, line: usize, kind: ParseErrorKind) -> IoError {
        IoError::Parse(ParseError {
            path: self.path.clone(),
            line,
            kind,
        })
    }
}

impl<'a> Iterator for Lines<'a> {
    type Item = Line<'a>;
    fn next(&mut self) -> Option<Line<'a>> {
        let l = self.lines.get(self.pos).cloned();
        if l.is_some() {
            self.pos += 1;
        }
        l
    }
}

/// A parse context: the file and line for error messages.
#[derive(Clone, Copy)]
pub(crate) struct At<'p> {
    pub path: &'p Path,
    pub line: usize,
}

impl At<'_> {
    pub fn err(&self, kind: ParseErrorKind) -> IoError {
        IoError::Parse(ParseError {
            path: self.path.to_path_buf(),
            line: self.line,
            kind,
        })
    }

    pub fn malformed(&self, expected: impl Into<String>, found: impl Into<String>) -> IoError {
        self.err(ParseErrorKind::Malformed {
            expected: expected.into(),
            found: found.into(),
        })
    }

    /// `expected` items of `what` were promised (by a header or a count) but `got` were found.
    pub fn count_mismatch(&self, what: impl Into<String>, expected: usize, got: usize) -> IoError {
        self.err(ParseErrorKind::CountMismatch {
            what: what.into(),
            expected,
            got,
        })
    }

    /// A finite f64. `what` names it in messages ("the x coordinate").
    pub fn f64(&self, token: Option<&str>, what: &'static str) -> Result<f64, IoError> {
        let Some(t) = token else {
            return Err(self.malformed(format!("{what} (a number)"), "end of line"));
        };
        match t.parse::<f64>() {
            Ok(x) if x.is_finite() => Ok(x),
            Ok(_) => Err(self.err(ParseErrorKind::NotFinite {
                what,
                found: t.to_string(),
            })),
            Err(_) => Err(self.malformed(format!("{what} (a number)"), t)),
        }
    }

    /// A signed integer (an index, a count, a tag).
    pub fn int(&self, token: Option<&str>, what: &str) -> Result<i64, IoError> {
        let Some(t) = token else {
            return Err(self.malformed(format!("{what} (an integer)"), "end of line"));
        };
        t.parse::<i64>()
            .map_err(|_| self.malformed(format!("{what} (an integer)"), t))
    }

    /// A non-negative count.
    pub fn count(&self, token: Option<&str>, what: &str) -> Result<usize, IoError> {
        let Some(t) = token else {
            return Err(self.malformed(format!("{what} (a non-negative integer)"), "end of line"));
        };
        t.parse::<usize>()
            .map_err(|_| self.malformed(format!("{what} (a non-negative integer)"), t))
    }

    /// Fails if tokens remain after position `used`.
    pub fn no_more(&self, tokens: &[&str], used: usize, expected: &str) -> Result<(), IoError> {
        if tokens.len() > used {
            return Err(self.malformed(
                format!("{expected} and nothing more"),
                format!("extra {:?}", tokens[used..].join(" ")),
            ));
        }
        Ok(())
    }
}

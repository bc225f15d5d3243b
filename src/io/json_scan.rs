//! The fast path of the JSON reader: one pass over the bytes of a well-formed mesh file that
//! parses the numbers in place and notes each element's line as it goes, with no intermediate
//! tree and no allocation per point.
//!
//! It accepts a subset of what [`super::json`]'s serde path accepts (the shape every writer of
//! mesh JSON produces) and reads it to the same values, bit for bit: numbers are checked against
//! JSON's grammar here and converted by the standard library's correctly rounded `f64` parser,
//! as serde_json's `float_roundtrip` conversion is correctly rounded. Anything else — a syntax
//! error, a duplicate key, a point of the wrong length, an index that is no i64, a number that
//! overflows — makes the scan give up ([`None`]), and the serde path then reads the file again
//! and says what is wrong, so every message is the one it always was.

use super::locations::{Loc, LocRuns};
use super::raw::RawTriangles;

/// What the scan read: the three arrays and the line where each point and triangle starts.
#[derive(Debug, Default, PartialEq)]
pub(super) struct Scanned {
    pub points: Vec<[f64; 2]>,
    pub point_lines: LocRuns,
    /// `None` when the key is absent or `null`.
    pub weights: Option<Vec<f64>>,
    pub triangles: RawTriangles,
    pub triangle_lines: LocRuns,
}

/// Scans `text`; `None` when it is not a plain mesh object (the caller falls back to serde).
pub(super) fn scan(text: &str) -> Option<Scanned> {
    let mut s = Scanner { text, bytes: text.as_bytes(), at: 0, line: 1 };
    let mut out = Scanned::default();
    let (mut seen_points, mut seen_weights, mut seen_triangles) = (false, false, false);
    s.expect(b'{')?;
    if !s.eat(b'}') {
        loop {
            let key = s.string()?;
            s.expect(b':')?;
            match key {
                b"points" if !seen_points => {
                    seen_points = true;
                    s.points(&mut out)?;
                }
                b"weights" if !seen_weights => {
                    seen_weights = true;
                    out.weights = s.weights()?;
                }
                b"triangles" if !seen_triangles => {
                    seen_triangles = true;
                    s.triangles(&mut out)?;
                }
                // A repeated key is an error for serde: let it say so.
                b"points" | b"weights" | b"triangles" => return None,
                _ => s.skip_value(0)?,
            }
            if !s.eat(b',') {
                s.expect(b'}')?;
                break;
            }
        }
    }
    s.skip_whitespace();
    // `points` is required; trailing bytes are an error: both are serde's to report.
    (seen_points && s.at == s.bytes.len()).then_some(out)
}

struct Scanner<'a> {
    text: &'a str,
    bytes: &'a [u8],
    at: usize,
    line: usize,
}

/// Nesting deeper than this is left to serde (whose own limit is 128), so the skip cannot
/// overflow the stack.
const MAX_DEPTH: usize = 100;

impl<'a> Scanner<'a> {
    fn skip_whitespace(&mut self) {
        let (b, mut at) = (self.bytes, self.at);
        while at < b.len() {
            match b[at] {
                b'\n' => self.line += 1,
                b' ' | b'\t' | b'\r' => {}
                _ => break,
            }
            at += 1;
        }
        self.at = at;
    }

    /// The next byte after whitespace, not consumed.
    fn peek(&mut self) -> Option<u8> {
        self.skip_whitespace();
        self.bytes.get(self.at).copied()
    }

    fn eat(&mut self, b: u8) -> bool {
        // Most punctuation follows its token directly: look before skipping whitespace.
        if self.bytes.get(self.at) == Some(&b) {
            self.at += 1;
            return true;
        }
        let hit = self.peek() == Some(b);
        self.at += usize::from(hit);
        hit
    }

    fn expect(&mut self, b: u8) -> Option<()> {
        self.eat(b).then_some(())
    }

    /// A string without escapes (keys are plain words); one with an escape is left to serde.
    fn string(&mut self) -> Option<&'a [u8]> {
        self.expect(b'"')?;
        let start = self.at;
        loop {
            match *self.bytes.get(self.at)? {
                b'"' => break,
                b'\\' => return None,
                b if b < 0x20 => return None,
                _ => self.at += 1,
            }
        }
        self.at += 1;
        Some(&self.bytes[start..self.at - 1])
    }

    /// The text of one number in JSON's grammar, `-? (0 | [1-9][0-9]*) (. [0-9]+)? ([eE] [+-]? [0-9]+)?`,
    /// and whether it has a fraction or an exponent.
    fn number_token(&mut self) -> Option<(&'a str, bool)> {
        self.skip_whitespace();
        let b = self.bytes;
        let start = self.at;
        let mut i = start;
        let digits_from = |mut i: usize| {
            while i < b.len() && b[i].is_ascii_digit() {
                i += 1;
            }
            i
        };
        i += usize::from(b.get(i) == Some(&b'-'));
        match b.get(i) {
            Some(b'0') => i += 1,
            Some(b'1'..=b'9') => i = digits_from(i + 1),
            _ => return None,
        }
        let mut real = false;
        if b.get(i) == Some(&b'.') {
            let end = digits_from(i + 1);
            if end == i + 1 {
                return None;
            }
            (i, real) = (end, true);
        }
        if matches!(b.get(i), Some(b'e' | b'E')) {
            i += 1;
            i += usize::from(matches!(b.get(i), Some(b'+' | b'-')));
            let end = digits_from(i);
            if end == i {
                return None;
            }
            (i, real) = (end, true);
        }
        self.at = i;
        // Only ASCII was consumed, so both ends are character boundaries.
        Some((&self.text[start..i], real))
    }

    /// A number as f64, correctly rounded; one that overflows is serde's to refuse.
    fn float(&mut self) -> Option<f64> {
        let (token, _) = self.number_token()?;
        token.parse::<f64>().ok().filter(|x| x.is_finite())
    }

    /// An integer index (no fraction, no exponent) in i64's range, its digits accumulated as
    /// they are read (the common case: a few digits, no sign).
    fn index(&mut self) -> Option<i64> {
        self.skip_whitespace();
        let b = self.bytes;
        let negative = b.get(self.at) == Some(&b'-');
        let first = self.at + usize::from(negative);
        let mut i = first;
        let mut value: u64 = 0;
        while i < b.len() && b[i].is_ascii_digit() {
            // 19 digits always fit a u64; past that, let the general path decide.
            if i - first >= 19 {
                return None;
            }
            value = value * 10 + u64::from(b[i] - b'0');
            i += 1;
        }
        // No digits, a leading zero (JSON has none), or a fraction or exponent: not an index
        // this path reads.
        if i == first || (b[first] == b'0' && i > first + 1) || matches!(b.get(i), Some(b'.' | b'e' | b'E')) {
            return None;
        }
        self.at = i;
        if negative {
            // -2^63 is the one value whose magnitude exceeds i64::MAX.
            0i64.checked_sub_unsigned(value)
        } else {
            i64::try_from(value).ok()
        }
    }

    /// `[` elements `]` with `each` reading one element after its line is noted.
    fn array(&mut self, mut each: impl FnMut(&mut Self, usize) -> Option<()>) -> Option<()> {
        self.expect(b'[')?;
        if self.eat(b']') {
            return Some(());
        }
        loop {
            self.skip_whitespace();
            let line = self.line;
            each(self, line)?;
            if !self.eat(b',') {
                return self.expect(b']');
            }
        }
    }

    /// `[v0, v1, ..., v(N-1)` (the closing bracket left to the caller): a point's coordinates or
    /// a triangle's indices.
    #[inline(always)]
    fn items<const N: usize, T: Copy + Default>(&mut self, mut read: impl FnMut(&mut Self) -> Option<T>) -> Option<[T; N]> {
        self.expect(b'[')?;
        let mut values = [T::default(); N];
        for (k, v) in values.iter_mut().enumerate() {
            if k > 0 {
                self.expect(b',')?;
            }
            *v = read(self)?;
        }
        Some(values)
    }

    fn points(&mut self, out: &mut Scanned) -> Option<()> {
        self.array(|s, line| {
            let [x, y] = s.items(Self::float)?;
            // A third coordinate is read and dropped, as the serde path drops it.
            if s.eat(b',') {
                s.float()?;
            }
            s.expect(b']')?;
            out.points.push([x, y]);
            out.point_lines.push(Loc { file: 0, line });
            Some(())
        })
    }

    fn weights(&mut self) -> Option<Option<Vec<f64>>> {
        if self.peek() == Some(b'n') {
            self.literal(b"null")?;
            return Some(None);
        }
        let mut w = Vec::new();
        self.array(|s, _| {
            w.push(s.float()?);
            Some(())
        })?;
        Some(Some(w))
    }

    fn triangles(&mut self, out: &mut Scanned) -> Option<()> {
        self.array(|s, line| {
            let triangle = s.items(Self::index)?;
            s.expect(b']')?;
            out.triangles.push(triangle);
            out.triangle_lines.push(Loc { file: 0, line });
            Some(())
        })
    }

    fn literal(&mut self, word: &[u8]) -> Option<()> {
        self.skip_whitespace();
        self.bytes[self.at..].starts_with(word).then(|| self.at += word.len())
    }

    /// Skips any JSON value (the extra keys a writer may add, such as `point_fields`).
    fn skip_value(&mut self, depth: usize) -> Option<()> {
        if depth > MAX_DEPTH {
            return None;
        }
        match self.peek()? {
            b'"' => self.skip_string(),
            b'[' => self.array(|s, _| s.skip_value(depth + 1)),
            b'{' => {
                self.at += 1;
                if self.eat(b'}') {
                    return Some(());
                }
                loop {
                    self.skip_string()?;
                    self.expect(b':')?;
                    self.skip_value(depth + 1)?;
                    if !self.eat(b',') {
                        return self.expect(b'}');
                    }
                }
            }
            b't' => self.literal(b"true"),
            b'f' => self.literal(b"false"),
            b'n' => self.literal(b"null"),
            _ => self.number_token().map(|_| ()),
        }
    }

    /// Any string, escapes included (checked only as far as skipping needs; a bad escape is
    /// serde's to report, so the scan gives up on anything but the simple ones).
    fn skip_string(&mut self) -> Option<()> {
        self.expect(b'"')?;
        loop {
            match *self.bytes.get(self.at)? {
                b'"' => {
                    self.at += 1;
                    return Some(());
                }
                b'\\' => match *self.bytes.get(self.at + 1)? {
                    b'"' | b'\\' | b'/' | b'b' | b'f' | b'n' | b'r' | b't' => self.at += 2,
                    _ => return None,
                },
                b if b < 0x20 => return None,
                _ => self.at += 1,
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_a_mesh_with_lines_and_extra_keys() {
        let t = "{\"name\": \"a\\\"b\", \"points\": [\n [0, 1.5],\n [2e0, -3, 7]],\n\"point_fields\": {\"x\": [1, null, true]},\n\"triangles\": [[0,1,2],\n[1,2,3]]}\n";
        let s = scan(t).unwrap();
        assert_eq!(s.points, vec![[0.0, 1.5], [2.0, -3.0]]);
        let lines = |runs: &LocRuns| (0..runs.len()).map(|i| runs.at(i).line).collect::<Vec<_>>();
        assert_eq!(lines(&s.point_lines), vec![2, 3]);
        assert_eq!(s.weights, None);
        assert_eq!(s.triangles.indices, vec![[0, 1, 2], [1, 2, 3]]);
        assert_eq!(lines(&s.triangle_lines), vec![5, 6]);
    }

    /// The number `token` as the scan reads it inside a point, and as serde_json reads it.
    fn both_readings(token: &str) -> (Option<u64>, Option<u64>) {
        let doc = format!("{{\"points\": [[{token}, 0]]}}");
        let scanned = scan(&doc).map(|s| s.points[0][0].to_bits());
        let serde = serde_json::from_str::<f64>(token).ok().filter(|x| x.is_finite()).map(f64::to_bits);
        (scanned, serde)
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(4096))]
        /// Every finite f64, written shortest round-trip (`{:?}`, as the writers do), in
        /// exponent form, and with more digits than it needs (which must round, not truncate),
        /// reads to the same bits as serde_json's reading; subnormals included (the bits are
        /// drawn uniformly, so a tenth of a percent are subnormal, and the edge cases are
        /// listed in `reads_numbers_at_the_edges_as_serde_does`).
        #[test]
        fn reads_every_float_as_serde_does(bits in proptest::prelude::any::<u64>()) {
            let x = f64::from_bits(bits);
            proptest::prop_assume!(x.is_finite());
            for token in [format!("{x:?}"), format!("{x:e}"), format!("{x:.25e}"), format!("{x:.40}")] {
                let (scanned, serde) = both_readings(&token);
                proptest::prop_assert_eq!(scanned, serde, "{}", token);
            }
        }

        /// Integer tokens (which serde_json reads through its integer path) too.
        #[test]
        fn reads_integers_as_serde_does(i in proptest::prelude::any::<i64>(), big in "[1-9][0-9]{18,40}") {
            for token in [i.to_string(), big.clone(), format!("-{big}")] {
                let (scanned, serde) = both_readings(&token);
                proptest::prop_assert_eq!(scanned, serde, "{}", token);
            }
        }
    }

    #[test]
    fn reads_numbers_at_the_edges_as_serde_does() {
        let edges = [
            "0", "-0", "0.0", "-0.0", "0e0", "-0e-5", "5e-324", "-5e-324", "2.4703282292062328e-324",
            "2.4703282292062327e-324", "2.2250738585072014e-308", "2.225073858507201e-308",
            "1.7976931348623157e308", "1.7976931348623158e308", "1.7976931348623159e308",
            "9007199254740993", "-9223372036854775808", "18446744073709551615", "18446744073709551616",
            "1e-400", "0.000000000000000000000000000000000000000001", "123456789012345678901234567890e-20",
        ];
        for token in edges {
            let (scanned, serde) = both_readings(token);
            assert_eq!(scanned, serde, "{token}");
        }
    }

    #[test]
    fn gives_up_on_what_serde_must_judge() {
        for bad in [
            "{\"points\": [[0, 1]]} x",
            "{\"points\": [[0, 1]], \"points\": []}",
            "{\"points\": [[0]]}",
            "{\"points\": [[0, 01]]}",
            "{\"points\": [[0, 1.]]}",
            "{\"points\": [[0, 1e400]]}",
            "{\"points\": [[0, 1]], \"triangles\": [[0, 1, 2.0]]}",
            "{\"points\": [[0, 1]], \"triangles\": [[0, 1, 99999999999999999999]]}",
            "{\"triangles\": []}",
            "{\"points\": [[0, 1],]}",
        ] {
            assert_eq!(scan(bad), None, "{bad}");
        }
    }
}

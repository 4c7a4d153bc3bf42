//! Byte-level lexing shared by the text readers: a whitespace token stream that counts lines,
//! number parsing with located errors, and bounded reservations.
//!
//! Everything works on bytes, so a file with non-UTF-8 bytes in a comment or a name still
//! reads; a token that must be a number is converted with `str::parse`, which is exact for
//! `f64` (correctly rounded) and rejects anything that is not a complete number.

use super::IoError;

/// ASCII whitespace as C's `isspace`: space, tab, newline, vertical tab, form feed, return.
pub(crate) fn is_space(b: u8) -> bool {
    matches!(b, b' ' | b'\t' | b'\n' | b'\r' | 0x0b | 0x0c)
}

/// True when every byte is whitespace.
#[cfg(test)]
pub(crate) fn all_space(bytes: &[u8]) -> bool {
    bytes.iter().all(|&b| is_space(b))
}

/// A token for an error message: lossy UTF-8, at most 40 characters, control characters
/// and line or paragraph separators escaped as Rust writes them (`\r`, `\u{1d}`), so that
/// a message naming bytes of a corrupt file stays on one line of a terminal.
pub(crate) fn show(tok: &[u8]) -> String {
    let s = String::from_utf8_lossy(tok);
    let mut out = String::new();
    for c in s.chars().take(40) {
        if c.is_control() || matches!(c, '\u{2028}' | '\u{2029}') {
            out.extend(c.escape_debug());
        } else {
            out.push(c);
        }
    }
    if s.chars().count() > 40 {
        out.push('…');
    }
    out
}

/// Parses a whole token as `f64` (accepts `inf`, `nan`, exponents; exact rounding).
pub(crate) fn parse_f64(tok: &[u8]) -> Option<f64> {
    std::str::from_utf8(tok).ok()?.parse().ok()
}

/// Parses a whole token as a signed integer.
pub(crate) fn parse_i64(tok: &[u8]) -> Option<i64> {
    std::str::from_utf8(tok).ok()?.parse().ok()
}

/// Parses a whole token as an unsigned integer.
pub(crate) fn parse_u64(tok: &[u8]) -> Option<u64> {
    std::str::from_utf8(tok).ok()?.parse().ok()
}

/// How many elements to reserve room for: the declared `count`, but never more than could fit
/// in the `remaining` bytes if each element takes at least `min_bytes`.
pub(crate) fn bounded(count: u64, remaining: usize, min_bytes: usize) -> usize {
    let fit = remaining / min_bytes.max(1);
    usize::try_from(count).map_or(fit, |c| c.min(fit))
}

/// A stream of whitespace-separated tokens with 1-based line numbers. An optional comment
/// byte starts a comment that runs to the end of the line, wherever it appears.
pub(crate) struct Tokens<'a> {
    bytes: &'a [u8],
    pos: usize,
    line: usize,
    comment: Option<u8>,
    format: &'static str,
}

impl<'a> Tokens<'a> {
    /// Tokens of `bytes`, whose first byte is on line `first_line`.
    pub(crate) fn new(
        bytes: &'a [u8],
        first_line: usize,
        comment: Option<u8>,
        format: &'static str,
    ) -> Self {
        Tokens {
            bytes,
            pos: 0,
            line: first_line,
            comment,
            format,
        }
    }

    /// Skips whitespace and comments.
    fn skip(&mut self) {
        while self.pos < self.bytes.len() {
            let b = self.bytes[self.pos];
            if b == b'\n' {
                self.line += 1;
                self.pos += 1;
            } else if is_space(b) {
                self.pos += 1;
            } else if Some(b) == self.comment {
                while self.pos < self.bytes.len() && self.bytes[self.pos] != b'\n' {
                    self.pos += 1;
                }
            } else {
                break;
            }
        }
    }

    /// The line the next token is on (or the last line at the end).
    pub(crate) fn peek_line(&mut self) -> usize {
        self.skip();
        self.line
    }

    /// True when only whitespace and comments remain.
    pub(crate) fn at_end(&mut self) -> bool {
        self.skip();
        self.pos >= self.bytes.len()
    }

    /// The number of bytes not yet consumed.
    pub(crate) fn remaining(&self) -> usize {
        self.bytes.len() - self.pos
    }

    /// The next token and its line.
    pub(crate) fn next_token(&mut self) -> Option<(&'a [u8], usize)> {
        self.skip();
        if self.pos >= self.bytes.len() {
            return None;
        }
        let start = self.pos;
        while self.pos < self.bytes.len()
            && !is_space(self.bytes[self.pos])
            && Some(self.bytes[self.pos]) != self.comment
        {
            self.pos += 1;
        }
        Some((&self.bytes[start..self.pos], self.line))
    }

    /// The next token if it is on line `line`.
    pub(crate) fn next_on_line(&mut self, line: usize) -> Option<&'a [u8]> {
        if self.peek_line() != line {
            return None;
        }
        self.next_token().map(|(t, _)| t)
    }

    /// A parse error at `line`.
    pub(crate) fn error(&self, line: usize, message: String) -> IoError {
        IoError::Parse {
            format: self.format,
            line,
            message,
        }
    }

    /// The next token, or [`IoError::Truncated`] saying what was expected.
    pub(crate) fn expect(&mut self, what: &str) -> Result<(&'a [u8], usize), IoError> {
        self.next_token().ok_or_else(|| IoError::Truncated {
            format: self.format,
            message: format!(
                "the file ends where {what} was expected (line {})",
                self.line
            ),
        })
    }

    /// The next token as an `f64`.
    pub(crate) fn f64(&mut self, what: &str) -> Result<f64, IoError> {
        let (t, line) = self.expect(what)?;
        parse_f64(t).ok_or_else(|| {
            self.error(
                line,
                format!("expected a number for {what}, found `{}`", show(t)),
            )
        })
    }

    /// The next token as an `i64`.
    pub(crate) fn i64(&mut self, what: &str) -> Result<i64, IoError> {
        let (t, line) = self.expect(what)?;
        parse_i64(t).ok_or_else(|| {
            self.error(
                line,
                format!("expected an integer for {what}, found `{}`", show(t)),
            )
        })
    }

    /// The next token as a non-negative integer.
    pub(crate) fn u64(&mut self, what: &str) -> Result<u64, IoError> {
        let (t, line) = self.expect(what)?;
        parse_u64(t).ok_or_else(|| {
            self.error(
                line,
                format!(
                    "expected a non-negative integer for {what}, found `{}`",
                    show(t)
                ),
            )
        })
    }
}

/// Writes the ASCII face record shared by OFF and ASCII PLY: the corner count, the vertex
/// indices and, if given, an RGB colour (no newline, so formats can append more).
pub(crate) fn write_face_record<W: std::io::Write + ?Sized>(
    w: &mut W,
    face: &[u32],
    color: Option<[u8; 3]>,
) -> std::io::Result<()> {
    write!(w, "{}", face.len())?;
    for v in face {
        write!(w, " {v}")?;
    }
    if let Some(c) = color {
        write!(w, " {} {} {}", c[0], c[1], c[2])?;
    }
    Ok(())
}

/// Physical lines of `bytes` with 1-based numbers, a trailing `\r` removed.
pub(crate) fn lines(bytes: &[u8]) -> impl Iterator<Item = (usize, &[u8])> {
    let mut rest = bytes;
    let mut n = 0usize;
    std::iter::from_fn(move || {
        if rest.is_empty() {
            return None;
        }
        n += 1;
        let (line, tail) = match rest.iter().position(|&b| b == b'\n') {
            Some(i) => (&rest[..i], &rest[i + 1..]),
            None => (rest, &rest[rest.len()..]),
        };
        rest = tail;
        Some((n, line.strip_suffix(b"\r").unwrap_or(line)))
    })
}

/// Whitespace-separated words of one line.
pub(crate) fn words(line: &[u8]) -> impl Iterator<Item = &[u8]> {
    line.split(|&b| is_space(b)).filter(|w| !w.is_empty())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tokens_count_lines_and_skip_comments() {
        let mut t = Tokens::new(b"a b # c d\n\n  e#f\r\ng", 1, Some(b'#'), "test");
        assert_eq!(t.next_token(), Some((&b"a"[..], 1)));
        assert_eq!(t.next_on_line(1), Some(&b"b"[..]));
        assert_eq!(t.next_on_line(1), None);
        assert_eq!(t.next_token(), Some((&b"e"[..], 3)));
        assert_eq!(t.next_token(), Some((&b"g"[..], 4)));
        assert!(t.at_end());
        assert!(matches!(t.f64("x"), Err(IoError::Truncated { .. })));
    }

    #[test]
    fn shown_tokens_stay_on_one_line() {
        // found by scripts/fuzz-info.sh: a flipped byte in a number of an OFF file
        assert_eq!(show(b"3\x1d7"), "3\\u{1d}7");
        assert_eq!(show(b"2\r6\n\x0b\x0c\t"), "2\\r6\\n\\u{b}\\u{c}\\t");
        assert_eq!(show("a\u{2028}b\u{85}é".as_bytes()), "a\\u{2028}b\\u{85}é");
        assert_eq!(show(b"\xff"), "\u{fffd}");
        let long = show(&[b'\r'; 50]);
        assert_eq!(long, format!("{}…", "\\r".repeat(40)));
        assert!(!long.chars().any(|c| c.is_control()));
    }

    #[test]
    fn numbers_and_bounds() {
        assert_eq!(parse_f64(b"1e-300"), Some(1e-300));
        assert_eq!(parse_f64(b"1.5x"), None);
        assert_eq!(parse_i64(b"-7"), Some(-7));
        assert_eq!(parse_u64(b"-7"), None);
        assert_eq!(bounded(u64::MAX, 100, 4), 25);
        assert_eq!(bounded(3, 100, 4), 3);
        assert_eq!(bounded(3, 100, 0), 3);
        let mut t = Tokens::new(b"\n x", 1, None, "test");
        match t.f64("a coordinate") {
            Err(IoError::Parse {
                line: 2, message, ..
            }) => assert!(message.contains("`x`")),
            other => panic!("{other:?}"),
        }
        let l: Vec<_> = lines(b"a\r\nb\n\nc").collect();
        assert_eq!(
            l,
            vec![
                (1, &b"a"[..]),
                (2, &b"b"[..]),
                (3, &b""[..]),
                (4, &b"c"[..])
            ]
        );
    }
}

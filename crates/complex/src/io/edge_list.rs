//! Graph edge lists: one edge `i j` per line (0-based vertex indices), optionally a third
//! column, the edge's positive length. Blank lines and lines starting with `#` are skipped;
//! either every edge has a length or none has.
//!
//! ```
//! use stokes_complex::io::edge_list;
//! let e = edge_list::read(b"# a triangle\n0 1 1.5\n1 2 2\n2 0 1\n", Some(3)).unwrap();
//! assert_eq!(e.edges, vec![[0, 1], [1, 2], [2, 0]]);
//! assert_eq!(e.lengths, Some(vec![1.5, 2.0, 1.0]));
//! let err = edge_list::read(b"0 1\n1 3\n", Some(3)).unwrap_err();
//! assert_eq!(err.to_string(), "edge list: line 2: vertex 3 is out of range: there are 3 vertices");
//! ```

use super::IoError;
use super::text::{parse_f64, parse_u64, show};

const FORMAT: &str = "edge list";

/// The content of an edge list.
#[derive(Clone, Debug, PartialEq)]
pub struct EdgeList {
    /// The edges (i, j) in file order.
    pub edges: Vec<[u32; 2]>,
    /// The lengths, one per edge, when the file has a third column.
    pub lengths: Option<Vec<f64>>,
    /// The 1-based line of each edge (for messages about an edge).
    pub lines: Vec<usize>,
}

/// Reads an edge list; with `n_vertices`, every index must be below it.
///
/// # Errors
/// [`IoError::Parse`] naming the line: a token that is not a vertex index or a number, a
/// line with other than 2 or 3 columns or with a length where the first edge had none (or
/// the reverse), a vertex index at or beyond `n_vertices`, a loop (i, i), a length that is
/// not positive and finite; an empty list (no edge).
pub fn read(bytes: &[u8], n_vertices: Option<usize>) -> Result<EdgeList, IoError> {
    let err = |line: usize, message: String| IoError::Parse {
        format: FORMAT,
        line,
        message,
    };
    let mut out = EdgeList {
        edges: Vec::new(),
        lengths: None,
        lines: Vec::new(),
    };
    let mut with_lengths = None;
    let mut lengths = Vec::new();
    for (i, raw) in bytes.split(|&b| b == b'\n').enumerate() {
        let line = i + 1;
        let toks: Vec<&[u8]> = raw
            .split(|b| b.is_ascii_whitespace())
            .filter(|t| !t.is_empty())
            .collect();
        if toks.is_empty() || toks[0].starts_with(b"#") {
            continue;
        }
        if toks.len() != 2 && toks.len() != 3 {
            return Err(err(
                line,
                format!("expected `i j` or `i j length`, got {} columns", toks.len()),
            ));
        }
        let has = toks.len() == 3;
        match with_lengths {
            None => with_lengths = Some(has),
            Some(w) if w != has => {
                return Err(err(
                    line,
                    if w {
                        "no length, but the first edge has one: give every edge a length or none"
                            .into()
                    } else {
                        "a length, but the first edge has none: give every edge a length or none"
                            .into()
                    },
                ));
            }
            _ => {}
        }
        let mut ends = [0u32; 2];
        for (k, t) in toks[..2].iter().enumerate() {
            let v = parse_u64(t)
                .ok_or_else(|| err(line, format!("`{}` is not a vertex index", show(t))))?;
            if let Some(n) = n_vertices {
                if v >= n as u64 {
                    return Err(err(
                        line,
                        format!("vertex {v} is out of range: there are {n} vertices"),
                    ));
                }
            }
            ends[k] = u32::try_from(v)
                .map_err(|_| err(line, format!("vertex {v} exceeds the 32-bit index range")))?;
        }
        if ends[0] == ends[1] {
            return Err(err(line, format!("edge ({0}, {0}) is a loop", ends[0])));
        }
        if has {
            let l = parse_f64(toks[2])
                .ok_or_else(|| err(line, format!("`{}` is not a number", show(toks[2]))))?;
            if !(l.is_finite() && l > 0.0) {
                return Err(err(
                    line,
                    format!(
                        "edge ({}, {}) has length {l}: lengths must be positive",
                        ends[0], ends[1]
                    ),
                ));
            }
            lengths.push(l);
        }
        out.edges.push(ends);
        out.lines.push(line);
    }
    if out.edges.is_empty() {
        return Err(err(0, "no edge".into()));
    }
    if with_lengths == Some(true) {
        out.lengths = Some(lengths);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn msg(b: &[u8], n: Option<usize>) -> String {
        read(b, n).unwrap_err().to_string()
    }

    #[test]
    fn errors_name_the_line() {
        assert_eq!(
            msg(b"0 1\n\n1 2 0\n", None),
            "edge list: line 3: a length, but the first edge has none: give every edge a length or none"
        );
        assert_eq!(
            msg(b"0 1 1\n1 2 -2\n", None),
            "edge list: line 2: edge (1, 2) has length -2: lengths must be positive"
        );
        assert_eq!(
            msg(b"0 1 1\n1 2 0\n", None),
            "edge list: line 2: edge (1, 2) has length 0: lengths must be positive"
        );
        assert_eq!(
            msg(b"0 1\n2 2\n", None),
            "edge list: line 2: edge (2, 2) is a loop"
        );
        assert_eq!(
            msg(b"0 x\n", None),
            "edge list: line 1: `x` is not a vertex index"
        );
        assert_eq!(
            msg(b"0 -1\n", None),
            "edge list: line 1: `-1` is not a vertex index"
        );
        assert_eq!(
            msg(b"0 1 2 3\n", None),
            "edge list: line 1: expected `i j` or `i j length`, got 4 columns"
        );
        assert_eq!(msg(b"# nothing\n", None), "edge list: no edge");
        assert_eq!(
            msg(b"0 1\n4 1\n", Some(4)),
            "edge list: line 2: vertex 4 is out of range: there are 4 vertices"
        );
    }

    #[test]
    fn reads_with_and_without_lengths() {
        let e = read(b"0 1\r\n  3 2 \n", None).unwrap();
        assert_eq!(e.edges, vec![[0, 1], [3, 2]]);
        assert_eq!((e.lengths, e.lines), (None, vec![1, 2]));
    }
}

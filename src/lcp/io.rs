//! Reading and writing LCPs as JSON.
//!
//! The format is `{"M": [[row 0], [row 1], ...], "q": [...]}` with `M`
//! row-major, plus an optional `"blocks": [sizes]` and an optional
//! `"covering": [...]` (a covering vector for Lemke's method); other keys
//! are ignored.

use faer::{Col, Mat};
use serde_json::Value;

use super::{Lcp, LcpError};

fn invalid(reason: impl Into<String>) -> LcpError {
    LcpError::InvalidProblem {
        reason: reason.into(),
    }
}

fn number(v: &Value, what: &str) -> Result<f64, LcpError> {
    v.as_f64()
        .filter(|x| x.is_finite())
        .ok_or_else(|| invalid(format!("{what} is not a finite number: {v}")))
}

/// The largest dimension the file readers accept by default
/// ([`read_lcp_json`], [`read_lcp_siconos`](super::read_lcp_siconos),
/// [`read_fc2d_siconos`](super::read_fc2d_siconos)): `20_000`, a dense
/// matrix of 3.2 GB. Larger problems need an explicit limit
/// ([`read_lcp_json_with_limit`]); the limit guards against a file whose
/// header or shape claims a size that cannot be allocated.
pub const DEFAULT_MAX_DIM: usize = 20_000;

/// Read an LCP from JSON `{"M": [[...], ...], "q": [...]}` (`M` row-major;
/// an optional `"blocks"` array of positive sizes is honoured; other keys
/// are ignored), of dimension at most [`DEFAULT_MAX_DIM`].
///
/// # Errors
/// [`LcpError::InvalidProblem`] if the text is not JSON, a key is missing,
/// the shapes do not match, a value is not a finite number, or the
/// dimension exceeds [`DEFAULT_MAX_DIM`].
pub fn read_lcp_json(reader: impl std::io::Read) -> Result<Lcp, LcpError> {
    read_lcp_json_with_limit(reader, DEFAULT_MAX_DIM)
}

/// Check a dimension read from a file against the reader's limit.
pub(super) fn check_dim(n: usize, max_dim: usize, what: &str) -> Result<(), LcpError> {
    if n > max_dim {
        return Err(invalid(format!(
            "{what} has dimension {n}, more than the limit {max_dim} of this reader \
             (a dense matrix of {:.3e} bytes); raise the limit with the reader's \
             `_with_limit` variant if the file is meant to be that large",
            (n as f64) * (n as f64) * 8.0
        )));
    }
    Ok(())
}

/// As [`read_lcp_json`], with the largest accepted dimension `max_dim`.
///
/// Every shape is checked (the number of rows, the length of every row,
/// the limit) before the matrix is allocated, so a file claiming a large
/// dimension costs memory in proportion to its own size only.
///
/// # Errors
/// As [`read_lcp_json`], with `max_dim` as the limit.
pub fn read_lcp_json_with_limit(
    reader: impl std::io::Read,
    max_dim: usize,
) -> Result<Lcp, LcpError> {
    let v: Value = serde_json::from_reader(reader).map_err(|e| invalid(format!("JSON: {e}")))?;
    let obj = v
        .as_object()
        .ok_or_else(|| invalid("the JSON value is not an object"))?;
    let rows = obj
        .get("M")
        .and_then(Value::as_array)
        .ok_or_else(|| invalid("missing array \"M\""))?;
    let q = obj
        .get("q")
        .and_then(Value::as_array)
        .ok_or_else(|| invalid("missing array \"q\""))?;
    let n = q.len();
    if rows.len() != n {
        return Err(invalid(format!(
            "\"M\" has {} rows but \"q\" has {n} entries",
            rows.len()
        )));
    }
    check_dim(n, max_dim, "the LCP")?;
    // Every shape before any allocation of size n x n.
    let rows = rows
        .iter()
        .enumerate()
        .map(|(i, row)| {
            let row = row
                .as_array()
                .ok_or_else(|| invalid(format!("row {i} of \"M\" is not an array")))?;
            if row.len() != n {
                return Err(invalid(format!(
                    "row {i} of \"M\" has {} entries, expected {n}",
                    row.len()
                )));
            }
            Ok(row)
        })
        .collect::<Result<Vec<_>, _>>()?;
    let mut m = Mat::<f64>::zeros(n, n);
    for (i, row) in rows.iter().enumerate() {
        for (j, x) in row.iter().enumerate() {
            m[(i, j)] = number(x, &format!("M[{i}][{j}]"))?;
        }
    }
    let mut qc = Col::<f64>::zeros(n);
    for (i, x) in q.iter().enumerate() {
        qc[i] = number(x, &format!("q[{i}]"))?;
    }
    let mut lcp = Lcp::new(m, qc)?;
    if let Some(c) = obj.get("covering").filter(|v| !v.is_null()) {
        let c = c
            .as_array()
            .ok_or_else(|| invalid("\"covering\" is not an array"))?
            .iter()
            .enumerate()
            .map(|(i, x)| number(x, &format!("covering[{i}]")))
            .collect::<Result<Vec<_>, _>>()?;
        lcp = lcp.with_covering_vector(c)?;
    }
    match obj.get("blocks") {
        None | Some(Value::Null) => Ok(lcp),
        Some(Value::Array(b)) => {
            let sizes = b
                .iter()
                .map(|x| {
                    x.as_u64()
                        .and_then(|s| usize::try_from(s).ok())
                        .ok_or_else(|| {
                            invalid(format!("block size {x} is not a non-negative integer"))
                        })
                })
                .collect::<Result<Vec<_>, _>>()?;
            lcp.with_blocks(sizes)
        }
        Some(other) => Err(invalid(format!("\"blocks\" is not an array: {other}"))),
    }
}

/// Write an LCP as JSON (`M` row-major, `q`, and `blocks` if present), with
/// every number printed so that it reads back bit for bit.
///
/// # Errors
/// Any error of the writer.
pub fn write_lcp_json(lcp: &Lcp, writer: impl std::io::Write) -> std::io::Result<()> {
    let n = lcp.dim();
    let a = lcp.matrix();
    let q = lcp.q();
    let rows: Vec<Value> = (0..n)
        .map(|i| Value::Array((0..n).map(|j| num(a[(i, j)])).collect()))
        .collect();
    let mut map = serde_json::Map::new();
    map.insert("M".into(), Value::Array(rows));
    map.insert(
        "q".into(),
        Value::Array((0..n).map(|i| num(q[i])).collect()),
    );
    if let Some(c) = lcp.covering_vector() {
        map.insert(
            "covering".into(),
            Value::Array(c.iter().map(|&x| num(x)).collect()),
        );
    }
    if let Some(b) = lcp.block_sizes() {
        map.insert(
            "blocks".into(),
            Value::Array(b.iter().map(|&s| Value::from(s)).collect()),
        );
    }
    let mut writer = writer;
    serde_json::to_writer(&mut writer, &Value::Object(map)).map_err(std::io::Error::other)?;
    writer.write_all(b"\n")
}

fn num(x: f64) -> Value {
    // Entries of a valid Lcp are finite, so this never yields null.
    serde_json::Number::from_f64(x).map_or(Value::Null, Value::Number)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_is_exact() {
        let m = Mat::from_fn(3, 3, |i, j| (i as f64 + 0.1) / (j as f64 + 3.0) * 1e-8);
        let q = Col::from_fn(3, |i| -(i as f64 + 1.0) / 7.0);
        let lcp = Lcp::new(m, q)
            .unwrap()
            .with_blocks(vec![1, 2])
            .unwrap()
            .with_covering_vector(vec![1.0, 0.1, 3e-7])
            .unwrap();
        let mut buf = Vec::new();
        write_lcp_json(&lcp, &mut buf).unwrap();
        let back = read_lcp_json(&buf[..]).unwrap();
        assert_eq!(back.dim(), 3);
        for i in 0..3 {
            assert_eq!(back.q()[i].to_bits(), lcp.q()[i].to_bits());
            for j in 0..3 {
                assert_eq!(
                    back.matrix()[(i, j)].to_bits(),
                    lcp.matrix()[(i, j)].to_bits()
                );
            }
        }
        assert_eq!(back.block_sizes(), Some(&[1usize, 2][..]));
        assert_eq!(back.covering_vector(), lcp.covering_vector());
    }

    #[test]
    fn rejects_malformed() {
        for text in [
            "not json",
            "[1, 2]",
            r#"{"q": [1]}"#,
            r#"{"M": [[1]]}"#,
            r#"{"M": [[1, 2]], "q": [1]}"#,
            r#"{"M": [[1], [2]], "q": [1]}"#,
            r#"{"M": [["a"]], "q": [1]}"#,
            r#"{"M": [[1e400]], "q": [1]}"#,
            r#"{"M": [[1]], "q": [null]}"#,
            r#"{"M": [[1]], "q": [1], "blocks": [0, 1]}"#,
            r#"{"M": [[1]], "q": [1], "blocks": 3}"#,
        ] {
            assert!(read_lcp_json(text.as_bytes()).is_err(), "{text}");
        }
        let ok = read_lcp_json(r#"{"M": [[1]], "q": [-1], "comment": "x"}"#.as_bytes()).unwrap();
        assert_eq!(ok.dim(), 1);
    }
}

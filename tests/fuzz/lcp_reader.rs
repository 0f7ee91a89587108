//! The LCP file reader: arbitrary bytes and structured nonsense are an LCP
//! or an error, never a panic or an abort; an LCP read is usable.
//!
//! Claimed sizes stay at most 500: a JSON with n empty rows and n entries
//! of q for n = 100,000 currently aborts the process in faer's allocation
//! of an n x n matrix before the rows are checked (issue 14 defect 8, W3's
//! size limit fixes it). The CI strategy must not abort the test binary.

use contact2d::lcp::read_lcp_json;
use contact2d::prelude::*;
use proptest::prelude::*;
use serde_json::{json, Value};

use crate::support::finite;

/// Any JSON value, nested a few levels, with numbers that are extreme or
/// not numbers at all.
fn junk() -> impl Strategy<Value = Value> {
    let leaf = prop_oneof![
        Just(Value::Null),
        any::<bool>().prop_map(Value::from),
        any::<i64>().prop_map(Value::from),
        any::<u64>().prop_map(Value::from),
        (-1e3..1e3f64).prop_map(Value::from),
        prop::sample::select(vec![1e308, -1e308, 5e-324, 0.0, -0.0]).prop_map(Value::from),
        prop::sample::select(vec!["NaN", "inf", "-Infinity", "1e999", "", "M", "q"])
            .prop_map(Value::from),
    ];
    leaf.prop_recursive(4, 32, 6, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 0..6).prop_map(Value::Array),
            prop::collection::vec(
                (
                    prop::sample::select(vec!["M", "q", "blocks", "covering", "x"]),
                    inner
                ),
                0..5
            )
            .prop_map(|kv| Value::Object(
                kv.into_iter().map(|(k, v)| (k.to_string(), v)).collect()
            )),
        ]
    })
}

/// `{"M": ..., "q": ...}` of roughly the right shape, with wrong lengths,
/// wrong types, claimed sizes up to 500, and optional blocks and covering.
fn shaped() -> impl Strategy<Value = Value> {
    (
        0..6usize,
        0..6usize,
        prop_oneof![4 => 0..6usize, 1 => 0..=500usize],
    )
        .prop_flat_map(|(rows, cols, n)| {
            let entry = prop_oneof![
                6 => (-10.0..10.0f64).prop_map(Value::from),
                1 => junk(),
            ];
            (
                prop_oneof![
                    prop::collection::vec(prop::collection::vec(entry.clone(), cols), rows)
                        .prop_map(|m| json!(m)),
                    // n empty rows, or n rows of n entries for small n.
                    Just(json!(vec![Vec::<f64>::new(); n])),
                    Just(json!(vec![vec![1.0; n.min(8)]; n.min(8)])),
                    junk(),
                ],
                prop_oneof![
                    prop::collection::vec(entry.clone(), rows).prop_map(Value::Array),
                    Just(json!(vec![-1.0; n])),
                    junk(),
                ],
                prop::option::of(prop_oneof![
                    prop::collection::vec(0..4usize, 0..4).prop_map(|b| json!(b)),
                    junk()
                ]),
                prop::option::of(prop_oneof![
                    prop::collection::vec(entry, rows).prop_map(Value::Array),
                    junk()
                ]),
            )
                .prop_map(|(m, q, blocks, covering)| {
                    let mut obj = serde_json::Map::new();
                    obj.insert("M".into(), m);
                    obj.insert("q".into(), q);
                    if let Some(b) = blocks {
                        obj.insert("blocks".into(), b);
                    }
                    if let Some(c) = covering {
                        obj.insert("covering".into(), c);
                    }
                    Value::Object(obj)
                })
        })
}

fn read(bytes: &[u8]) -> Result<(), proptest::test_runner::TestCaseError> {
    if let Ok(lcp) = read_lcp_json(bytes) {
        let n = lcp.dim();
        prop_assert_eq!(lcp.matrix().nrows(), n);
        prop_assert_eq!(lcp.q().nrows(), n);
        finite(
            "M",
            (0..n)
                .flat_map(|i| (0..n).map(move |j| (i, j)))
                .map(|(i, j)| lcp.matrix()[(i, j)]),
        )?;
        finite("q", (0..n).map(|i| lcp.q()[i]))?;
        if n <= 8 {
            let _ = Lemke::new().solve(&lcp, None);
            let _ = Pgs::new().solve(&lcp, None);
        }
    }
    Ok(())
}

fuzz!(
    lcp_bytes,
    lcp_bytes_long,
    64,
    prop_oneof![
        prop::collection::vec(any::<u8>(), 0..256),
        // Text that starts like an LCP file and goes wrong.
        (
            prop::sample::select(vec![
                "{\"M\": [[",
                "{\"M\": [], \"q\": [",
                "{\"q\": [1, ",
                "[[[[",
                "{"
            ]),
            "[ -~]{0,64}"
        )
            .prop_map(|(head, tail)| format!("{head}{tail}").into_bytes()),
    ],
    |bytes| read(&bytes)
);

fuzz!(
    lcp_structured,
    lcp_structured_long,
    128,
    prop_oneof![shaped(), junk()],
    |value| { read(value.to_string().as_bytes()) }
);

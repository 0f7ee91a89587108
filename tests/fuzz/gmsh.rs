//! The Gmsh reader: arbitrary bytes and mutated real files are a mesh or an
//! error, never a panic; a mesh read is usable.

use contact2d::mesh::Mesh;
use proptest::prelude::*;

use crate::constructors::usable_mesh;

const FILES: [&str; 7] = [
    "clockwise",
    "half_disk",
    "quad9",
    "rectangle",
    "rectangle_binary",
    "triangles",
    "clockwise",
];

fn file(index: usize) -> Vec<u8> {
    let path = format!(
        "{}/tests/data/gmsh/{}.msh",
        env!("CARGO_MANIFEST_DIR"),
        FILES[index % FILES.len()]
    );
    std::fs::read(path).unwrap()
}

/// One edit of a file: flip a byte, delete or duplicate a range, truncate,
/// or put a nasty token where a number was.
#[derive(Clone, Debug)]
enum Mutation {
    Byte(usize, u8),
    Delete(usize, usize),
    Duplicate(usize, usize),
    Truncate(usize),
    Token(usize, &'static str),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    let token = prop::sample::select(vec![
        "nan",
        "-nan",
        "inf",
        "1e999",
        "-1",
        "0",
        "-0",
        "18446744073709551616",
        "9223372036854775807",
        "4294967295",
        "2147483648",
        "99999999999",
        "1e-320",
        "",
        " ",
        "\n",
        "$EndNodes\n",
        "$Nodes\n",
        "$Elements\n",
        "$EndElements\n",
        "4.1 1 8\n",
        "2.2 0 8\n",
        "4.1 0 8\n",
    ]);
    prop_oneof![
        4 => (any::<usize>(), any::<u8>()).prop_map(|(p, b)| Mutation::Byte(p, b)),
        1 => (any::<usize>(), 0..64usize).prop_map(|(p, l)| Mutation::Delete(p, l)),
        1 => (any::<usize>(), 0..64usize).prop_map(|(p, l)| Mutation::Duplicate(p, l)),
        1 => any::<usize>().prop_map(Mutation::Truncate),
        4 => (any::<usize>(), token).prop_map(|(p, t)| Mutation::Token(p, t)),
    ]
}

fn apply(data: &mut Vec<u8>, m: &Mutation) {
    if data.is_empty() {
        return;
    }
    let len = data.len();
    match *m {
        Mutation::Byte(p, b) => data[p % len] = b,
        Mutation::Delete(p, l) => {
            let p = p % len;
            data.drain(p..(p + l).min(len));
        }
        Mutation::Duplicate(p, l) => {
            let p = p % len;
            let piece = data[p..(p + l).min(len)].to_vec();
            data.splice(p..p, piece);
        }
        Mutation::Truncate(p) => data.truncate(p % len),
        Mutation::Token(p, t) => {
            // Replace the whitespace-delimited word at p.
            let p = p % len;
            let space = |b: &u8| b.is_ascii_whitespace();
            let start = data[..p].iter().rposition(space).map_or(0, |i| i + 1);
            let end = data[p..].iter().position(space).map_or(len, |i| p + i);
            data.splice(start..end.max(start), t.bytes());
        }
    }
}

fuzz!(
    gmsh_bytes,
    gmsh_bytes_long,
    64,
    prop::collection::vec(any::<u8>(), 0..512),
    |bytes| {
        if let Ok(mesh) = Mesh::from_gmsh_bytes(&bytes) {
            usable_mesh(&mesh)?;
        }
        Ok(())
    }
);

fuzz!(
    gmsh_mutated,
    gmsh_mutated_long,
    128,
    (0..FILES.len(), prop::collection::vec(mutation(), 1..6)),
    |(index, mutations)| {
        let mut data = file(index);
        for m in &mutations {
            apply(&mut data, m);
        }
        if let Ok(mesh) = Mesh::from_gmsh_bytes(&data) {
            usable_mesh(&mesh)?;
        }
        Ok(())
    }
);

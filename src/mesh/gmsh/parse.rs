//! The MSH sections this crate reads, in format 2.2, 4.0 or 4.1, ASCII or
//! binary, into plain lists: `$MeshFormat`, `$PhysicalNames`, `$Entities`
//! (4.x), `$Nodes` and `$Elements` (other sections are skipped). Every read
//! is bounds-checked, so a truncated or corrupted file is an error, never a
//! panic.
//!
//! The versions differ in layout, not in content: 2.2 lists nodes and
//! elements one by one, each element with its physical and elementary tags;
//! 4.x lists them in blocks per entity, with the physical tags in
//! `$Entities`. 4.0 puts a node's tag beside its coordinates, writes tags as
//! 4-byte integers and an entity's tag before its dimension, and gives
//! points a bounding box; 4.1 lists a block's tags before its coordinates
//! and writes tags as 8-byte integers.

use std::collections::HashMap;

use super::GmshError;

/// Gmsh's name and node count for each element type it writes (from the
/// MSH format's table); `None` for a type this reader does not know.
pub(super) fn element_type(gmsh_type: i32) -> Option<(&'static str, usize)> {
    Some(match gmsh_type {
        1 => ("2-node line", 2),
        2 => ("3-node triangle", 3),
        3 => ("4-node quadrilateral", 4),
        4 => ("4-node tetrahedron", 4),
        5 => ("8-node hexahedron", 8),
        6 => ("6-node prism", 6),
        7 => ("5-node pyramid", 5),
        8 => ("3-node second-order line", 3),
        9 => ("6-node second-order triangle", 6),
        10 => ("9-node second-order quadrilateral", 9),
        11 => ("10-node second-order tetrahedron", 10),
        12 => ("27-node second-order hexahedron", 27),
        13 => ("18-node second-order prism", 18),
        14 => ("14-node second-order pyramid", 14),
        15 => ("1-node point", 1),
        16 => ("8-node second-order quadrilateral", 8),
        17 => ("20-node second-order hexahedron", 20),
        18 => ("15-node second-order prism", 15),
        19 => ("13-node second-order pyramid", 13),
        20 => ("9-node third-order incomplete triangle", 9),
        21 => ("10-node third-order triangle", 10),
        22 => ("12-node fourth-order incomplete triangle", 12),
        23 => ("15-node fourth-order triangle", 15),
        24 => ("15-node fifth-order incomplete triangle", 15),
        25 => ("21-node fifth-order triangle", 21),
        26 => ("4-node third-order line", 4),
        27 => ("5-node fourth-order line", 5),
        28 => ("6-node fifth-order line", 6),
        29 => ("20-node third-order tetrahedron", 20),
        30 => ("35-node fourth-order tetrahedron", 35),
        31 => ("56-node fifth-order tetrahedron", 56),
        36 => ("16-node third-order quadrilateral", 16),
        37 => ("25-node fourth-order quadrilateral", 25),
        38 => ("36-node fifth-order quadrilateral", 36),
        92 => ("64-node third-order hexahedron", 64),
        93 => ("125-node fourth-order hexahedron", 125),
        _ => return None,
    })
}

pub(super) const LINE: i32 = 1;
pub(super) const QUADRATIC_LINE: i32 = 8;
pub(super) const POINT: i32 = 15;

/// The dimension of a Gmsh element type's shape: 0 points, 1 lines, 2
/// triangles and quadrilaterals, 3 solids.
pub(super) fn element_dimension(gmsh_type: i32) -> i32 {
    match gmsh_type {
        15 => 0,
        1 | 8 | 26 | 27 | 28 => 1,
        2 | 3 | 9 | 10 | 16 | 20..=25 | 36..=38 => 2,
        _ => 3,
    }
}

/// The format versions read.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Version {
    V22,
    V40,
    V41,
}

impl Version {
    /// The version as the user's Gmsh names it (a 4.0 header may say "4").
    pub(super) const fn name(self) -> &'static str {
        match self {
            Version::V22 => "2.2",
            Version::V40 => "4.0",
            Version::V41 => "4.1",
        }
    }
}

/// The bytes of a file and a position in them, with the number readers of
/// the file's encoding.
struct Reader<'a> {
    data: &'a [u8],
    pos: usize,
    version: Version,
    binary: bool,
    /// Binary numbers in the other byte order than this machine's.
    swap: bool,
    /// The file's version and whether it is binary, once the header is read.
    header: Option<(Version, bool)>,
}

impl<'a> Reader<'a> {
    /// A malformed-file error here; after the header, the message names
    /// the version and encoding the file was read as, since a file whose
    /// header misstates its version fails in this way.
    fn malformed<T>(&self, message: impl Into<String>) -> Result<T, GmshError> {
        let message = message.into();
        let message = match self.header {
            Some((version, binary)) => {
                let encoding = if binary { "binary" } else { "ASCII" };
                format!("{message} (read as MSH {} {encoding})", version.name())
            }
            None => message,
        };
        Err(GmshError::Malformed {
            offset: self.pos,
            message,
        })
    }

    fn skip_whitespace(&mut self) {
        while self.pos < self.data.len() && self.data[self.pos].is_ascii_whitespace() {
            self.pos += 1;
        }
    }

    /// The next whitespace-delimited ASCII token (`None` at the end).
    fn token(&mut self) -> Option<&'a str> {
        self.skip_whitespace();
        let start = self.pos;
        while self.pos < self.data.len() && !self.data[self.pos].is_ascii_whitespace() {
            self.pos += 1;
        }
        std::str::from_utf8(&self.data[start..self.pos])
            .ok()
            .filter(|t| !t.is_empty())
    }

    /// The rest of the current line, without its end, and the position after it.
    fn line(&mut self) -> &'a [u8] {
        let start = self.pos;
        while self.pos < self.data.len() && self.data[self.pos] != b'\n' {
            self.pos += 1;
        }
        let line = &self.data[start..self.pos];
        self.pos = (self.pos + 1).min(self.data.len());
        line.strip_suffix(b"\r").unwrap_or(line)
    }

    fn ascii<T: std::str::FromStr>(&mut self, what: &str) -> Result<T, GmshError> {
        match self.token().map(str::parse) {
            Some(Ok(value)) => Ok(value),
            _ => self.malformed(format!("expected {what}")),
        }
    }

    fn bytes<const N: usize>(&mut self, what: &str) -> Result<[u8; N], GmshError> {
        let Some(chunk) = self.data.get(self.pos..self.pos + N) else {
            return self.malformed(format!("file ends inside {what}"));
        };
        let mut bytes: [u8; N] = chunk.try_into().expect("slice of length N");
        if self.swap {
            bytes.reverse();
        }
        self.pos += N;
        Ok(bytes)
    }

    /// A `size_t` (8 bytes in binary files: the header is checked).
    fn size(&mut self, what: &str) -> Result<u64, GmshError> {
        if self.binary {
            Ok(u64::from_ne_bytes(self.bytes(what)?))
        } else {
            self.ascii(what)
        }
    }

    /// A count, which must also fit in memory: at most one item per byte
    /// of the file, which no valid file exceeds.
    fn count(&mut self, what: &str) -> Result<usize, GmshError> {
        let n = self.size(what)?;
        match usize::try_from(n) {
            Ok(n) if n <= self.data.len() => Ok(n),
            _ => self.malformed(format!("{what} {n} is larger than the file")),
        }
    }

    /// A node or element tag: 8 bytes in binary 4.1 files, 4 in older ones.
    fn tag(&mut self, what: &str) -> Result<u64, GmshError> {
        if self.binary && self.version != Version::V41 {
            let tag = self.int(what)?;
            match u64::try_from(tag) {
                Ok(tag) => Ok(tag),
                Err(_) => self.malformed(format!("{what} {tag} is negative")),
            }
        } else {
            self.size(what)
        }
    }

    /// A count that 2.2 binary files still write in ASCII.
    fn ascii_count(&mut self, what: &str) -> Result<usize, GmshError> {
        let binary = std::mem::replace(&mut self.binary, false);
        let n = self.count(what);
        self.binary = binary;
        n
    }

    fn int(&mut self, what: &str) -> Result<i32, GmshError> {
        if self.binary {
            Ok(i32::from_ne_bytes(self.bytes(what)?))
        } else {
            self.ascii(what)
        }
    }

    fn double(&mut self, what: &str) -> Result<f64, GmshError> {
        if self.binary {
            Ok(f64::from_ne_bytes(self.bytes(what)?))
        } else {
            self.ascii(what)
        }
    }

    /// Skip `n` values of the given kind.
    fn skip_doubles(&mut self, n: usize, what: &str) -> Result<(), GmshError> {
        for _ in 0..n {
            self.double(what)?;
        }
        Ok(())
    }

    /// Consume `$End<name>` (after the section's data).
    fn section_end(&mut self, name: &str) -> Result<(), GmshError> {
        self.skip_whitespace();
        let end = format!("$End{name}");
        if self.line().trim_ascii() == end.as_bytes() {
            Ok(())
        } else {
            self.malformed(format!("expected {end}"))
        }
    }
}

/// One block of elements of one type on one entity.
pub(super) struct ElementBlock {
    pub(super) dimension: i32,
    pub(super) entity: i32,
    pub(super) gmsh_type: i32,
    /// The block's physical tags when the file gives them with the
    /// elements (2.2); `None` when `$Entities` gives them (4.x).
    pub(super) groups: Option<Vec<i32>>,
    /// The node tags of each element, `nodes_per_element` in a row.
    pub(super) nodes: Vec<u64>,
}

/// What this reader keeps of a file.
#[derive(Default)]
pub(super) struct MshFile {
    /// `(dimension, tag) -> name` from `$PhysicalNames`.
    pub(super) physical_names: HashMap<(i32, i32), String>,
    /// `(dimension, entity tag) -> physical tags`, from `$Entities`.
    pub(super) entity_groups: HashMap<(i32, i32), Vec<i32>>,
    pub(super) volumes: usize,
    /// Node tags and coordinates in file order.
    pub(super) node_tags: Vec<u64>,
    pub(super) coordinates: Vec<[f64; 3]>,
    pub(super) blocks: Vec<ElementBlock>,
}

pub(super) fn parse(data: &[u8]) -> Result<MshFile, GmshError> {
    let mut r = Reader {
        data,
        pos: 0,
        version: Version::V41,
        binary: false,
        swap: false,
        header: None,
    };
    if r.token() != Some("$MeshFormat") {
        return r.malformed("expected $MeshFormat at the start");
    }
    let version: String = r.ascii("the format version")?;
    r.version = match version.as_str() {
        "2.2" => Version::V22,
        "4" | "4.0" => Version::V40,
        "4.1" => Version::V41,
        _ => return Err(GmshError::UnsupportedVersion { version }),
    };
    let file_type: i32 = r.ascii("the file type (0 or 1)")?;
    let data_size: i32 = r.ascii("the data size")?;
    if data_size != 8 || !(file_type == 0 || file_type == 1) {
        return r.malformed(format!(
            "file type {file_type} and data size {data_size}: expected 0 or 1, and 8"
        ));
    }
    r.line();
    if file_type == 1 {
        // Gmsh writes the integer 1 so a reader can tell the byte order.
        let one = r.bytes::<4>("the byte-order mark")?;
        r.swap = match (
            i32::from_ne_bytes(one),
            i32::from_ne_bytes(one).swap_bytes(),
        ) {
            (1, _) => false,
            (_, 1) => true,
            _ => return r.malformed("the byte-order mark is not 1"),
        };
        r.line();
    }
    r.section_end("MeshFormat")?;
    r.header = Some((r.version, file_type == 1));
    let mut file = MshFile::default();
    let mut seen = Vec::new();
    loop {
        r.skip_whitespace();
        if r.pos == r.data.len() {
            break;
        }
        let header = r.line();
        let Some(name) = std::str::from_utf8(header.trim_ascii())
            .ok()
            .and_then(|h| h.strip_prefix('$'))
        else {
            return r.malformed("expected a section header `$Name`");
        };
        let name = name.to_owned();
        if seen.contains(&name) && ["Entities", "Nodes", "Elements"].contains(&name.as_str()) {
            return r.malformed(format!("a second ${name} section"));
        }
        // $PhysicalNames is ASCII even in binary files.
        let binary = std::mem::replace(&mut r.binary, file_type == 1 && name != "PhysicalNames");
        match name.as_str() {
            "PhysicalNames" => physical_names(&mut r, &mut file)?,
            "Entities" if r.version != Version::V22 => entities(&mut r, &mut file)?,
            "Nodes" if r.version == Version::V22 => nodes_22(&mut r, &mut file)?,
            "Nodes" => nodes(&mut r, &mut file)?,
            "Elements" if r.version == Version::V22 => elements_22(&mut r, &mut file)?,
            "Elements" => elements(&mut r, &mut file)?,
            "PartitionedEntities" => {
                return r.malformed("partitioned meshes are not read: save the mesh unpartitioned")
            }
            _ => {
                // Skip to the end tag (binary data cannot contain `\n$End`
                // followed by the name and a line end by accident in any
                // file Gmsh writes; a false match only makes a parse error).
                // The header's line end starts the search, for an empty section.
                r.pos -= 1;
                let end = format!("\n$End{name}");
                let Some(at) = r.data[r.pos..]
                    .windows(end.len())
                    .position(|w| w == end.as_bytes())
                else {
                    return r.malformed(format!("no $End{name}"));
                };
                r.pos += at;
            }
        }
        r.binary = binary;
        r.section_end(&name)?;
        seen.push(name);
    }
    Ok(file)
}

fn physical_names(r: &mut Reader, file: &mut MshFile) -> Result<(), GmshError> {
    let n: usize = r.ascii("the number of physical names")?;
    for _ in 0..n {
        let dimension: i32 = r.ascii("a physical group's dimension")?;
        let tag: i32 = r.ascii("a physical group's tag")?;
        r.skip_whitespace();
        let line = r.line();
        let name = line
            .trim_ascii()
            .strip_prefix(b"\"")
            .and_then(|l| l.strip_suffix(b"\""))
            .and_then(|l| std::str::from_utf8(l).ok());
        match name {
            Some(name) => {
                file.physical_names
                    .insert((dimension, tag), name.to_owned());
            }
            None => return r.malformed("expected a quoted physical group name"),
        }
    }
    Ok(())
}

fn entities(r: &mut Reader, file: &mut MshFile) -> Result<(), GmshError> {
    let mut counts = [0; 4];
    for count in &mut counts {
        *count = r.count("an entity count")?;
    }
    file.volumes = counts[3];
    for (dimension, &count) in counts.iter().enumerate() {
        for _ in 0..count {
            let tag = r.int("an entity tag")?;
            // A point has its coordinates (its bounding box in 4.0), other
            // entities their bounding box.
            let box_size = if dimension == 0 && r.version == Version::V41 {
                3
            } else {
                6
            };
            r.skip_doubles(box_size, "an entity's box")?;
            let group_count = r.count("a number of physical tags")?;
            let mut groups = Vec::with_capacity(group_count.min(64));
            for _ in 0..group_count {
                groups.push(r.int("a physical tag")?);
            }
            if dimension > 0 {
                let bounding_count = r.count("a number of bounding entities")?;
                for _ in 0..bounding_count {
                    r.int("a bounding entity")?;
                }
            }
            file.entity_groups.insert((dimension as i32, tag), groups);
        }
    }
    Ok(())
}

fn nodes(r: &mut Reader, file: &mut MshFile) -> Result<(), GmshError> {
    let block_count = r.count("the number of node blocks")?;
    let node_count = r.count("the number of nodes")?;
    if r.version == Version::V41 {
        r.size("the smallest node tag")?;
        r.size("the largest node tag")?;
    }
    file.node_tags.reserve(node_count);
    file.coordinates.reserve(node_count);
    for _ in 0..block_count {
        let dimension = if r.version == Version::V41 {
            let dimension = r.int("a node block's entity dimension")?;
            r.int("a node block's entity tag")?;
            dimension
        } else {
            r.int("a node block's entity tag")?;
            r.int("a node block's entity dimension")?
        };
        let parametric = r.int("a node block's parametric flag")?;
        let n = r.count("a node block's size")?;
        let extra = if parametric == 1 {
            dimension.clamp(0, 3) as usize
        } else {
            0
        };
        let coordinates = |r: &mut Reader, file: &mut MshFile| {
            let mut p = [0.0; 3];
            for x in &mut p {
                *x = r.double("a node coordinate")?;
            }
            r.skip_doubles(extra, "a parametric coordinate")?;
            file.coordinates.push(p);
            Ok::<(), GmshError>(())
        };
        if r.version == Version::V41 {
            for _ in 0..n {
                let tag = r.tag("a node tag")?;
                file.node_tags.push(tag);
            }
            for _ in 0..n {
                coordinates(r, file)?;
            }
        } else {
            for _ in 0..n {
                let tag = r.tag("a node tag")?;
                file.node_tags.push(tag);
                coordinates(r, file)?;
            }
        }
    }
    if file.node_tags.len() != node_count {
        return r.malformed(format!(
            "the $Nodes section announces {node_count} nodes but has {}",
            file.node_tags.len()
        ));
    }
    Ok(())
}

/// `$Nodes` of a 2.2 file: the count (ASCII even in binary files), then
/// each node's tag and coordinates.
fn nodes_22(r: &mut Reader, file: &mut MshFile) -> Result<(), GmshError> {
    let n = r.ascii_count("the number of nodes")?;
    if r.binary {
        r.line();
    }
    file.node_tags.reserve(n);
    file.coordinates.reserve(n);
    for _ in 0..n {
        let tag = r.tag("a node tag")?;
        file.node_tags.push(tag);
        let mut p = [0.0; 3];
        for x in &mut p {
            *x = r.double("a node coordinate")?;
        }
        file.coordinates.push(p);
    }
    Ok(())
}

/// `$Elements` of a 2.2 file: the count (ASCII even in binary files), then
/// each element's tag, type, tags (physical first, elementary second) and
/// nodes; in binary files, elements come in runs of one type and one
/// number of tags, each run after a header of three integers. Consecutive
/// elements of one type and the same tags make one block.
fn elements_22(r: &mut Reader, file: &mut MshFile) -> Result<(), GmshError> {
    let n = r.ascii_count("the number of elements")?;
    if r.binary {
        r.line();
    }
    let mut read = 0;
    // The current binary run: its type, its remaining elements, its number of tags.
    let mut run = (0, 0, 0);
    while read < n {
        let (gmsh_type, tag_count) = if r.binary {
            if run.1 == 0 {
                let gmsh_type = r.int("an element type")?;
                let count = r.int("a number of elements")?;
                let tag_count = r.int("a number of element tags")?;
                let (Ok(count), Ok(tag_count)) =
                    (usize::try_from(count), usize::try_from(tag_count))
                else {
                    return r.malformed("a negative count in an element header");
                };
                if count == 0 {
                    return r.malformed("an element header for no elements");
                }
                run = (gmsh_type, count, tag_count);
            }
            run.1 -= 1;
            r.int("an element tag")?;
            (run.0, run.2)
        } else {
            r.size("an element tag")?;
            let gmsh_type = r.int("an element type")?;
            let tag_count = r.count("a number of element tags")?;
            (gmsh_type, tag_count)
        };
        let Some((_, per_element)) = element_type(gmsh_type) else {
            return r.malformed(format!("unknown element type {gmsh_type}"));
        };
        let mut tags = [0; 2];
        for k in 0..tag_count {
            let tag = r.int("an element's tag")?;
            if k < 2 {
                tags[k] = tag;
            }
        }
        let [physical, entity] = tags;
        let dimension = element_dimension(gmsh_type);
        let groups = if physical != 0 {
            vec![physical]
        } else {
            vec![]
        };
        let same = file.blocks.last().is_some_and(|b| {
            (b.gmsh_type, b.entity, b.groups.as_deref()) == (gmsh_type, entity, Some(&groups[..]))
        });
        if !same {
            file.blocks.push(ElementBlock {
                dimension,
                entity,
                gmsh_type,
                groups: Some(groups),
                nodes: Vec::new(),
            });
        }
        let block = file.blocks.last_mut().expect("a block was pushed");
        for _ in 0..per_element {
            let tag = r.tag("an element's node tag")?;
            block.nodes.push(tag);
        }
        read += 1;
    }
    Ok(())
}

fn elements(r: &mut Reader, file: &mut MshFile) -> Result<(), GmshError> {
    let block_count = r.count("the number of element blocks")?;
    r.count("the number of elements")?;
    if r.version == Version::V41 {
        r.size("the smallest element tag")?;
        r.size("the largest element tag")?;
    }
    for _ in 0..block_count {
        let (dimension, entity) = if r.version == Version::V41 {
            let dimension = r.int("an element block's entity dimension")?;
            (dimension, r.int("an element block's entity tag")?)
        } else {
            let entity = r.int("an element block's entity tag")?;
            (r.int("an element block's entity dimension")?, entity)
        };
        let gmsh_type = r.int("an element type")?;
        let n = r.count("an element block's size")?;
        let Some((_, per_element)) = element_type(gmsh_type) else {
            return r.malformed(format!("unknown element type {gmsh_type}"));
        };
        let mut nodes = Vec::with_capacity(n.saturating_mul(per_element).min(r.data.len()));
        for _ in 0..n {
            r.tag("an element tag")?;
            for _ in 0..per_element {
                nodes.push(r.tag("an element's node tag")?);
            }
        }
        file.blocks.push(ElementBlock {
            dimension,
            entity,
            gmsh_type,
            groups: None,
            nodes,
        });
    }
    Ok(())
}

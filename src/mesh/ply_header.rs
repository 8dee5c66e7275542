//! A PLY file's header: its format and its elements with their properties, in order.

/// How the body is stored.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlyFormat {
    Ascii,
    BinaryLittleEndian,
    BinaryBigEndian,
}

/// A property's scalar type.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Scalar {
    fn parse(name: &str) -> Option<Scalar> {
        Some(match name {
            "char" | "int8" => Scalar::I8,
            "uchar" | "uint8" => Scalar::U8,
            "short" | "int16" => Scalar::I16,
            "ushort" | "uint16" => Scalar::U16,
            "int" | "int32" => Scalar::I32,
            "uint" | "uint32" => Scalar::U32,
            "float" | "float32" => Scalar::F32,
            "double" | "float64" => Scalar::F64,
            _ => return None,
        })
    }

    pub fn size(self) -> usize {
        match self {
            Scalar::I8 | Scalar::U8 => 1,
            Scalar::I16 | Scalar::U16 => 2,
            Scalar::I32 | Scalar::U32 | Scalar::F32 => 4,
            Scalar::F64 => 8,
        }
    }

    pub fn is_integer(self) -> bool {
        !matches!(self, Scalar::F32 | Scalar::F64)
    }
}

#[derive(Debug, Clone, PartialEq, Eq)]
pub enum PropertyKind {
    Scalar(Scalar),
    /// A count, then that many items.
    List {
        count: Scalar,
        item: Scalar,
    },
}

#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Property {
    pub name: String,
    pub kind: PropertyKind,
}

#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Element {
    pub name: String,
    pub count: usize,
    pub properties: Vec<Property>,
    /// The header line that declared it, for messages.
    pub line: usize,
}

impl Element {
    pub fn property(&self, name: &str) -> Option<usize> {
        self.properties.iter().position(|p| p.name == name)
    }

    /// Bytes per item in a binary body, when no property is a list.
    pub fn fixed_size(&self) -> Option<usize> {
        self.properties
            .iter()
            .map(|p| match p.kind {
                PropertyKind::Scalar(scalar) => Some(scalar.size()),
                PropertyKind::List { .. } => None,
            })
            .sum()
    }
}

#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PlyHeader {
    pub format: PlyFormat,
    pub elements: Vec<Element>,
    /// Where the body starts, and the header's line count.
    pub body_offset: usize,
    pub lines: usize,
}

/// Longest header accepted: real ones are a few hundred bytes.
const MAX_HEADER_BYTES: usize = 1 << 16;

impl PlyHeader {
    /// The header at the start of `bytes`; an error names its line (1-based). It ends at the
    /// first line that is `end_header` alone; `comment` and `obj_info` lines are opaque to
    /// their end, whatever bytes they hold.
    pub fn parse(bytes: &[u8]) -> Result<PlyHeader, (Option<usize>, String)> {
        let search = &bytes[..bytes.len().min(MAX_HEADER_BYTES)];
        let mut format = None;
        let mut elements: Vec<Element> = Vec::new();
        let mut offset = 0;
        let mut number = 0;
        loop {
            let rest = &search[offset..];
            number += 1;
            let Some(length) = memchr::memchr(b'\n', rest) else {
                return Err(match words(rest).as_slice() {
                    [b"end_header"] => (Some(number), "end_header is not followed by a line end".into()),
                    _ => (None, "not a PLY file: no end_header line in its first 64 KiB".into()),
                });
            };
            offset += length + 1;
            let line_words = words(&rest[..length]);
            match line_words.as_slice() {
                _ if number == 1 && !matches!(line_words.as_slice(), [b"ply"]) => {
                    return Err((Some(1), "not a PLY file: the first line is not \"ply\"".into()))
                }
                _ if number == 1 => {}
                [b"comment", ..] | [b"obj_info", ..] => {}
                [b"end_header"] => break,
                _ => header_line(&rest[..length], number, &mut format, &mut elements)?,
            }
        }
        let format = format.ok_or((None, "the PLY header has no format line".to_string()))?;
        Ok(PlyHeader { format, elements, body_offset: offset, lines: number })
    }
}

/// A line's words, split at ASCII white space (a `\r` before the line end included).
fn words(line: &[u8]) -> Vec<&[u8]> {
    line.split(u8::is_ascii_whitespace).filter(|word| !word.is_empty()).collect()
}

/// A `format`, `element` or `property` line, added to what the header says so far.
fn header_line(
    line: &[u8],
    number: usize,
    format: &mut Option<PlyFormat>,
    elements: &mut Vec<Element>,
) -> Result<(), (Option<usize>, String)> {
    let line = std::str::from_utf8(line)
        .map_err(|_| (Some(number), "the PLY header is not ASCII text".to_string()))?;
    let bad = |message: String| (Some(number), message);
    let words: Vec<&str> = line.split_ascii_whitespace().collect();
    match words.as_slice() {
        [] => {}
        ["format", kind, "1.0"] => {
            *format = Some(match *kind {
                "ascii" => PlyFormat::Ascii,
                "binary_little_endian" => PlyFormat::BinaryLittleEndian,
                "binary_big_endian" => PlyFormat::BinaryBigEndian,
                other => return Err(bad(format!("unknown PLY format {other:?}"))),
            })
        }
        ["element", name, count] => {
            let count = count.parse().map_err(|_| bad(format!("bad element count {count:?}")))?;
            elements.push(Element { name: name.to_string(), count, properties: Vec::new(), line: number });
        }
        ["property", "list", count, item, name] => {
            let kind =
                PropertyKind::List { count: integer_type(count, number)?, item: scalar(item, number)? };
            add_property(elements, name, kind, number)?;
        }
        ["property", kind, name] => {
            add_property(elements, name, PropertyKind::Scalar(scalar(kind, number)?), number)?
        }
        _ => return Err(bad(format!("cannot read the header line {:?}", line.trim_end_matches('\r')))),
    }
    Ok(())
}

fn add_property(
    elements: &mut [Element],
    name: &str,
    kind: PropertyKind,
    line: usize,
) -> Result<(), (Option<usize>, String)> {
    let element = elements.last_mut().ok_or((Some(line), "a property before any element".to_string()))?;
    element.properties.push(Property { name: name.to_string(), kind });
    Ok(())
}

fn scalar(name: &str, line: usize) -> Result<Scalar, (Option<usize>, String)> {
    Scalar::parse(name).ok_or((Some(line), format!("unknown property type {name:?}")))
}

fn integer_type(name: &str, line: usize) -> Result<Scalar, (Option<usize>, String)> {
    match scalar(name, line)? {
        scalar if scalar.is_integer() => Ok(scalar),
        _ => Err((Some(line), format!("a list count must be an integer type, not {name:?}"))),
    }
}

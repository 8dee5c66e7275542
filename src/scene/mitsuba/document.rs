//! A Mitsuba 3 scene file read into elements: `<include>` spliced in, `<default>` parameters and
//! `-D` definitions substituted for `$name`, each element knowing its file and line.

use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};

use super::ImportError;

/// How deep `<include>` may nest: deeper is a cycle.
const MAX_INCLUDE_DEPTH: usize = 16;
/// How deep elements may nest in one file (Mitsuba's scenes nest a handful deep).
pub const MAX_ELEMENT_DEPTH: usize = 64;
/// Files read, over every include of a scene: includes may repeat, but not without end.
pub const MAX_FILES_READ: usize = 1024;
/// Elements, over every file read for a scene.
pub const MAX_ELEMENTS: usize = 1_000_000;
/// Bytes, over every file read for a scene.
pub const MAX_SCENE_BYTES: usize = 256 << 20;

/// One XML element with its attributes already substituted.
#[derive(Debug, Clone)]
pub struct Element {
    pub tag: String,
    pub attributes: Vec<(String, String)>,
    pub children: Vec<Element>,
    pub file: PathBuf,
    pub line: usize,
    /// Its place in the document, counted over every file read: what names an object, where
    /// lines cannot (a one-line file).
    pub position: usize,
}

impl Element {
    pub fn attribute(&self, name: &str) -> Option<&str> {
        self.attributes.iter().find(|(key, _)| key == name).map(|(_, value)| value.as_str())
    }

    /// An error at this element.
    pub fn error(&self, message: impl Into<String>) -> ImportError {
        ImportError { file: self.file.clone(), line: self.line, message: message.into() }
    }

    /// `<tag type="...">` as the messages name it.
    pub fn describe(&self) -> String {
        match self.attribute("type") {
            Some(kind) => format!("<{} type=\"{kind}\">", self.tag),
            None => format!("<{}>", self.tag),
        }
    }
}

/// The scene's elements, in order, every file read, and the folders `<path>` added.
pub struct Document {
    pub elements: Vec<Element>,
    pub files: Vec<PathBuf>,
    /// In the order given; the last is searched first, as Mitsuba's file resolver does.
    pub search_paths: Vec<PathBuf>,
    /// Elements and bytes read so far, against `MAX_ELEMENTS` and `MAX_SCENE_BYTES`.
    elements_read: usize,
    bytes_read: usize,
    /// The parameters some `$name` has read, so that a `-D` nothing reads is refused.
    parameters_read: HashSet<String>,
}

/// Where a file the scene names is: itself if absolute, else in the newest `<path>` folder that
/// holds it, else in the first of `folders` that does, else in the first of `folders`.
pub fn resolve(search_paths: &[PathBuf], folders: &[&Path], file: &str) -> PathBuf {
    let file = Path::new(file);
    if file.is_absolute() {
        return file.to_path_buf();
    }
    let candidates = search_paths.iter().rev().map(PathBuf::as_path).chain(folders.iter().copied());
    let found = candidates.map(|p| p.join(file)).find(|candidate| candidate.exists());
    found.unwrap_or_else(|| folders[0].join(file))
}

/// Reads `path` and what it includes; `defines` (from `-D NAME=VALUE`) win over `<default>`.
pub fn read(path: &Path, defines: &[(String, String)]) -> Result<Document, ImportError> {
    let mut parameters: HashMap<String, String> = defines.iter().cloned().collect();
    let mut document = Document {
        elements: Vec::new(),
        files: Vec::new(),
        search_paths: Vec::new(),
        elements_read: 0,
        bytes_read: 0,
        parameters_read: HashSet::new(),
    };
    let scene_folder = path.parent().unwrap_or(Path::new("."));
    let elements = read_file(path, scene_folder, &mut parameters, &mut document, 0)?;
    if let Some((name, _)) = defines.iter().find(|(name, _)| !document.parameters_read.contains(name)) {
        let message = format!("-D {name}=...: the scene reads no ${name}, so the value would change nothing");
        return Err(ImportError { file: path.to_path_buf(), line: 1, message });
    }
    document.elements = substitute_references(elements)?;
    Ok(document)
}

/// How deep references may lead into objects that hold references: deeper is a cycle.
const MAX_REFERENCE_DEPTH: usize = 16;

/// Every `<ref id>` inside an object replaced by the top-level object it names (its `name`
/// kept), as Mitsuba instantiates it there; references to shape groups stay, for the instances
/// that place them, and references to nothing stay, for the message that names them.
fn substitute_references(elements: Vec<Element>) -> Result<Vec<Element>, ImportError> {
    let mut objects: HashMap<String, Element> = HashMap::new();
    for element in &elements {
        let Some(id) = element.attribute("id") else { continue };
        if let Some(first) = objects.insert(id.to_string(), element.clone()) {
            let first = format!("{}:{}", first.file.display(), first.line);
            return Err(
                element.error(format!("id {id:?} is given twice (first at {first}), which Mitsuba refuses"))
            );
        }
    }
    elements
        .into_iter()
        .map(|mut element| {
            substitute_children(&mut element, &objects, 0)?;
            Ok(element)
        })
        .collect()
}

fn substitute_children(
    element: &mut Element,
    objects: &HashMap<String, Element>,
    depth: usize,
) -> Result<(), ImportError> {
    for child in &mut element.children {
        let target = (child.tag == "ref").then(|| objects.get(child.attribute("id")?)).flatten();
        match target {
            Some(target) if target.tag != "shape" => {
                if depth >= MAX_REFERENCE_DEPTH {
                    let message = format!("references nest more than {MAX_REFERENCE_DEPTH} deep (a cycle?)");
                    return Err(child.error(message));
                }
                let name = child.attribute("name").map(str::to_string);
                let mut object = target.clone();
                object.attributes.retain(|(key, _)| key != "name");
                object.attributes.extend(name.map(|name| ("name".to_string(), name)));
                substitute_children(&mut object, objects, depth + 1)?;
                *child = object;
            }
            _ => substitute_children(child, objects, depth)?,
        }
    }
    Ok(())
}

/// `scene_folder`: the folder of the scene file that includes the others.
fn read_file(
    path: &Path,
    scene_folder: &Path,
    parameters: &mut HashMap<String, String>,
    document: &mut Document,
    depth: usize,
) -> Result<Vec<Element>, ImportError> {
    let whole_file = |message: String| ImportError { file: path.to_path_buf(), line: 1, message };
    if document.files.len() >= MAX_FILES_READ {
        return Err(whole_file(format!(
            "the scene reads more than {MAX_FILES_READ} files in all (includes that repeat?)"
        )));
    }
    let bytes = crate::files::input::read_regular_file(path)
        .map_err(|e| whole_file(format!("the scene file {e}")))?;
    document.bytes_read += bytes.len();
    if document.bytes_read > MAX_SCENE_BYTES {
        let limit = MAX_SCENE_BYTES >> 20;
        return Err(whole_file(format!("the scene's files hold more than {limit} MiB in all")));
    }
    let text = String::from_utf8(bytes).map_err(|_| whole_file("the scene file is not UTF-8".into()))?;
    document.files.push(path.to_path_buf());
    let xml = roxmltree::Document::parse(&text).map_err(|e| ImportError {
        file: path.to_path_buf(),
        line: e.pos().row as usize,
        message: format!("not well-formed XML: {e}"),
    })?;
    let lines = LineIndex::of(&text);
    let line_of = |node: roxmltree::Node| lines.line(node.range().start);
    let root = xml.root_element();
    if root.tag_name().name() != "scene" {
        return Err(ImportError {
            file: path.to_path_buf(),
            line: line_of(root),
            message: "the root element is not <scene>".into(),
        });
    }
    let version = root.attribute("version").unwrap_or_default();
    if !(version.starts_with("2.") || version.starts_with("3.")) {
        let message =
            format!("<scene version=\"{version}\">: veach reads Mitsuba 3 scenes, versions 2.x and 3.x");
        return Err(ImportError { file: path.to_path_buf(), line: line_of(root), message });
    }
    // Defaults first, wherever they stand: a `-D` or an earlier definition wins.
    for node in root.children().filter(|n| n.is_element() && n.tag_name().name() == "default") {
        let (Some(name), Some(value)) = (node.attribute("name"), node.attribute("value")) else {
            let message = "<default> needs name and value attributes".into();
            return Err(ImportError { file: path.to_path_buf(), line: line_of(node), message });
        };
        parameters.entry(name.to_string()).or_insert_with(|| value.to_string());
    }
    let mut elements = Vec::new();
    for node in root.children().filter(|n| n.is_element() && n.tag_name().name() != "default") {
        let reading = Reading { path, parameters, line_of: &line_of };
        let element = convert(node, &reading, document, 1)?;
        // An included file's own folder, then the scene's, as Mitsuba's resolver has them.
        let folders = [path.parent().unwrap_or(Path::new(".")), scene_folder];
        if element.tag == "path" {
            document.search_paths.push(search_path(&element, &document.search_paths, &folders)?);
            continue;
        }
        if element.tag != "include" {
            elements.push(element);
            continue;
        }
        let Some(file) = element.attribute("filename") else {
            return Err(element.error("<include> needs a filename"));
        };
        if depth >= MAX_INCLUDE_DEPTH {
            return Err(
                element.error(format!("<include> nests more than {MAX_INCLUDE_DEPTH} deep (a cycle?)"))
            );
        }
        let included = resolve(&document.search_paths, &folders, file);
        elements.extend(read_file(&included, scene_folder, parameters, document, depth + 1)?);
    }
    Ok(elements)
}

/// A `<path value>` folder, found as a file is; Mitsuba refuses one that is not there.
fn search_path(
    element: &Element,
    search_paths: &[PathBuf],
    folders: &[&Path],
) -> Result<PathBuf, ImportError> {
    let Some(value) = element.attribute("value") else {
        return Err(element.error("<path> needs a value"));
    };
    let resolved = resolve(search_paths, folders, value);
    if !resolved.is_dir() {
        return Err(element.error(format!("<path>: folder {value:?} not found")));
    }
    Ok(resolved)
}

/// What `convert` needs of the file being read.
struct Reading<'a> {
    path: &'a Path,
    parameters: &'a HashMap<String, String>,
    line_of: &'a dyn Fn(roxmltree::Node) -> usize,
}

/// `node` and what it holds, `depth` levels below the root, counted against the budgets.
fn convert(
    node: roxmltree::Node,
    reading: &Reading,
    document: &mut Document,
    depth: usize,
) -> Result<Element, ImportError> {
    let line = (reading.line_of)(node);
    let error = |message: String| ImportError { file: reading.path.to_path_buf(), line, message };
    if depth > MAX_ELEMENT_DEPTH {
        return Err(error(format!("elements nest more than {MAX_ELEMENT_DEPTH} deep")));
    }
    document.elements_read += 1;
    if document.elements_read > MAX_ELEMENTS {
        return Err(error(format!("the scene holds more than {MAX_ELEMENTS} elements in all")));
    }
    if node.tag_name().namespace().is_some() {
        let message =
            format!("<{}> is in an XML namespace, which Mitsuba's scenes do not use", node.tag_name().name());
        return Err(error(message));
    }
    let tag = node.tag_name().name();
    if let Some(allowed) = allowed_attributes(tag) {
        if let Some(stray) = node.attributes().find(|a| !allowed.contains(&a.name())) {
            return Err(error(format!("<{tag}> has no attribute {:?}, as in Mitsuba", stray.name())));
        }
    }
    let mut attributes = Vec::new();
    for attribute in node.attributes() {
        let value = substitute(attribute.value(), reading.parameters, &mut document.parameters_read)
            .map_err(error)?;
        attributes.push((attribute.name().to_string(), value));
    }
    let position = document.elements_read;
    let mut children = Vec::new();
    for child in node.children().filter(|n| n.is_element()) {
        children.push(convert(child, reading, document, depth + 1)?);
    }
    Ok(Element {
        tag: node.tag_name().name().to_string(),
        attributes,
        children,
        file: reading.path.to_path_buf(),
        line,
        position,
    })
}

/// The attributes Mitsuba's parser accepts on `tag`; `None` for a tag it does not know (the
/// import refuses the tag itself).
fn allowed_attributes(tag: &str) -> Option<&'static [&'static str]> {
    const OBJECT: &[&str] = &["type", "id", "name"];
    const PROPERTY: &[&str] = &["name", "value"];
    const XYZ: &[&str] = &["name", "value", "x", "y", "z"];
    Some(match tag {
        "scene" => &["version"],
        "shape" | "bsdf" | "emitter" | "sensor" | "film" | "sampler" | "rfilter" | "texture"
        | "integrator" | "medium" | "phase" | "volume" => OBJECT,
        "float" | "integer" | "boolean" | "string" | "rgb" | "default" | "matrix" => PROPERTY,
        "spectrum" => &["name", "value", "filename"],
        "point" | "vector" | "translate" | "scale" => XYZ,
        "rotate" => &["name", "value", "x", "y", "z", "angle"],
        "lookat" => &["origin", "target", "up"],
        "transform" => &["name"],
        "ref" => &["id", "name"],
        "include" => &["filename"],
        "path" => &["value"],
        _ => return None,
    })
}

/// The line of each byte offset of a text, from one pass over it.
struct LineIndex {
    /// The offset at which each line after the first starts.
    starts: Vec<usize>,
}

impl LineIndex {
    fn of(text: &str) -> Self {
        LineIndex { starts: text.match_indices('\n').map(|(i, _)| i + 1).collect() }
    }

    /// The 1-based line of `offset`.
    fn line(&self, offset: usize) -> usize {
        self.starts.partition_point(|&start| start <= offset) + 1
    }
}

/// `text` with every `$name` replaced by its parameter's value; each name read joins `read`.
fn substitute(
    text: &str,
    parameters: &HashMap<String, String>,
    read: &mut HashSet<String>,
) -> Result<String, String> {
    let mut result = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(at) = rest.find('$') {
        result.push_str(&rest[..at]);
        let after = &rest[at + 1..];
        let length = after.find(|c: char| !(c.is_ascii_alphanumeric() || c == '_')).unwrap_or(after.len());
        let name = &after[..length];
        if name.is_empty() {
            return Err("a $ names no parameter: a name of letters, digits and _ must follow it".into());
        }
        match parameters.get(name) {
            Some(value) => {
                result.push_str(value);
                read.insert(name.to_string());
            }
            _ => {
                return Err(format!(
                    "${name} is not defined: add <default name=\"{name}\" value=\"...\"/> or -D {name}=VALUE"
                ))
            }
        }
        rest = &after[length..];
    }
    result.push_str(rest);
    Ok(result)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parameters_are_substituted_and_unknown_ones_refused() {
        let parameters: HashMap<String, String> = [("spp".to_string(), "64".to_string())].into();
        let mut read = HashSet::new();
        assert_eq!(substitute("plain", &parameters, &mut read).unwrap(), "plain");
        assert!(read.is_empty());
        assert_eq!(substitute("$spp", &parameters, &mut read).unwrap(), "64");
        assert_eq!(substitute("a$spp-b", &parameters, &mut read).unwrap(), "a64-b");
        assert_eq!(read, HashSet::from(["spp".to_string()]));
        assert!(substitute("$res", &parameters, &mut read).unwrap_err().starts_with("$res is not defined"));
        assert!(substitute("cost $", &parameters, &mut read).is_err());
    }
}

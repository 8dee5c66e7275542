//! Every file in `tests/it/bad_input/cases/` is one kind of bad input: a command, the exact first line
//! of the error it must give, and the files it reads. Each must fail with a non-zero exit
//! code, that line, no panic, and no file left behind.
//!
//! Format: `command: ARGS` and `error: LINE` (`{dir}` is the case's folder), then each input
//! file as `=== NAME` followed by its text. In the error line, `*` stands for what depends on
//! the machine.

use std::path::{Path, PathBuf};
use std::process::Command;

struct Case {
    command: String,
    error: String,
    files: Vec<(String, String)>,
}

fn parse(text: &str) -> Case {
    let mut parts = text.split("=== ");
    let header = parts.next().unwrap_or_default();
    let field = |name: &str| {
        header.lines().find_map(|l| l.strip_prefix(name)).unwrap_or_else(|| panic!("no {name}")).to_string()
    };
    let files = parts
        .map(|part| {
            let (name, body) = part.split_once('\n').unwrap_or((part, ""));
            (name.trim().to_string(), body.to_string())
        })
        .collect();
    Case { command: field("command: "), error: field("error: "), files }
}

/// `expected` with `*` standing for what depends on the machine (its cores, its memory).
fn matches(line: &str, expected: &str) -> bool {
    let mut rest = line;
    let mut pieces = expected.split('*');
    let first = pieces.next().unwrap_or_default();
    let Some(after_first) = rest.strip_prefix(first) else { return false };
    rest = after_first;
    let pieces: Vec<&str> = pieces.collect();
    for (index, piece) in pieces.iter().enumerate() {
        let last = index + 1 == pieces.len();
        match (last, rest.find(piece)) {
            (true, _) => return rest.ends_with(piece),
            (false, Some(at)) => rest = &rest[at + piece.len()..],
            (false, None) => return false,
        }
    }
    rest.is_empty()
}

fn files_in(dir: &Path) -> Vec<PathBuf> {
    let mut all: Vec<PathBuf> = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().path()).collect();
    all.sort();
    all
}

fn run_case(path: &Path) -> Result<(), String> {
    let case = parse(&std::fs::read_to_string(path).unwrap());
    let name = path.file_stem().unwrap().to_string_lossy();
    let dir = std::env::temp_dir().join(format!("veach-bad-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    for (file, body) in &case.files {
        std::fs::write(dir.join(file), body).unwrap();
    }
    let before = files_in(&dir);
    let substitute = |text: &str| text.replace("{dir}", &dir.display().to_string());
    let args: Vec<String> = substitute(&case.command).split_whitespace().map(String::from).collect();
    let output = Command::new(env!("CARGO_BIN_EXE_veach")).args(&args).output().unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr).to_string();
    let first_line = stderr.lines().next().unwrap_or_default();
    let after = files_in(&dir);
    let _ = std::fs::remove_dir_all(&dir);
    let expected = substitute(&case.error);
    if output.status.success() {
        return Err(format!("{name}: succeeded"));
    }
    if stderr.contains("panicked") {
        return Err(format!("{name}: panicked: {stderr}"));
    }
    if !matches(first_line, &expected) {
        return Err(format!("{name}:\n  expected {expected}\n  got      {first_line}"));
    }
    if first_line.starts_with("veach: ") && stderr.lines().count() != 1 {
        return Err(format!("{name}: more than one line: {stderr}"));
    }
    if after != before {
        return Err(format!("{name}: left files behind: {after:?}"));
    }
    Ok(())
}

#[test]
fn every_bad_input_gives_its_one_line_error() {
    let folder = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/it/bad_input/cases");
    let mut cases: Vec<PathBuf> =
        files_in(&folder).into_iter().filter(|p| p.extension().is_some_and(|e| e == "case")).collect();
    cases.sort();
    assert!(cases.len() >= 40, "{} cases", cases.len());
    let failures: Vec<String> = cases.iter().filter_map(|case| run_case(case).err()).collect();
    assert!(failures.is_empty(), "{} of {} cases:\n{}", failures.len(), cases.len(), failures.join("\n"));
}

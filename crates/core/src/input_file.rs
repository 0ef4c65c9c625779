//! Reading the files a user names, bounded: only regular files (not a device such as
//! `/dev/zero`, a pipe or a folder), at most [`MAX_INPUT_BYTES`], read through a limit so that a
//! file that grows while it is read cannot run memory out; and the nesting of XML bounded before it
//! is parsed (a parser or a walk over the tree recurses once per level). Fixed-length lists of
//! numbers in every TOML file read through [`exact`]: serde's arrays would drop extra entries.

use std::io::Read;
use std::path::Path;

use serde::Deserialize;

use crate::error::{Error, Result};

/// The largest input file (robot, task, obstacles, scene, CASPR or WireX file), bytes: 64 MiB,
/// a thousand times the largest published model.
pub const MAX_INPUT_BYTES: u64 = 64 << 20;

/// The deepest nesting of elements an XML model file may have.
pub const MAX_XML_DEPTH: usize = 256;

/// The text of the file at `path`, named `what` in errors ("robot file", "task file", ...).
pub fn read_text(path: &Path, what: &str) -> Result<String> {
    let bytes = read_bytes(path, what)?;
    String::from_utf8(bytes).map_err(|e| {
        Error::Invalid(format!(
            "{what} '{}' is not UTF-8 text: {e}",
            path.display()
        ))
    })
}

/// The bytes of the regular file at `path` (at most [`MAX_INPUT_BYTES`]), named `what` in errors.
pub fn read_bytes(path: &Path, what: &str) -> Result<Vec<u8>> {
    let shown = path.display();
    let meta = std::fs::metadata(path)
        .map_err(|e| Error::Invalid(format!("cannot read {what} '{shown}': {e}")))?;
    if !meta.is_file() {
        return Err(Error::Invalid(format!(
            "{what} '{shown}' is not a regular file (a folder, a device or a pipe); give a file"
        )));
    }
    if meta.len() > MAX_INPUT_BYTES {
        return Err(Error::Invalid(format!(
            "{what} '{shown}' has {} bytes, more than the {} MiB an input file may have",
            meta.len(),
            MAX_INPUT_BYTES >> 20
        )));
    }
    let file = std::fs::File::open(path)
        .map_err(|e| Error::Invalid(format!("cannot read {what} '{shown}': {e}")))?;
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    file.take(MAX_INPUT_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| Error::Invalid(format!("cannot read {what} '{shown}': {e}")))?;
    if bytes.len() as u64 > MAX_INPUT_BYTES {
        return Err(Error::Invalid(format!(
            "{what} '{shown}' grew past {} MiB while it was read",
            MAX_INPUT_BYTES >> 20
        )));
    }
    Ok(bytes)
}

/// A TOML parse error in one line: where (1-based line and column, when toml knows) and what,
/// the key of that line first where the message does not name it. toml's own `Display` spans
/// several lines (the line quoted, a caret), which a one-line error or a status bar cannot show.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TomlProblem {
    /// Line and column of the problem, 1-based.
    pub at: Option<(usize, usize)>,
    /// What is wrong.
    pub message: String,
}

impl TomlProblem {
    /// The problem `e` found in `text`.
    pub fn new(text: &str, e: &toml::de::Error) -> Self {
        let message = e.message().trim().replace('\n', " ");
        match e.span() {
            Some(span) => {
                let message = match key_at(text, span.start) {
                    Some(k) if !message.contains(&k) => format!("{k}: {message}"),
                    _ => message,
                };
                Self {
                    at: Some(line_col(text, span.start)),
                    message,
                }
            }
            None => Self { at: None, message },
        }
    }
}

/// `text` parsed as TOML into a `T`; an error names the file as `what` ("task file pick.toml"),
/// then the line and column, then the problem, in one line.
pub fn parse_toml<T: serde::de::DeserializeOwned>(text: &str, what: &str) -> Result<T> {
    toml::from_str(text).map_err(|e| {
        let problem = TomlProblem::new(text, &e);
        Error::Invalid(format!("{what}{}: {}", problem.location(), problem.message))
    })
}

/// A TOML file that did not parse: the problem in one line, and toml's error as the source.
#[derive(Debug, Clone, thiserror::Error)]
#[error("{problem}")]
pub struct TomlError {
    /// Where and what, in one line.
    pub problem: TomlProblem,
    /// toml's error (its `Display` quotes the line with a caret).
    #[source]
    source: Box<toml::de::Error>,
}

impl TomlError {
    /// The error `source` found in `text`.
    pub fn new(text: &str, source: toml::de::Error) -> Self {
        Self {
            problem: TomlProblem::new(text, &source),
            source: Box::new(source),
        }
    }
}

impl TomlProblem {
    /// ", line L, column C" to follow a file's name, or nothing.
    pub fn location(&self) -> String {
        self.at
            .map(|(line, col)| format!(", line {line}, column {col}"))
            .unwrap_or_default()
    }
}

impl std::fmt::Display for TomlProblem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.at {
            Some((line, col)) => write!(f, "line {line}, column {col}: {}", self.message),
            None => f.write_str(&self.message),
        }
    }
}

/// The key of the `key = value` line that holds byte `offset` of `text`, if there is one.
fn key_at(text: &str, offset: usize) -> Option<String> {
    let before = &text[..offset.min(text.len())];
    let start = before.rfind('\n').map_or(0, |i| i + 1);
    let line = &before[start..];
    let (key, _) = line.split_once('=')?;
    let key = key.trim();
    (!key.is_empty()
        && key
            .chars()
            .all(|c| c.is_alphanumeric() || "_-.\"".contains(c)))
    .then(|| key.to_string())
}

/// 1-based line and column of a byte offset in `text`.
fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

/// Errors when the elements of `xml` nest deeper than [`MAX_XML_DEPTH`] (a scan of the tags:
/// `<a>` opens a level, `</a>` closes one; `<a/>`, `<?...?>`, `<!...>` and comments do neither).
pub fn check_xml_depth(xml: &str, origin: &str) -> Result<()> {
    let bytes = xml.as_bytes();
    let (mut depth, mut i) = (0usize, 0usize);
    while let Some(k) = bytes[i..].iter().position(|&b| b == b'<') {
        let start = i + k;
        let end = match bytes[start..].iter().position(|&b| b == b'>') {
            Some(e) => start + e,
            None => break,
        };
        let tag = &bytes[start + 1..end];
        match tag.first() {
            Some(b'/') => depth = depth.saturating_sub(1),
            Some(b'?') | Some(b'!') => {}
            _ if tag.last() == Some(&b'/') => {}
            _ => {
                depth += 1;
                if depth > MAX_XML_DEPTH {
                    return Err(Error::Model {
                        location: Some(origin.to_string()),
                        message: format!(
                            "elements nest more than {MAX_XML_DEPTH} levels deep; a model file has a few"
                        ),
                    });
                }
            }
        }
        i = end + 1;
    }
    Ok(())
}

/// A list of exactly `N` numbers: serde's fixed-size arrays would silently drop extra values
/// (`frame_point = [x, y, z, 99]`); the error names the count, and the robot loader adds the key
/// and line. Every fixed-length list of every input file reads through it.
pub fn exact<'de, D, const N: usize>(d: D) -> std::result::Result<[f64; N], D::Error>
where
    D: serde::Deserializer<'de>,
{
    let v: Vec<f64> = Vec::deserialize(d)?;
    let n = v.len();
    v.try_into()
        .map_err(|_| serde::de::Error::custom(format!("needs exactly {N} numbers, got {n}")))
}

/// [`exact`] for an optional key.
pub fn exact_opt<'de, D, const N: usize>(d: D) -> std::result::Result<Option<[f64; N]>, D::Error>
where
    D: serde::Deserializer<'de>,
{
    exact::<D, N>(d).map(Some)
}

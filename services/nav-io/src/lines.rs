//! Line-oriented reading of plain or gzip text, with line numbers, and the
//! shared field parser.
use crate::error::IoError;
use flate2::read::MultiGzDecoder;
use flate2::write::GzEncoder;
use std::fs::File;
use std::io::{BufRead, BufReader, BufWriter, Read, Write};
use std::path::{Path, PathBuf};

/// Open a text file for reading; gzip is detected by its magic bytes.
pub fn open_text(path: &Path) -> Result<Box<dyn BufRead>, IoError> {
    let mut f = File::open(path).map_err(|e| IoError::io(path, e))?;
    let mut magic = [0u8; 2];
    let n = f.read(&mut magic).map_err(|e| IoError::io(path, e))?;
    let f = File::open(path).map_err(|e| IoError::io(path, e))?;
    if n == 2 && magic == [0x1f, 0x8b] {
        Ok(Box::new(BufReader::with_capacity(
            1 << 16,
            MultiGzDecoder::new(f),
        )))
    } else {
        Ok(Box::new(BufReader::with_capacity(1 << 16, f)))
    }
}

/// Create a text file for writing; gzip-compressed when the name ends in `.gz`.
pub fn create_text(path: &Path) -> Result<Box<dyn Write>, IoError> {
    let f = File::create(path).map_err(|e| IoError::io(path, e))?;
    if path.extension().is_some_and(|e| e == "gz") {
        Ok(Box::new(BufWriter::new(GzEncoder::new(
            f,
            flate2::Compression::default(),
        ))))
    } else {
        Ok(Box::new(BufWriter::new(f)))
    }
}

/// Iterates over the data lines of a file: skips blank lines and `#`
/// comments, and a first non-comment line that starts with a letter (the header).
pub struct DataLines {
    path: PathBuf,
    rd: Box<dyn BufRead>,
    buf: String,
    line_no: usize,
    seen_data: bool,
}

impl DataLines {
    /// Open `path`.
    pub fn open(path: &Path) -> Result<Self, IoError> {
        Ok(Self {
            path: path.to_path_buf(),
            rd: open_text(path)?,
            buf: String::new(),
            line_no: 0,
            seen_data: false,
        })
    }

    /// Lines from any reader; `label` names it in errors.
    pub fn from_reader(label: &Path, rd: Box<dyn BufRead>) -> Self {
        Self {
            path: label.to_path_buf(),
            rd,
            buf: String::new(),
            line_no: 0,
            seen_data: false,
        }
    }

    /// What errors name: the file's path or the reader's label.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Next data line as (line number, trimmed text), or None at the end.
    pub fn next_line(&mut self) -> Result<Option<(usize, &str)>, IoError> {
        loop {
            self.buf.clear();
            let n = self
                .rd
                .read_line(&mut self.buf)
                .map_err(|e| IoError::io(&self.path, e))?;
            if n == 0 {
                return Ok(None);
            }
            self.line_no += 1;
            let t = self.buf.trim();
            if t.is_empty() || t.starts_with('#') {
                continue;
            }
            if !self.seen_data {
                self.seen_data = true;
                if t.chars().next().is_some_and(|c| c.is_ascii_alphabetic()) {
                    continue; // header
                }
            }
            let t = self.buf.trim();
            return Ok(Some((self.line_no, t)));
        }
    }
}

/// Parse exactly `N` numeric fields separated by commas and/or whitespace.
pub fn parse_fields<const N: usize>(
    path: &Path,
    line_no: usize,
    text: &str,
    names: &[&'static str; N],
) -> Result<[f64; N], IoError> {
    let mut out = [0.0; N];
    let mut it = text
        .split(|c: char| c == ',' || c.is_ascii_whitespace())
        .filter(|s| !s.is_empty());
    for (i, name) in names.iter().enumerate() {
        let tok = it.next().ok_or_else(|| IoError::Parse {
            path: path.to_path_buf(),
            line: line_no,
            field: name,
            reason: format!("missing (expected {N} fields)"),
        })?;
        let v: f64 = tok.parse().map_err(|_| IoError::Parse {
            path: path.to_path_buf(),
            line: line_no,
            field: name,
            reason: format!("not a number: '{tok}'"),
        })?;
        if !v.is_finite() {
            return Err(IoError::Parse {
                path: path.to_path_buf(),
                line: line_no,
                field: name,
                reason: format!("not finite: '{tok}'"),
            });
        }
        out[i] = v;
    }
    if let Some(extra) = it.next() {
        return Err(IoError::Parse {
            path: path.to_path_buf(),
            line: line_no,
            field: names[N - 1],
            reason: format!("unexpected extra field '{extra}' (expected {N} fields)"),
        });
    }
    Ok(out)
}

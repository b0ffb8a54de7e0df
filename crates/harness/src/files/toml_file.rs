//! Reading TOML files with errors that give the file, line, column and key.

use crate::error::{HarnessError, Result};
use serde::de::DeserializeOwned;
use std::path::Path;

/// Reads a whole file, naming it on failure.
pub fn read_text(path: &Path) -> Result<String> {
    std::fs::read_to_string(path).map_err(|e| HarnessError::io(path, e))
}

/// Parses TOML text into `T`; errors carry `path` and the line/column of the fault.
pub fn parse_toml<T: DeserializeOwned>(path: &Path, text: &str) -> Result<T> {
    toml::from_str(text).map_err(|e| toml_error(path, text, &e))
}

/// Reads and parses a TOML file into `T`.
pub fn load_toml<T: DeserializeOwned>(path: &Path) -> Result<T> {
    parse_toml(path, &read_text(path)?)
}

/// Converts a `toml` error to a [`HarnessError::Toml`] with a 1-based line and column.
pub fn toml_error(path: &Path, text: &str, e: &toml::de::Error) -> HarnessError {
    let (line, column) = match e.span() {
        Some(span) => line_column(text, span.start),
        None => (1, 1),
    };
    let source_line = text.lines().nth(line - 1).unwrap_or("").trim();
    let message = e.message().trim();
    let message = if source_line.is_empty() || message.contains(source_line) {
        message.to_string()
    } else {
        format!(
            "{message} (in `{}`)",
            source_line.chars().take(80).collect::<String>()
        )
    };
    HarnessError::Toml {
        path: path.to_path_buf(),
        line,
        column,
        message,
    }
}

/// 1-based line and column of byte offset `at` in `text`.
pub fn line_column(text: &str, at: usize) -> (usize, usize) {
    let before = &text.as_bytes()[..at.min(text.len())];
    let line = before.iter().filter(|&&b| b == b'\n').count() + 1;
    let column = before.iter().rev().take_while(|&&b| b != b'\n').count() + 1;
    (line, column)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, serde::Deserialize)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct Small {
        a: u32,
    }

    #[test]
    fn unknown_key_error_names_file_line_and_key() {
        let text = "a = 1\nbogus = 2\n";
        let e = parse_toml::<Small>(Path::new("x.toml"), text)
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("x.toml:2:"), "{e}");
        assert!(e.contains("bogus"), "{e}");
    }

    #[test]
    fn wrong_type_error_names_line() {
        let e = parse_toml::<Small>(Path::new("y.toml"), "\n\na = \"three\"\n")
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("y.toml:3:"), "{e}");
        assert!(e.contains("a = \"three\""), "the key is shown: {e}");
    }
}

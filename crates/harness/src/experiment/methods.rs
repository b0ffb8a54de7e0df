//! The `[[methods]]` tables of a baseline study file (issue 16): each parsed into a
//! [`RecognizerSpec`] and checked, with errors that name the file, the line of the method's
//! `[[methods]]` header, the method's index and the key.
//!
//! Each table may also carry a `name` (the method's value in the study CSV's `method` column,
//! in figure filters and contrasts); without one the name is the method's `kind`. Names must
//! differ.
//!
//! A study reads its tables as [`MethodTable`]s (`methods: Vec<MethodTable>` in its serde
//! struct) and passes them here: deserializing a tagged enum straight from the file would lose
//! the position of an error inside a method's table (serde buffers tagged content), so each
//! table keeps its own span and is turned into a spec on its own.

use crate::error::{HarnessError, Result};
use crate::files::toml_file::line_column;
use placelearn_learner::baselines::RECOGNIZER_KINDS;
use placelearn_learner::{LearnerError, RecognizerSpec};
use serde::Deserialize;
use std::path::Path;

/// One `[[methods]]` table as written, with its place in the file.
pub type MethodTable = toml::Spanned<toml::Table>;

/// A method of a study: its name and its checked parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct Method {
    /// The method's value in the `method` column (its table's `name`, or its `kind`).
    pub name: String,
    /// The method and its parameters, checked.
    pub spec: RecognizerSpec,
}

/// Parses and checks every method table, in order.
///
/// Errors (file, line of the table's header, `methods[i]` and the key) when there is no
/// method, a `kind` is unknown or missing, a key does not belong to the method, a value has
/// the wrong type or lies outside its allowed range, two methods are the same, or two share a
/// name.
pub fn parse_methods(path: &Path, text: &str, tables: &[MethodTable]) -> Result<Vec<Method>> {
    if tables.is_empty() {
        return Err(HarnessError::config(
            path,
            "no [[methods]] table: name at least one method (kind = \"evidence-grid\", ...)",
        ));
    }
    let mut methods: Vec<Method> = Vec::with_capacity(tables.len());
    for (i, table) in tables.iter().enumerate() {
        let at = |message: String| {
            let (line, column) = line_column(text, table.span().start);
            HarnessError::Toml {
                path: path.to_path_buf(),
                line,
                column,
                message,
            }
        };
        let mut fields = table.get_ref().clone();
        let name = match fields.remove("name") {
            None => None,
            Some(toml::Value::String(n)) if !n.trim().is_empty() && !n.contains(',') => Some(n),
            Some(other) => {
                return Err(at(format!(
                    "invalid methods[{i}].name = {other}: allowed is a non-empty string without commas"
                )));
            }
        };
        let spec = RecognizerSpec::deserialize(toml::Value::Table(fields))
            .map_err(|e| at(format!("methods[{i}]: {}", e.message().trim())))?;
        spec.validate().map_err(|e| at(validation_message(i, &e)))?;
        if let Some(first) = methods.iter().position(|m| m.spec == spec) {
            return Err(at(format!(
                "methods[{i}] repeats methods[{first}] ({}): list each method once",
                spec.kind()
            )));
        }
        let name = name.unwrap_or_else(|| spec.kind().to_string());
        if let Some(first) = methods.iter().position(|m| m.name == name) {
            return Err(at(format!(
                "methods[{i}].name = {name:?} is the name of methods[{first}]: give each method its own `name`"
            )));
        }
        methods.push(Method { name, spec });
    }
    Ok(methods)
}

/// The method of kind `kind` with its default parameters (`evidence-grid`, `elden`, …), as a
/// command-line option names it.
///
/// Errors naming the allowed kinds ([`RECOGNIZER_KINDS`]) when `kind` is none of them.
pub fn method_of_kind(kind: &str) -> std::result::Result<RecognizerSpec, String> {
    let mut table = toml::Table::new();
    table.insert("kind".into(), toml::Value::String(kind.into()));
    RecognizerSpec::deserialize(toml::Value::Table(table)).map_err(|_| {
        format!(
            "unknown method {kind:?}: allowed kinds are {}",
            RECOGNIZER_KINDS.join(", ")
        )
    })
}

/// The message of a parameter error, its key prefixed with the method's place in the file.
fn validation_message(index: usize, error: &LearnerError) -> String {
    match error {
        LearnerError::InvalidParameter {
            key,
            value,
            allowed,
        } => {
            format!("invalid methods[{index}].{key} = {value}: allowed range is {allowed}")
        }
        other => format!("methods[{index}]: {other}"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, Deserialize)]
    struct Study {
        methods: Vec<MethodTable>,
    }

    fn parse(text: &str) -> Result<Vec<RecognizerSpec>> {
        parse_named(text).map(|m| m.into_iter().map(|m| m.spec).collect())
    }

    fn parse_named(text: &str) -> Result<Vec<Method>> {
        let study: Study = toml::from_str(text).unwrap();
        parse_methods(Path::new("baselines.toml"), text, &study.methods)
    }

    #[test]
    fn kinds_name_methods_and_unknown_kinds_list_the_allowed() {
        for kind in RECOGNIZER_KINDS {
            assert_eq!(method_of_kind(kind).unwrap().kind(), kind);
        }
        let err = method_of_kind("sift").unwrap_err();
        assert!(
            err.contains("\"sift\"") && err.contains("scan-context, fft-correlation"),
            "{err}"
        );
    }

    #[test]
    fn names_default_to_the_kind_and_must_differ() {
        let text = "[[methods]]\nkind = \"evidence-grid\"\nname = \"F\"\n\n[[methods]]\nkind = \"evidence-grid\"\nmetric = \"moravec-blackwell\"\n";
        let names: Vec<String> = parse_named(text)
            .unwrap()
            .into_iter()
            .map(|m| m.name)
            .collect();
        assert_eq!(names, ["F", "evidence-grid"]);
        let clash = format!("{text}\n[[methods]]\nkind = \"elden\"\nname = \"F\"\n");
        let err = parse_named(&clash).unwrap_err().to_string();
        assert!(err.starts_with("baselines.toml:9:"), "{err}");
        assert!(
            err.contains("methods[2].name = \"F\"") && err.contains("methods[0]"),
            "{err}"
        );
        let bad = "[[methods]]\nkind = \"elden\"\nname = 3\n";
        let err = parse_named(bad).unwrap_err().to_string();
        assert!(err.contains("methods[0].name = 3"), "{err}");
    }

    const GOOD: &str = "[[methods]]\nkind = \"evidence-grid\"\n\n[[methods]]\nkind = \"elden\"\n";

    #[test]
    fn methods_parse_in_order() {
        let specs = parse(GOOD).unwrap();
        let kinds: Vec<&str> = specs.iter().map(|s| s.kind()).collect();
        assert_eq!(kinds, ["evidence-grid", "elden"]);
    }

    #[test]
    fn errors_name_file_line_method_and_key() {
        let cases = [
            (
                "\n[[methods]]\nkind = \"sift\"\n",
                7,
                "methods[2]",
                "unknown variant `sift`",
            ),
            (
                "\n[[methods]]\nkind = \"elden\"\nbins = 3\n",
                7,
                "methods[2]",
                "`bins`",
            ),
            (
                "\n[[methods]]\nkind = \"scan-context\"\nrings = \"x\"\n",
                7,
                "methods[2]",
                "expected usize",
            ),
            (
                "\n[[methods]]\nkind = \"scan-context\"\nsectors = 30\n",
                7,
                "methods[2].sectors = 30",
                "4 to 720, a multiple of 4",
            ),
            (
                "\n[[methods]]\nkind = \"evidence-grid\"\nmetric = \"ternary\"\ntau = 2.0\n",
                7,
                "methods[2].tau = 2",
                "0 < tau < 1",
            ),
            (
                "\n[[methods]]\nkind = \"elden\"\n",
                7,
                "methods[2] repeats methods[1]",
                "once",
            ),
            ("\n[[methods]]\nrings = 3\n", 7, "methods[2]", "kind"),
        ];
        for (extra, line, what, detail) in cases {
            let text = format!("{GOOD}{extra}");
            let err = parse(&text).unwrap_err().to_string();
            assert!(err.starts_with(&format!("baselines.toml:{line}:")), "{err}");
            assert!(err.contains(what) && err.contains(detail), "{err}");
        }
        let err = parse_methods(Path::new("b.toml"), "", &[])
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("b.toml") && err.contains("[[methods]]"),
            "{err}"
        );
    }
}

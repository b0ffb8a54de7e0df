//! The order of the files inside each crate (ARCHITECTURE.md, "Layout"), one level below
//! `crate_layering.rs`: no crate has an import cycle between its files, and the harness's folders
//! import only downhill, in the order written in `HARNESS_ORDER`. A failure names the file and
//! line of each offending import.

mod module_graph;

use module_graph::{ModPath, ModuleGraph, read_crate};
use std::path::Path;

/// The harness's folders and base files, lowest first: each may import only itself and those
/// before it. `lib.rs` (the root, only `mod` lines) is outside the order.
const HARNESS_ORDER: [&str; 14] = [
    "settings",
    "error",
    "progress",
    "seeds",
    "files",
    "simulate",
    "protocol",
    "claims",
    "experiment",
    "study",
    "figures",
    "report",
    "bench",
    "ops",
];

const CRATES: [&str; 6] = [
    "crates/grid",
    "crates/sim",
    "crates/learner",
    "crates/harness",
    "crates/cli",
    "xtask",
];

fn graph_of(crate_dir: &str) -> ModuleGraph {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap();
    ModuleGraph::new(&read_crate(&root.join(crate_dir).join("src")))
}

fn cycle_report(crate_dir: &str, g: &ModuleGraph) -> Vec<String> {
    g.cycles()
        .iter()
        .map(|c| {
            format!(
                "{crate_dir}: import cycle between files:\n{}",
                g.describe_cycle(c)
            )
        })
        .collect()
}

/// Imports that run uphill in `order` (by the first segment of the module path).
fn uphill(g: &ModuleGraph, order: &[&str]) -> Vec<String> {
    let rank = |m: &ModPath| m.first().and_then(|f| order.iter().position(|o| o == f));
    let mut out = Vec::new();
    for (from, edges) in &g.edges {
        let Some(a) = rank(from) else { continue };
        for e in edges {
            if let Some(b) = rank(&e.to)
                && b > a
            {
                out.push(format!(
                    "{}:{} imports {} ({} may not import {}: see the order in lib.rs)",
                    g.files[from], e.line, g.files[&e.to], order[a], order[b]
                ));
            }
        }
    }
    out
}

#[test]
fn no_crate_has_an_import_cycle_between_its_files() {
    let mut failures = Vec::new();
    for c in CRATES {
        failures.extend(cycle_report(c, &graph_of(c)));
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn the_harness_folders_import_downhill() {
    let g = graph_of("crates/harness");
    // Every top-level file or folder of the harness has its place in the order.
    for m in g.files.keys() {
        if let Some(first) = m.first() {
            assert!(
                HARNESS_ORDER.contains(&first.as_str()),
                "crates/harness/src/{} is in no layer of HARNESS_ORDER",
                g.files[m]
            );
        }
    }
    let bad = uphill(&g, &HARNESS_ORDER);
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}

#[test]
fn the_harness_top_level_is_small_and_every_folder_root_says_what_lives_there() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../crates/harness/src");
    let mut top_files = 0;
    for entry in std::fs::read_dir(&root).unwrap() {
        let path = entry.unwrap().path();
        if path.is_file() {
            top_files += 1;
        } else {
            let mod_rs = path.join("mod.rs");
            let text = std::fs::read_to_string(&mod_rs)
                .unwrap_or_else(|_| panic!("{} has no mod.rs", path.display()));
            assert!(
                text.starts_with("//!"),
                "{}: no //! paragraph",
                mod_rs.display()
            );
            assert!(
                text.contains("May import"),
                "{}: does not say what it may import",
                mod_rs.display()
            );
            for line in text.lines().filter(|l| !l.trim().is_empty()) {
                let l = line.trim_start();
                let allowed = l.starts_with("//")
                    || l.starts_with("mod ")
                    || l.starts_with("pub mod ")
                    || l.starts_with("pub(crate) mod ")
                    || l.starts_with("pub use ")
                    || l.starts_with("#[cfg(test)]")
                    || !line.starts_with(|c: char| c.is_alphanumeric() || c == '#');
                assert!(
                    allowed,
                    "{}: a root file holds only mod and pub use lines: {line}",
                    mod_rs.display()
                );
            }
        }
    }
    assert!(
        top_files <= 12,
        "crates/harness/src has {top_files} files at its top level"
    );
}

// The checks can fail: a synthetic crate with a cycle through a re-export and an uphill import.

fn synthetic(files: &[(&str, &str)]) -> ModuleGraph {
    let files: Vec<(ModPath, String, String)> = files
        .iter()
        .map(|(name, text)| {
            (
                module_graph::module_path(name),
                name.to_string(),
                text.to_string(),
            )
        })
        .collect();
    ModuleGraph::new(&files)
}

#[test]
fn a_cycle_through_a_reexport_is_found_with_its_lines() {
    let g = synthetic(&[
        ("lib.rs", "mod a;\nmod b;\n"),
        ("a/mod.rs", "//! a\nmod x;\npub use x::Thing;\n"),
        ("a/x.rs", "use crate::b::Other;\npub struct Thing;\n"),
        ("b/mod.rs", "//! b\nmod y;\npub use y::Other;\n"),
        (
            "b/y.rs",
            "pub struct Other;\nfn f() { let _ = crate::a::Thing; }\n",
        ),
    ]);
    let cycles = g.cycles();
    assert_eq!(cycles.len(), 1, "{cycles:?}");
    let text = g.describe_cycle(&cycles[0]);
    assert!(text.contains("a/x.rs:1 uses b/y.rs"), "{text}");
    assert!(text.contains("b/y.rs:2 uses a/x.rs"), "{text}");
    let bad = uphill(&g, &["a", "b"]);
    assert_eq!(bad.len(), 1, "{bad:?}");
    assert!(bad[0].starts_with("a/x.rs:1 imports b/y.rs"), "{bad:?}");
}

#[test]
fn reexports_comments_strings_and_tests_make_no_edges() {
    let g = synthetic(&[
        ("lib.rs", "pub mod a;\npub mod b;\npub use b::Other;\n"),
        (
            "a.rs",
            "// use crate::b::Other;\nconst S: &str = \"crate::b::Other\";\npub fn f() {}\n#[cfg(test)]\nmod tests {\n    use super::*;\n    #[test]\n    fn t() { f() }\n}\n",
        ),
        ("b.rs", "use crate::a::f;\npub struct Other;\n"),
    ]);
    assert!(g.cycles().is_empty(), "{:?}", g.edges);
    assert_eq!(g.longest_chain().len(), 2);
}

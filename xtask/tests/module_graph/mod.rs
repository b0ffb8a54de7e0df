//! The import graph between the files of one crate, read from its sources: file `A` depends on
//! file `B` when `A` names an item defined in `B` through a `use crate::…` or `use super::…`
//! line, or through a `crate::…` / `super::…` path in its code. A path that reaches an item
//! through a `pub use` re-export is followed to the file that defines the item, so a folder's
//! root file that only re-exports is not a hub of false cycles. `pub use` lines themselves are
//! not dependencies (they only pass names on), and `super::` inside an inline `mod tests { … }`
//! means the file itself.
//!
//! The reader is lexical, not a compiler: comments and string literals are blanked first, and an
//! item is recognised by its declaring keyword at the start of a line.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// A module path inside a crate: `["study", "runner"]`; the crate root is empty.
pub type ModPath = Vec<String>;

/// One use of another file: the target module, and the line of the use in the source file.
#[derive(Debug, Clone)]
pub struct Edge {
    pub to: ModPath,
    pub line: usize,
}

/// One path written in a file.
#[derive(Debug, Clone)]
struct PathUse {
    path: String,
    line: usize,
    /// Inline `mod x { … }` blocks around the use (each takes one `super::` step).
    inline_depth: usize,
    /// Whether it is a `pub use` (a re-export).
    reexport: bool,
}

#[derive(Debug, Default)]
struct ModuleText {
    defines: BTreeSet<String>,
    uses: Vec<PathUse>,
}

/// The graph of one crate: its files (by module path, with their file names) and edges.
#[derive(Debug, Default)]
pub struct ModuleGraph {
    pub files: BTreeMap<ModPath, String>,
    pub edges: BTreeMap<ModPath, Vec<Edge>>,
}

/// Reads every `.rs` file under `src` into `(module path, file name relative to src, text)`.
pub fn read_crate(src: &Path) -> Vec<(ModPath, String, String)> {
    let mut out = Vec::new();
    let mut stack = vec![src.to_path_buf()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|e| e == "rs") {
                let rel = path
                    .strip_prefix(src)
                    .unwrap()
                    .to_string_lossy()
                    .replace('\\', "/");
                let text = std::fs::read_to_string(&path).unwrap();
                out.push((module_path(&rel), rel, text));
            }
        }
    }
    out.sort();
    out
}

/// `study/runner.rs` → `["study", "runner"]`; `study/mod.rs` → `["study"]`; `lib.rs` → `[]`.
pub fn module_path(rel: &str) -> ModPath {
    let mut parts: Vec<String> = rel
        .trim_end_matches(".rs")
        .split('/')
        .map(String::from)
        .collect();
    if parts.last().is_some_and(|p| p == "mod") {
        parts.pop();
    }
    if parts.len() == 1 && (parts[0] == "lib" || parts[0] == "main") {
        parts.clear();
    }
    parts
}

/// Blanks comments and the contents of string and char literals, keeping every newline.
fn blank(text: &str) -> String {
    let b: Vec<char> = text.chars().collect();
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    while i < b.len() {
        let c = b[i];
        let next = b.get(i + 1).copied();
        if c == '/' && next == Some('/') {
            while i < b.len() && b[i] != '\n' {
                i += 1;
            }
        } else if c == '/' && next == Some('*') {
            let mut depth = 0;
            while i < b.len() {
                if b[i] == '/' && b.get(i + 1) == Some(&'*') {
                    depth += 1;
                    i += 2;
                } else if b[i] == '*' && b.get(i + 1) == Some(&'/') {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    if b[i] == '\n' {
                        out.push('\n');
                    }
                    i += 1;
                }
            }
        } else if c == 'r' && (next == Some('"') || (next == Some('#') && raw_string_at(&b, i))) {
            // Raw string r"…" or r#"…"#.
            let mut j = i + 1;
            let mut hashes = 0;
            while b[j] == '#' {
                hashes += 1;
                j += 1;
            }
            j += 1;
            loop {
                if j >= b.len() {
                    break;
                }
                if b[j] == '"' && (0..hashes).all(|h| b.get(j + 1 + h) == Some(&'#')) {
                    j += 1 + hashes;
                    break;
                }
                if b[j] == '\n' {
                    out.push('\n');
                }
                j += 1;
            }
            out.push_str("\"\"");
            i = j;
        } else if c == '"' {
            i += 1;
            while i < b.len() && b[i] != '"' {
                if b[i] == '\\' {
                    i += 1;
                }
                if i < b.len() && b[i] == '\n' {
                    out.push('\n');
                }
                i += 1;
            }
            out.push_str("\"\"");
            i += 1;
        } else if c == '\'' && is_char_literal(&b, i) {
            let mut j = i + 1;
            if b[j] == '\\' {
                j += 1;
            }
            j += 1;
            while j < b.len() && b[j] != '\'' {
                j += 1;
            }
            out.push_str("' '");
            i = j + 1;
        } else {
            out.push(c);
            i += 1;
        }
    }
    out
}

fn raw_string_at(b: &[char], i: usize) -> bool {
    let mut j = i + 1;
    while j < b.len() && b[j] == '#' {
        j += 1;
    }
    j < b.len() && b[j] == '"' && (i == 0 || !b[i - 1].is_alphanumeric() && b[i - 1] != '_')
}

/// A `'` that opens a char literal (`'a'`, `'\n'`), not a lifetime (`'a`).
fn is_char_literal(b: &[char], i: usize) -> bool {
    matches!(
        (b.get(i + 1), b.get(i + 2)),
        (Some('\\'), _) | (Some(_), Some('\''))
    )
}

fn is_ident(c: char) -> bool {
    c.is_alphanumeric() || c == '_'
}

/// The items a file declares at the start of a line (fn, struct, enum, trait, type, const,
/// static, union, macro_rules!), at any nesting.
fn declared_items(text: &str) -> BTreeSet<String> {
    const KEYWORDS: [&str; 9] = [
        "fn",
        "struct",
        "enum",
        "trait",
        "type",
        "const",
        "static",
        "union",
        "macro_rules!",
    ];
    let mut out = BTreeSet::new();
    for line in text.lines() {
        let mut words: Vec<&str> = line.split_whitespace().collect();
        // Drop visibility and qualifiers.
        while let Some(w) = words.first() {
            if w.starts_with("pub") || ["unsafe", "async", "extern", "default"].contains(w) {
                words.remove(0);
            } else {
                break;
            }
        }
        if words.len() >= 2 && words[0] == "const" && words[1] == "fn" {
            words.remove(0);
        }
        if words.len() >= 2 && KEYWORDS.contains(&words[0]) {
            let name: String = words[1].chars().take_while(|&c| is_ident(c)).collect();
            if !name.is_empty() {
                out.insert(name);
            }
        }
    }
    out
}

/// Splits `a::{b, c::{d, e}}` into `a::b`, `a::c::d`, `a::c::e` (dropping `as` renames).
fn expand_tree(tree: &str) -> Vec<String> {
    let tree = tree.trim();
    if let Some(open) = tree.find('{')
        && tree.ends_with('}')
    {
        let prefix = tree[..open].trim_end_matches("::").trim();
        let inner = &tree[open + 1..tree.len() - 1];
        let mut parts = Vec::new();
        let (mut depth, mut start) = (0, 0);
        for (i, c) in inner.char_indices() {
            match c {
                '{' => depth += 1,
                '}' => depth -= 1,
                ',' if depth == 0 => {
                    parts.push(&inner[start..i]);
                    start = i + 1;
                }
                _ => {}
            }
        }
        parts.push(&inner[start..]);
        return parts
            .into_iter()
            .filter(|p| !p.trim().is_empty())
            .flat_map(expand_tree)
            .map(|p| {
                if prefix.is_empty() {
                    p
                } else if p == "self" {
                    prefix.to_string()
                } else {
                    format!("{prefix}::{p}")
                }
            })
            .collect();
    }
    let tree = tree.split(" as ").next().unwrap_or(tree).trim();
    vec![tree.split_whitespace().collect::<Vec<_>>().join("")]
}

/// The inline-module depth at each byte of `text`: how many `mod name {` blocks enclose it.
fn inline_depths(text: &str) -> Vec<usize> {
    let bytes = text.as_bytes();
    let mut depths = vec![0; bytes.len() + 1];
    let mut stack: Vec<bool> = Vec::new();
    let mut pending_mod = false;
    let mut i = 0;
    while i < bytes.len() {
        let c = bytes[i] as char;
        if text[i..].starts_with("mod ") && (i == 0 || !is_ident(bytes[i - 1] as char)) {
            // `mod name {` opens an inline module; `mod name;` does not.
            let rest = &text[i + 4..];
            let name_len = rest.chars().take_while(|&c| is_ident(c)).count();
            let after = rest[name_len..].trim_start();
            pending_mod = after.starts_with('{');
        }
        if c == '{' {
            stack.push(pending_mod);
            pending_mod = false;
        } else if c == '}' {
            stack.pop();
        }
        depths[i] = stack.iter().filter(|&&m| m).count();
        i += 1;
    }
    depths
}

fn line_of(text: &str, pos: usize) -> usize {
    text[..pos].matches('\n').count() + 1
}

/// Every path a file writes: the trees of its `use` statements, and `crate::…` / `super::…`
/// paths in its code.
fn paths_in(text: &str) -> Vec<PathUse> {
    let depths = inline_depths(text);
    let mut out = Vec::new();
    let mut use_spans: Vec<(usize, usize)> = Vec::new();
    let mut pos = 0;
    while let Some(found) = text[pos..].find("use ") {
        let at = pos + found;
        pos = at + 4;
        if at > 0 && is_ident(text.as_bytes()[at - 1] as char) {
            continue;
        }
        let line_start = text[..at].rfind('\n').map_or(0, |n| n + 1);
        let before = text[line_start..at].trim();
        let reexport = before.starts_with("pub");
        // A `use` starts a line, or follows visibility or an attribute (`#[cfg(test)] use …`).
        if !(before.is_empty() || reexport || before.ends_with(']')) {
            continue;
        }
        let Some(end) = text[at..].find(';') else {
            break;
        };
        let tree = &text[at + 4..at + end];
        for path in expand_tree(tree) {
            out.push(PathUse {
                path,
                line: line_of(text, at),
                inline_depth: depths[at],
                reexport,
            });
        }
        use_spans.push((at, at + end));
    }
    for root in ["crate::", "super::"] {
        let mut pos = 0;
        while let Some(found) = text[pos..].find(root) {
            let at = pos + found;
            pos = at + root.len();
            if at > 0 {
                let prev = text.as_bytes()[at - 1] as char;
                if is_ident(prev) || prev == ':' {
                    continue;
                }
            }
            if use_spans.iter().any(|&(s, e)| at >= s && at <= e) {
                continue;
            }
            let len = text[at..]
                .char_indices()
                .take_while(|&(_, c)| is_ident(c) || c == ':')
                .last()
                .map_or(0, |(i, c)| i + c.len_utf8());
            out.push(PathUse {
                path: text[at..at + len].trim_end_matches(':').to_string(),
                line: line_of(text, at),
                inline_depth: depths[at],
                reexport: false,
            });
        }
    }
    out
}

impl ModuleGraph {
    /// The graph of the files `(module path, file name, text)` of one crate.
    pub fn new(files: &[(ModPath, String, String)]) -> Self {
        let texts: BTreeMap<ModPath, ModuleText> = files
            .iter()
            .map(|(m, _, text)| {
                let text = blank(text);
                (
                    m.clone(),
                    ModuleText {
                        defines: declared_items(&text),
                        uses: paths_in(&text),
                    },
                )
            })
            .collect();
        let mut graph = ModuleGraph {
            files: files
                .iter()
                .map(|(m, f, _)| (m.clone(), f.clone()))
                .collect(),
            edges: BTreeMap::new(),
        };
        for (m, t) in &texts {
            let mut seen = BTreeSet::new();
            let mut edges = Vec::new();
            for u in t.uses.iter().filter(|u| !u.reexport) {
                if let Some(to) = resolve(&texts, m, &u.path, u.inline_depth, 0)
                    && &to != m
                    && !to.is_empty()
                    && seen.insert(to.clone())
                {
                    edges.push(Edge { to, line: u.line });
                }
            }
            graph.edges.insert(m.clone(), edges);
        }
        graph
    }

    /// The cycles: every strongly connected component of more than one file (Tarjan).
    pub fn cycles(&self) -> Vec<Vec<ModPath>> {
        struct State<'a> {
            g: &'a ModuleGraph,
            index: BTreeMap<&'a ModPath, usize>,
            low: BTreeMap<&'a ModPath, usize>,
            stack: Vec<&'a ModPath>,
            on: BTreeSet<&'a ModPath>,
            next: usize,
            out: Vec<Vec<ModPath>>,
        }
        fn visit<'a>(s: &mut State<'a>, v: &'a ModPath) {
            s.index.insert(v, s.next);
            s.low.insert(v, s.next);
            s.next += 1;
            s.stack.push(v);
            s.on.insert(v);
            for e in s.g.edges.get(v).into_iter().flatten() {
                let Some((w, _)) = s.g.files.get_key_value(&e.to) else {
                    continue;
                };
                if !s.index.contains_key(w) {
                    visit(s, w);
                    let lw = s.low[w];
                    let lv = s.low.get_mut(v).unwrap();
                    *lv = (*lv).min(lw);
                } else if s.on.contains(w) {
                    let iw = s.index[w];
                    let lv = s.low.get_mut(v).unwrap();
                    *lv = (*lv).min(iw);
                }
            }
            if s.low[v] == s.index[v] {
                let mut comp = Vec::new();
                loop {
                    let w = s.stack.pop().unwrap();
                    s.on.remove(w);
                    comp.push(w.clone());
                    if w == v {
                        break;
                    }
                }
                if comp.len() > 1 {
                    comp.sort();
                    s.out.push(comp);
                }
            }
        }
        let mut s = State {
            g: self,
            index: BTreeMap::new(),
            low: BTreeMap::new(),
            stack: Vec::new(),
            on: BTreeSet::new(),
            next: 0,
            out: Vec::new(),
        };
        for v in self.files.keys() {
            if !s.index.contains_key(v) {
                visit(&mut s, v);
            }
        }
        s.out
    }

    /// The edges inside one cycle, as `file:line uses file` lines for a failure message.
    pub fn describe_cycle(&self, cycle: &[ModPath]) -> String {
        let mut out = String::new();
        for m in cycle {
            for e in self.edges.get(m).into_iter().flatten() {
                if cycle.contains(&e.to) {
                    out.push_str(&format!(
                        "  {}:{} uses {}\n",
                        self.files[m], e.line, self.files[&e.to]
                    ));
                }
            }
        }
        out
    }

    /// The longest chain of imports (the graph must have no cycle).
    pub fn longest_chain(&self) -> Vec<ModPath> {
        fn chain<'a>(
            g: &'a ModuleGraph,
            v: &'a ModPath,
            memo: &mut BTreeMap<&'a ModPath, Vec<ModPath>>,
        ) -> Vec<ModPath> {
            if let Some(c) = memo.get(v) {
                return c.clone();
            }
            let mut best = vec![v.clone()];
            for e in g.edges.get(v).into_iter().flatten() {
                let Some((w, _)) = g.files.get_key_value(&e.to) else {
                    continue;
                };
                let rest = chain(g, w, memo);
                if rest.len() + 1 > best.len() {
                    best = std::iter::once(v.clone()).chain(rest).collect();
                }
            }
            memo.insert(v, best.clone());
            best
        }
        let mut memo = BTreeMap::new();
        let mut best = Vec::new();
        for v in self.files.keys() {
            let c = chain(self, v, &mut memo);
            if c.len() > best.len() {
                best = c;
            }
        }
        best
    }
}

/// The file that defines what `path` (written in module `from`) names, following `pub use`
/// re-exports; `None` for paths outside the crate.
fn resolve(
    texts: &BTreeMap<ModPath, ModuleText>,
    from: &ModPath,
    path: &str,
    inline_depth: usize,
    hops: usize,
) -> Option<ModPath> {
    if hops > 16 {
        return None;
    }
    let mut segs: Vec<&str> = path.split("::").filter(|s| !s.is_empty()).collect();
    let mut base: ModPath;
    if segs.first() == Some(&"crate") {
        base = Vec::new();
        segs.remove(0);
    } else if segs.first() == Some(&"super") || segs.first() == Some(&"self") {
        base = from.clone();
        let mut depth = inline_depth;
        while let Some(&s) = segs.first() {
            match s {
                "super" if depth > 0 => depth -= 1,
                "super" => {
                    base.pop();
                }
                "self" => {}
                _ => break,
            }
            segs.remove(0);
        }
    } else {
        // A path relative to the module itself (`pub use runner::StudyRunner;` in a folder's
        // root names its child `runner`); anything else is outside the crate.
        let mut child = from.clone();
        child.push(segs.first()?.to_string());
        if !texts.contains_key(&child) {
            return None;
        }
        base = from.clone();
    }
    let mut i = 0;
    while i < segs.len() {
        let mut next = base.clone();
        next.push(segs[i].to_string());
        if texts.contains_key(&next) {
            base = next;
            i += 1;
        } else {
            break;
        }
    }
    let Some(&name) = segs.get(i) else {
        return Some(base);
    };
    let module = texts.get(&base)?;
    if name == "*" || module.defines.contains(name) {
        return Some(base);
    }
    for u in module.uses.iter().filter(|u| u.reexport) {
        if u.path.rsplit("::").next() == Some(name)
            && let Some(to) = resolve(texts, &base, &u.path, u.inline_depth, hops + 1)
        {
            return Some(to);
        }
    }
    Some(base)
}

//! The layout stated in the crate documentation, checked on the source: every `crate::` path of
//! the library code (tests excluded) is an edge from the module it is written in to the module it
//! names; the modules must form no cycle, and an edge between groups must go down the order
//! [`LAYERS`] (a group uses only the groups before it).
//!
//! A module is `group::name` inside the groups [`GROUPS`] (`solve::identify`), else the top-level
//! module (`report`, `cli`, `error`). The paths kept at the crate root for compatibility
//! (`crate::data`, `crate::MeasurementSet`) are resolved through `lib.rs`'s `pub use` lines.

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::{Path, PathBuf};

/// The groups holding modules, one folder each.
const GROUPS: [&str; 4] = ["io", "model", "solve", "workflow"];

/// Bottom to top: a module may use modules of its own group or of the groups before it.
const LAYERS: [&str; 7] = ["error", "io", "model", "solve", "workflow", "report", "cli"];

/// The `.rs` files under `dir`, recursively, in a stable order.
fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<PathBuf> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|e| e == "rs") {
            out.push(p);
        }
    }
}

/// The module path of a file: `io/data/load.rs` → `[io, data, load]`, `cli/mod.rs` → `[cli]`.
fn module_path(src: &Path, file: &Path) -> Vec<String> {
    let rel = file.strip_prefix(src).unwrap().with_extension("");
    let mut segs: Vec<String> = rel
        .components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect();
    if segs.last().is_some_and(|s| s == "mod" || s == "lib") {
        segs.pop();
    }
    segs
}

/// The module (graph node) a module path belongs to.
fn node_of(segs: &[String]) -> Option<String> {
    match segs {
        [] => None,
        [g] if GROUPS.contains(&g.as_str()) => None,
        [g, m, ..] if GROUPS.contains(&g.as_str()) => Some(format!("{g}::{m}")),
        [m, ..] => Some(m.clone()),
    }
}

fn group_of(node: &str) -> &str {
    node.split("::").next().unwrap()
}

/// The text without comments; strings and character literals kept (a `#[serde(with = "…")]`
/// names a module too).
fn strip_comments(text: &str) -> String {
    let c: Vec<char> = text.chars().collect();
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    while i < c.len() {
        match c[i] {
            '/' if c.get(i + 1) == Some(&'/') => {
                while i < c.len() && c[i] != '\n' {
                    i += 1;
                }
            }
            '/' if c.get(i + 1) == Some(&'*') => {
                let mut depth = 0;
                while i < c.len() {
                    if c[i] == '/' && c.get(i + 1) == Some(&'*') {
                        depth += 1;
                        i += 2;
                    } else if c[i] == '*' && c.get(i + 1) == Some(&'/') {
                        depth -= 1;
                        i += 2;
                        if depth == 0 {
                            break;
                        }
                    } else {
                        i += 1;
                    }
                }
            }
            '"' => {
                out.push('"');
                i += 1;
                while i < c.len() && c[i] != '"' {
                    if c[i] == '\\' {
                        out.push(c[i]);
                        i += 1;
                    }
                    out.push(c[i]);
                    i += 1;
                }
                out.push('"');
                i += 1;
            }
            // A character literal (`'"'`, `'\\'`), not a lifetime.
            '\'' if c.get(i + 1) == Some(&'\\') || c.get(i + 2) == Some(&'\'') => {
                let from = if c.get(i + 1) == Some(&'\\') {
                    i + 3
                } else {
                    i + 2
                };
                let end = (from..c.len())
                    .find(|&k| c[k] == '\'')
                    .unwrap_or(c.len() - 1);
                out.extend(&c[i..=end]);
                i = end + 1;
            }
            ch => {
                out.push(ch);
                i += 1;
            }
        }
    }
    out
}

/// The text without the items under `#[cfg(test)]` (the tests may use any module).
fn strip_tests(text: &str) -> String {
    let mut out = String::new();
    let mut rest = text;
    while let Some(k) = rest.find("#[cfg(test)]") {
        out.push_str(&rest[..k]);
        let after = &rest[k..];
        let brace = after.find('{');
        let semi = after.find(';');
        let end = match (brace, semi) {
            (Some(b), Some(s)) if s < b => s + 1,
            (Some(b), _) => {
                let mut depth = 0;
                let mut end = after.len();
                for (j, ch) in after[b..].char_indices() {
                    match ch {
                        '{' => depth += 1,
                        '}' => {
                            depth -= 1;
                            if depth == 0 {
                                end = b + j + 1;
                                break;
                            }
                        }
                        _ => {}
                    }
                }
                end
            }
            (None, Some(s)) => s + 1,
            (None, None) => after.len(),
        };
        rest = &after[end..];
    }
    out.push_str(rest);
    out
}

fn is_ident(ch: char) -> bool {
    ch.is_alphanumeric() || ch == '_'
}

/// Parses a use tree at `s` (after `crate::`), appending its full paths to `out`.
fn use_tree(s: &str, prefix: &[String], out: &mut Vec<Vec<String>>) -> usize {
    let mut path = prefix.to_vec();
    let mut i = 0;
    let b = s.as_bytes();
    loop {
        while i < b.len() && (b[i] as char).is_whitespace() {
            i += 1;
        }
        if i < b.len() && b[i] == b'{' {
            i += 1;
            loop {
                while i < b.len() && (b[i] as char).is_whitespace() || i < b.len() && b[i] == b',' {
                    i += 1;
                }
                if i >= b.len() || b[i] == b'}' {
                    return i + 1;
                }
                i += use_tree(&s[i..], &path, out);
            }
        }
        let start = i;
        while i < s.len() && is_ident(s[i..].chars().next().unwrap()) {
            i += s[i..].chars().next().unwrap().len_utf8();
        }
        if start == i {
            out.push(path);
            return i;
        }
        path.push(s[start..i].to_string());
        if s[i..].starts_with("::") {
            i += 2;
        } else {
            out.push(path);
            return i;
        }
    }
}

/// Every `crate::` path in `code`, as segments.
fn crate_paths(code: &str) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    let mut from = 0;
    while let Some(k) = code[from..].find("crate::") {
        let at = from + k;
        let before = code[..at].chars().next_back();
        from = at + "crate::".len();
        if before.is_some_and(|c| is_ident(c) || c == '$') {
            continue;
        }
        from += use_tree(&code[from..], &[], &mut out);
    }
    out
}

/// The root's compatibility paths: alias or item name → the module it stands for.
fn root_aliases(lib: &str) -> BTreeMap<String, String> {
    let code = strip_comments(lib);
    let mut paths = Vec::new();
    for stmt in code.split(';') {
        if let Some(k) = stmt.find("pub use ") {
            use_tree(&stmt[k + "pub use ".len()..], &[], &mut paths);
        }
    }
    let mut aliases = BTreeMap::new();
    // Module aliases first (`pub use io::{data, …}`), then items through them.
    for p in &paths {
        if let [g, m] = p.as_slice() {
            if GROUPS.contains(&g.as_str()) {
                aliases.insert(m.clone(), format!("{g}::{m}"));
            }
        }
    }
    for p in &paths {
        let item = p.last().unwrap().clone();
        if aliases.contains_key(&item) {
            continue;
        }
        let node = if p[0] == "error" {
            "error".to_string()
        } else if let Some(n) = aliases.get(&p[0]) {
            n.clone()
        } else {
            node_of(p).unwrap()
        };
        aliases.insert(item, node);
    }
    aliases
}

/// The module a `crate::` path names (`None` for a group's own folder module).
fn target(path: &[String], aliases: &BTreeMap<String, String>) -> Option<String> {
    let first = path.first()?;
    if let Some(n) = aliases.get(first) {
        return Some(n.clone());
    }
    if GROUPS.contains(&first.as_str()) {
        return node_of(path);
    }
    match first.as_str() {
        "error" | "report" | "cli" => Some(first.clone()),
        "Error" => Some("error".into()),
        _ => panic!("unresolved path crate::{}", path.join("::")),
    }
}

/// module → modules it uses (with the file of the first use), from the source under `src`.
fn edges(src: &Path) -> BTreeMap<String, BTreeMap<String, String>> {
    let aliases = root_aliases(&fs::read_to_string(src.join("lib.rs")).unwrap());
    let mut files = Vec::new();
    rust_files(src, &mut files);
    let mut graph: BTreeMap<String, BTreeMap<String, String>> = BTreeMap::new();
    for f in files {
        let segs = module_path(src, &f);
        if segs
            .first()
            .is_some_and(|s| s == "bin" || s == "architecture")
        {
            continue;
        }
        let Some(from) = node_of(&segs) else { continue };
        let code = strip_tests(&strip_comments(&fs::read_to_string(&f).unwrap()));
        assert!(
            !code.contains("super::super"),
            "{}: a path leaving its module by super::super",
            f.display()
        );
        let out = graph.entry(from.clone()).or_default();
        for p in crate_paths(&code) {
            if let Some(to) = target(&p, &aliases) {
                if to != from {
                    out.entry(to).or_insert_with(|| f.display().to_string());
                }
            }
        }
    }
    graph
}

/// A cycle of `graph`, if any (as the list of nodes around it).
fn find_cycle(graph: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    fn visit(
        n: &str,
        graph: &BTreeMap<String, BTreeSet<String>>,
        state: &mut BTreeMap<String, u8>,
        stack: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        match state.get(n) {
            Some(2) => return None,
            Some(1) => {
                let k = stack.iter().position(|s| s == n).unwrap();
                let mut cycle = stack[k..].to_vec();
                cycle.push(n.to_string());
                return Some(cycle);
            }
            _ => {}
        }
        state.insert(n.to_string(), 1);
        stack.push(n.to_string());
        for m in graph.get(n).into_iter().flatten() {
            if let Some(c) = visit(m, graph, state, stack) {
                return Some(c);
            }
        }
        stack.pop();
        state.insert(n.to_string(), 2);
        None
    }
    let mut state = BTreeMap::new();
    graph
        .keys()
        .find_map(|n| visit(n, graph, &mut state, &mut Vec::new()))
}

fn src() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src")
}

#[test]
fn no_cycle_between_modules() {
    let g = edges(&src());
    let simple: BTreeMap<String, BTreeSet<String>> = g
        .iter()
        .map(|(k, v)| (k.clone(), v.keys().cloned().collect()))
        .collect();
    if let Some(c) = find_cycle(&simple) {
        let steps: Vec<String> = c
            .windows(2)
            .map(|w| format!("{} → {} ({})", w[0], w[1], g[&w[0]][&w[1]]))
            .collect();
        panic!("module cycle:\n  {}", steps.join("\n  "));
    }
}

#[test]
fn groups_use_only_the_groups_below() {
    let rank = |n: &str| {
        LAYERS
            .iter()
            .position(|l| *l == group_of(n))
            .unwrap_or_else(|| panic!("{n} is in no layer"))
    };
    let mut upward = Vec::new();
    for (from, tos) in edges(&src()) {
        for (to, file) in tos {
            if rank(&to) > rank(&from) {
                upward.push(format!("{from} → {to} ({file})"));
            }
        }
    }
    assert!(
        upward.is_empty(),
        "edges up the layers:\n  {}",
        upward.join("\n  ")
    );
}

#[test]
fn the_scan_sees_the_known_edges() {
    // Guards against a scanner that finds nothing: edges written as `use crate::…`, through a
    // root alias, inside braces, and in a serde attribute string.
    let g = edges(&src());
    for (from, to) in [
        ("solve::identify", "model::measure"),
        ("solve::diagnostics", "io::kind"),
        ("io::data", "error"),
        ("workflow::model_io", "io::kind"),
        ("cli", "workflow::calibrate"),
    ] {
        assert!(
            g.get(from).is_some_and(|t| t.contains_key(to)),
            "{from} → {to} not found"
        );
    }
}

#[test]
fn the_cycle_check_finds_a_cycle() {
    let g: BTreeMap<String, BTreeSet<String>> = [("a", "b"), ("b", "c"), ("c", "a"), ("c", "d")]
        .iter()
        .fold(BTreeMap::new(), |mut g, (x, y)| {
            g.entry(x.to_string()).or_default().insert(y.to_string());
            g
        });
    assert_eq!(find_cycle(&g).unwrap(), ["a", "b", "c", "a"]);
    let mut acyclic = g.clone();
    acyclic.get_mut("c").unwrap().remove("a");
    assert!(find_cycle(&acyclic).is_none());
    let paths =
        crate_paths("use crate::{io::data::{A, B}, Error}; x = crate::solve::qr::f(); $crate::no");
    assert_eq!(
        paths,
        [
            vec!["io", "data", "A"],
            vec!["io", "data", "B"],
            vec!["Error"],
            vec!["solve", "qr", "f"]
        ]
    );
}

/// The integration tests link the crate once each: at most three binaries (a `tests/*.rs` file
/// or a `tests/*/main.rs` folder each), so a new test goes into a module of `tests/it/`.
#[test]
fn at_most_three_integration_test_binaries() {
    let tests = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests");
    let binaries: Vec<String> = std::fs::read_dir(&tests)
        .expect("tests/ is readable")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            (p.is_file() && p.extension().is_some_and(|x| x == "rs"))
                || (p.is_dir() && p.join("main.rs").is_file())
        })
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    assert!(
        !binaries.is_empty() && binaries.len() <= 3,
        "integration-test binaries: {binaries:?}"
    );
}

/// The library's messages name settings, never command-line flags (the CLI maps a typed
/// [`crate::error::Setting`] to its flag): no `--name` in the code outside `cli/` and `bin/`,
/// comments and tests excluded.
#[test]
fn no_library_string_names_a_flag() {
    let src = src();
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    let mut found = Vec::new();
    for f in files {
        let rel = f.strip_prefix(&src).unwrap();
        if rel.starts_with("cli") || rel.starts_with("bin") || rel == Path::new("architecture.rs") {
            continue;
        }
        let code = strip_tests(&strip_comments(&fs::read_to_string(&f).unwrap()));
        for (k, _) in code.match_indices("--") {
            let next = code[k + 2..].chars().next().unwrap_or(' ');
            if next.is_ascii_lowercase() {
                let line: String = code[k..].chars().take(30).collect();
                found.push(format!("{}: {line}", rel.display()));
            }
        }
    }
    assert!(
        found.is_empty(),
        "flags named by the library:\n{}",
        found.join("\n")
    );
}

//! The module graph of the compiler crates has no cycle: every `crate::m` path (and `super::m`
//! in a file at the crate root) in a module's code is an edge from the module to `m`, at the
//! level of the crate's top modules; comments and `#[cfg(test)]` code do not count (tests may
//! reach any stage).

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// The `.rs` files under `dir`, recursively.
fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// The code of a file without comments, and without what follows a `#[cfg(test)]` at the
/// start of a line (by this workspace's layout, test modules come last in a file).
fn code(text: &str) -> String {
    let mut out = String::new();
    for line in text.lines() {
        let t = line.trim_start();
        if t.starts_with("#[cfg(test)]") {
            break;
        }
        let line = match line.find("//") {
            Some(i) => &line[..i],
            None => line,
        };
        out.push_str(line);
        out.push('\n');
    }
    out
}

/// The top modules named right after each occurrence of `prefix` (`prefix::m` or
/// `prefix::{m, n::x}`).
fn targets(code: &str, prefix: &str, out: &mut BTreeSet<String>) {
    let word = |s: &str| -> String {
        s.chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect()
    };
    for (i, _) in code.match_indices(prefix) {
        // `super::` inside `a::super::` cannot occur; `crate::` preceded by `$` is a macro's.
        if code[..i].ends_with('$')
            || code[..i].ends_with(|c: char| c.is_alphanumeric() || c == '_')
        {
            continue;
        }
        let rest = &code[i + prefix.len()..];
        if let Some(list) = rest.strip_prefix('{') {
            let end = list.find('}').unwrap_or(list.len());
            for item in list[..end].split(',') {
                let w = word(item.trim());
                if !w.is_empty() {
                    out.insert(w);
                }
            }
        } else {
            let w = word(rest);
            if !w.is_empty() {
                out.insert(w);
            }
        }
    }
}

/// Edges between the top modules of the crate whose sources are in `src`.
fn graph(src: &Path) -> BTreeMap<String, BTreeSet<String>> {
    let mut files = Vec::new();
    rust_files(src, &mut files);
    let tops: BTreeSet<String> = files
        .iter()
        .filter_map(|f| {
            let rel = f.strip_prefix(src).unwrap();
            let first = rel.components().next()?.as_os_str().to_str()?.to_owned();
            Some(first.trim_end_matches(".rs").to_owned())
        })
        .filter(|m| m != "lib" && m != "main")
        .collect();
    let mut g: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for f in &files {
        let rel = f.strip_prefix(src).unwrap();
        let top = rel
            .components()
            .next()
            .unwrap()
            .as_os_str()
            .to_str()
            .unwrap()
            .trim_end_matches(".rs")
            .to_owned();
        // `lib.rs` only declares the modules; files under a `tests/` folder are test modules.
        if top == "lib" || top == "main" || rel.components().any(|c| c.as_os_str() == "tests") {
            continue;
        }
        let text = code(&std::fs::read_to_string(f).unwrap());
        let mut to = BTreeSet::new();
        targets(&text, "crate::", &mut to);
        if rel.components().count() == 1 {
            targets(&text, "super::", &mut to);
        }
        let entry = g.entry(top.clone()).or_default();
        entry.extend(to.into_iter().filter(|m| *m != top && tops.contains(m)));
    }
    g
}

/// A cycle of `g` as a list of modules (first = last), if any.
fn find_cycle(g: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    // 1 = on the current path, 2 = done.
    fn visit(
        m: &str,
        g: &BTreeMap<String, BTreeSet<String>>,
        state: &mut BTreeMap<String, u8>,
        path: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        match state.get(m) {
            Some(2) => return None,
            Some(1) => {
                let from = path.iter().position(|p| p == m).unwrap();
                let mut c = path[from..].to_vec();
                c.push(m.to_owned());
                return Some(c);
            }
            _ => {}
        }
        state.insert(m.to_owned(), 1);
        path.push(m.to_owned());
        for n in g.get(m).into_iter().flatten() {
            if let Some(c) = visit(n, g, state, path) {
                return Some(c);
            }
        }
        path.pop();
        state.insert(m.to_owned(), 2);
        None
    }
    let mut state = BTreeMap::new();
    for m in g.keys() {
        if let Some(c) = visit(m, g, &mut state, &mut Vec::new()) {
            return Some(c);
        }
    }
    None
}

fn crate_src(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join(name)
        .join("src")
}

#[test]
fn the_compiler_crates_have_no_module_cycle() {
    for krate in ["ta40-codegen", "ta40-model", "ta40-core"] {
        let g = graph(&crate_src(krate));
        assert!(g.len() > 3, "{krate}: {g:?}");
        if let Some(c) = find_cycle(&g) {
            panic!("{krate}: module cycle {}", c.join(" → "));
        }
    }
}

#[test]
fn the_scan_finds_a_cycle_where_there_is_one() {
    let dir = std::env::temp_dir().join(format!("ta40_arch_{}", std::process::id()));
    std::fs::create_dir_all(dir.join("b")).unwrap();
    std::fs::write(dir.join("a.rs"), "use crate::{b, c};\n// crate::d\n").unwrap();
    std::fs::write(dir.join("b/mod.rs"), "fn f() { crate::c::g() }\n").unwrap();
    std::fs::write(
        dir.join("c.rs"),
        "use super::a;\n#[cfg(test)]\nuse crate::d;\n",
    )
    .unwrap();
    std::fs::write(dir.join("d.rs"), "fn h() {}\n").unwrap();
    let g = graph(&dir);
    assert_eq!(g["a"], BTreeSet::from(["b".to_owned(), "c".to_owned()]));
    assert_eq!(g["c"], BTreeSet::from(["a".to_owned()]));
    let c = find_cycle(&g).expect("a → c → a");
    assert_eq!(c.first(), c.last());
    assert!(
        c.contains(&"a".to_owned()) && c.contains(&"c".to_owned()),
        "{c:?}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

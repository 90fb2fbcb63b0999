//! The layers of the core, read from the source: physics below, studies above.
//!
//! Every top-level module of `src/` has a layer (the table [`LAYERS`]). A module may use a
//! module of its own layer or of a lower one, never of a higher one, and the module graph has no
//! cycle. The graph is read from the `use crate::…` statements (including `use crate::{a::X,
//! b}` groups) and the inline `crate::a::…` paths of every non-comment line; a file's
//! `#[cfg(test)]` tail (its unit tests) is not part of the graph. A module missing from the
//! table fails the test, so a new module gets a layer when it is added.

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::{Path, PathBuf};

/// `(module, layer)`: 0 ground, 1 physics, 2 blocks, 3 system, 4 analyses, 5 studies.
const LAYERS: &[(&str, u8)] = &[
    // ground: errors, maths, integration, seeds, metrics
    ("error", 0),
    ("math", 0),
    ("integrate", 0),
    ("kinematics", 0),
    ("parallel", 0),
    ("metrics", 0),
    ("caps", 0),
    ("quaternion", 0),
    // physics: environment, hull, actuators, sensors, the vessel catalogue
    ("waves", 1),
    ("wind", 1),
    ("current", 1),
    ("disturbance", 1),
    ("seakeeping", 1),
    ("vessel", 1),
    ("actuator", 1),
    ("sensor", 1),
    ("naval", 1),
    ("hydro", 1),
    // blocks: estimators, laws, allocators, diagnosis, roll-damping laws
    ("estimate", 2),
    ("control", 2),
    ("alloc", 2),
    ("fdi", 2),
    ("rolldamp", 2),
    ("rrd", 2),
    // system: the DP system and the simulation engine
    ("dpsystem", 3),
    ("sim", 3),
    ("course", 3),
    // analyses
    ("batch", 4),
    ("capability", 4),
    // the thesis experiments
    ("studies", 5),
];

fn layer(module: &str) -> Option<u8> {
    LAYERS.iter().find(|(m, _)| *m == module).map(|(_, l)| *l)
}

/// Top-level module names named by the source `text` (`use crate::…` groups and inline paths).
fn used_modules(text: &str) -> BTreeSet<String> {
    let code: String = text
        .split("#[cfg(test)]")
        .next()
        .unwrap_or("")
        .lines()
        .filter(|l| {
            let t = l.trim_start();
            !(t.starts_with("//") || t.starts_with("/*") || t.starts_with('*'))
        })
        .collect::<Vec<_>>()
        .join("\n");
    let mut out = BTreeSet::new();
    let is_ident = |c: char| c.is_ascii_alphanumeric() || c == '_';
    let mut rest = code.as_str();
    while let Some(i) = rest.find("crate::") {
        let after = &rest[i + "crate::".len()..];
        if let Some(group) = after.strip_prefix('{') {
            // a `use crate::{…}` group: the first segment of every top-level item
            let (mut depth, mut end, mut items, mut item) = (0usize, group.len(), Vec::new(), String::new());
            for (k, c) in group.char_indices() {
                match c {
                    '{' => depth += 1,
                    '}' if depth == 0 => {
                        end = k;
                        break;
                    }
                    '}' => depth -= 1,
                    ',' if depth == 0 => {
                        items.push(std::mem::take(&mut item));
                        continue;
                    }
                    _ => {}
                }
                item.push(c);
            }
            items.push(item);
            for it in items {
                let it = it.trim();
                let name: String = it.chars().take_while(|&c| is_ident(c)).collect();
                if it[name.len()..].trim_start().starts_with("::") {
                    out.insert(name);
                }
            }
            rest = &group[end..];
        } else {
            let name: String = after.chars().take_while(|&c| is_ident(c)).collect();
            let tail = &after[name.len()..];
            // `crate::G` (a root item) is ground; `crate::waves::…` or `crate::waves;` names a module
            if name.chars().next().is_some_and(|c| c.is_ascii_lowercase())
                && (tail.starts_with("::") || tail.starts_with(';') || tail.starts_with(" as"))
            {
                out.insert(name.clone());
            }
            rest = tail;
        }
    }
    out
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<_> = fs::read_dir(dir).expect("read src dir").map(|e| e.expect("dir entry").path()).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|e| e == "rs") {
            out.push(p);
        }
    }
}

/// Module graph of `src/`: module -> (used module -> files that use it).
fn graph() -> BTreeMap<String, BTreeMap<String, BTreeSet<String>>> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    let mut g: BTreeMap<String, BTreeMap<String, BTreeSet<String>>> = BTreeMap::new();
    for f in files {
        let rel = f.strip_prefix(&src).expect("under src").to_string_lossy().replace('\\', "/");
        let top = rel.split('/').next().unwrap_or("").trim_end_matches(".rs").to_owned();
        if top == "lib" {
            continue;
        }
        let text = fs::read_to_string(&f).expect("read source");
        let entry = g.entry(top.clone()).or_default();
        for m in used_modules(&text) {
            if m != top {
                entry.entry(m).or_default().insert(rel.clone());
            }
        }
    }
    g
}

/// A cycle of the graph, if any (depth-first search).
fn find_cycle(g: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    fn visit(
        n: &str,
        g: &BTreeMap<String, BTreeSet<String>>,
        state: &mut BTreeMap<String, u8>,
        stack: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        state.insert(n.to_owned(), 1);
        stack.push(n.to_owned());
        for m in g.get(n).into_iter().flatten() {
            match state.get(m.as_str()).copied().unwrap_or(0) {
                1 => {
                    let i = stack.iter().position(|s| s == m).unwrap_or(0);
                    let mut c = stack[i..].to_vec();
                    c.push(m.clone());
                    return Some(c);
                }
                0 => {
                    if let Some(c) = visit(m, g, state, stack) {
                        return Some(c);
                    }
                }
                _ => {}
            }
        }
        stack.pop();
        state.insert(n.to_owned(), 2);
        None
    }
    let mut state = BTreeMap::new();
    for n in g.keys() {
        if state.get(n.as_str()).copied().unwrap_or(0) == 0 {
            let mut stack = Vec::new();
            if let Some(c) = visit(n, g, &mut state, &mut stack) {
                return Some(c);
            }
        }
    }
    None
}

#[test]
fn every_module_has_a_layer_and_imports_only_its_own_or_lower_layers() {
    let g = graph();
    let mut errors = Vec::new();
    for (from, uses) in &g {
        let Some(lf) = layer(from) else {
            errors.push(format!("module `{from}` has no layer: add it to LAYERS in tests/layering.rs"));
            continue;
        };
        for (to, files) in uses {
            match layer(to) {
                None => errors.push(format!("module `{to}` (used by {from}) has no layer")),
                Some(lt) if lt > lf => errors.push(format!(
                    "`{from}` (layer {lf}) uses the higher `{to}` (layer {lt}) in {}",
                    files.iter().cloned().collect::<Vec<_>>().join(", ")
                )),
                Some(_) => {}
            }
        }
    }
    assert!(errors.is_empty(), "layering violations:\n{}", errors.join("\n"));
}

#[test]
fn the_module_graph_has_no_cycle() {
    let g: BTreeMap<String, BTreeSet<String>> =
        graph().into_iter().map(|(k, v)| (k, v.into_keys().collect())).collect();
    assert_eq!(find_cycle(&g), None);
}

#[test]
fn the_reader_sees_groups_inline_paths_and_skips_comments_and_unit_tests() {
    let src = "use crate::error::{Result, check};\nuse crate::{alloc::Qp, math::ssa, G};\n\
               // use crate::studies::x;\nfn f() { crate::waves::encounter::f(); let g = crate::G; }\n\
               pub use crate::vessel;\n#[cfg(test)]\nmod tests { use crate::capability::X; }\n";
    let got: Vec<String> = used_modules(src).into_iter().collect();
    assert_eq!(got, ["alloc", "error", "math", "vessel", "waves"]);
}

#[test]
fn the_cycle_search_finds_a_planted_cycle() {
    let mut g: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    let edge = |g: &mut BTreeMap<String, BTreeSet<String>>, a: &str, b: &str| {
        g.entry(a.to_owned()).or_default().insert(b.to_owned());
    };
    edge(&mut g, "a", "b");
    edge(&mut g, "b", "c");
    assert_eq!(find_cycle(&g), None);
    edge(&mut g, "c", "a");
    assert_eq!(find_cycle(&g), Some(vec!["a".into(), "b".into(), "c".into(), "a".into()]));
}

//! The documentation stays true where that is cheap to check: every command
//! and long option of `shorefix --help` is in docs/cli.md, every key the
//! camera-file parser accepts is in its table of docs/camera-file.md, every
//! status of the C header is in docs/c-abi.md, and every relative link (and
//! `#anchor`) of README.md and docs/*.md points to a file (and heading) that
//! exists.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use assert_cmd::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn read(rel: &str) -> String {
    let path = root().join(rel);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// `shorefix ARGS --help`, stdout.
fn help(args: &[&str]) -> String {
    let out = Command::cargo_bin("shorefix")
        .expect("binary")
        .args(args)
        .arg("--help")
        .output()
        .expect("runs");
    assert!(out.status.success(), "{args:?} --help failed");
    String::from_utf8(out.stdout).expect("UTF-8 help")
}

/// The command names listed under "Commands:" of a help text.
fn commands(help: &str) -> Vec<String> {
    help.lines()
        .skip_while(|l| !l.starts_with("Commands:"))
        .skip(1)
        .take_while(|l| !l.trim().is_empty())
        .filter_map(|l| l.split_whitespace().next())
        .map(str::to_owned)
        .collect()
}

/// Every `--long-option` a help text mentions.
fn long_options(help: &str) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    let bytes = help.as_bytes();
    let mut i = 0;
    while let Some(at) = help[i..].find("--") {
        let start = i + at;
        let mut end = start + 2;
        while end < bytes.len() && (bytes[end].is_ascii_lowercase() || bytes[end] == b'-') {
            end += 1;
        }
        if end > start + 2 {
            out.insert(help[start..end].trim_end_matches('-').to_owned());
        }
        i = end.max(start + 2);
    }
    out
}

#[test]
fn every_command_and_long_option_is_in_cli_md() {
    let doc = read("docs/cli.md");
    let top = help(&[]);
    let names = commands(&top);
    for expected in ["locate", "project", "lut", "calibrate", "preview", "ais"] {
        assert!(
            names.iter().any(|n| n == expected),
            "`shorefix --help` lists no {expected}: {names:?}"
        );
    }
    let mut missing = Vec::new();
    for name in &names {
        if !doc.contains(&format!("shorefix {name}")) {
            missing.push(format!("command `shorefix {name}`"));
        }
    }
    let mut texts = vec![("shorefix".to_owned(), top.clone())];
    for name in names.iter().filter(|n| *n != "help") {
        texts.push((format!("shorefix {name}"), help(&[name])));
    }
    for (what, text) in &texts {
        let options = long_options(text);
        assert!(options.contains("--help"), "{what}: {options:?}");
        for option in options {
            if !doc.contains(&format!("`{option}")) && !doc.contains(&format!(" {option}")) {
                missing.push(format!("{what}: option {option}"));
            }
        }
    }
    assert!(missing.is_empty(), "not in docs/cli.md: {missing:?}");
}

/// A camera file that loads, with `extra` lines added at the top of table
/// `table` (`""`: before every table).
fn camera_file(table: &str, extra: &str) -> String {
    let mut text = String::from(
        "[camera]\nwidth = 192\nheight = 108\nfx = 220.0\nfy = 220.0\ncx = 95.5\ncy = 53.5\n\n\
         [pose]\ncamera = { lat = 54.533, lon = 18.563, h = 73.0 }\n\
         target = { lat = 54.542, lon = 18.59, h = 31.4 }\n",
    );
    match table {
        "" => text = format!("{extra}\n{text}"),
        "camera" | "pose" => {
            text = text.replace(&format!("[{table}]\n"), &format!("[{table}]\n{extra}\n"))
        }
        other => text.push_str(&format!("\n[{other}]\n{extra}\n")),
    }
    text
}

/// The names after "expected one of" (or "expected `a` or `b`") in the
/// parser's error for `text`, which must name `field`.
fn expected_names(text: &str, field: &str) -> Vec<String> {
    let e = shorefix_config::parse(text)
        .expect_err("an unknown key or word")
        .0;
    assert!(e.starts_with(field), "{e} does not name {field}");
    let list = e
        .split_once("expected ")
        .unwrap_or_else(|| panic!("{e}: no list of names"))
        .1;
    list.split('`')
        .skip(1)
        .step_by(2)
        .map(str::to_owned)
        .collect()
}

/// The part of docs/camera-file.md under the `## ` heading that contains
/// `heading`, up to the next `## ` heading.
fn section<'a>(doc: &'a str, heading: &str) -> &'a str {
    let start = doc
        .match_indices("\n## ")
        .map(|(i, _)| i + 1)
        .find(|&i| doc[i..].lines().next().is_some_and(|l| l.contains(heading)))
        .unwrap_or_else(|| panic!("docs/camera-file.md has no section {heading}"));
    let rest = &doc[start + 3..];
    let end = rest.find("\n## ").map_or(rest.len(), |e| e + 1);
    &rest[..end]
}

#[test]
fn every_camera_file_key_is_in_camera_file_md() {
    let doc = read("docs/camera-file.md");
    let mut missing = Vec::new();
    // The tables: each in its own section.
    let tables = expected_names(&camera_file("", "no_such_key = 1"), "no_such_key");
    for expected in [
        "camera",
        "pose",
        "surface",
        "ellipsoid",
        "datum",
        "uncertainty",
    ] {
        assert!(tables.iter().any(|t| t == expected), "{tables:?}");
    }
    for table in &tables {
        let probe = camera_file(table, "no_such_key = 1");
        let e = shorefix_config::parse(&probe).expect_err("not a table").0;
        if !e.starts_with(&format!("{table}.no_such_key")) {
            // A top-level key, not a table (`crs`): a row of the section
            // whose heading names it.
            if !section(&doc, &format!("`{table}`")).contains(&format!("| `{table}` |")) {
                missing.push(table.clone());
            }
            continue;
        }
        let heading = format!("`[{table}]`");
        let sec = section(&doc, &heading);
        let keys = expected_names(
            &camera_file(table, "no_such_key = 1"),
            &format!("{table}.no_such_key"),
        );
        assert!(!keys.is_empty(), "[{table}]: no keys listed");
        for key in keys {
            if !sec.contains(&format!("| `{key}` |")) {
                missing.push(format!("{table}.{key}"));
            }
        }
    }
    // The keys of the point tables pose.camera and pose.target.
    let pose = section(&doc, "`[pose]`");
    for point in ["camera", "target"] {
        let text = camera_file("pose", "").replace(
            &format!("{point} = {{ lat"),
            &format!("{point} = {{ no_such_key = 1, lat"),
        );
        for key in expected_names(&text, &format!("pose.{point}.no_such_key")) {
            if !pose.contains(&format!("| `{key}` |")) {
                missing.push(format!("pose.{point}.{key}"));
            }
        }
    }
    // The words surface.model and surface.normal accept.
    let surface = section(&doc, "`[surface]`");
    for key in ["model", "normal"] {
        for word in expected_names(
            &camera_file("surface", &format!("{key} = \"no_such_word\"")),
            &format!("surface.{key}"),
        ) {
            if !surface.contains(&format!("`\"{word}\"`")) {
                missing.push(format!("surface.{key} = \"{word}\""));
            }
        }
    }
    assert!(
        missing.is_empty(),
        "not in docs/camera-file.md: {missing:?}"
    );
}

#[test]
fn every_status_of_the_c_header_is_in_c_abi_md() {
    let header = read("include/shorefix.h");
    let doc = read("docs/c-abi.md");
    // The enum's definitions: `  SF_STATUS_OK = 4000,`.
    let statuses: BTreeSet<&str> = header
        .lines()
        .filter_map(|l| l.trim().split_once(" = "))
        .map(|(name, _)| name)
        .filter(|name| name.starts_with("SF_STATUS_"))
        .collect();
    assert!(statuses.len() > 50, "{statuses:?}");
    let missing: Vec<_> = statuses
        .iter()
        .filter(|s| !doc.contains(&format!("`{s}`")))
        .collect();
    assert!(missing.is_empty(), "not in docs/c-abi.md: {missing:?}");
}

/// GitHub's anchor of a heading: lower case, punctuation other than `-`
/// and `_` dropped, spaces as `-`.
fn anchor(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter_map(|c| match c {
            ' ' => Some('-'),
            c if c.is_alphanumeric() || c == '-' || c == '_' => Some(c),
            _ => None,
        })
        .collect()
}

/// The anchors of a Markdown file's headings (outside code blocks).
fn anchors(text: &str) -> BTreeSet<String> {
    let mut fenced = false;
    let mut out = BTreeSet::new();
    for line in text.lines() {
        if line.starts_with("```") {
            fenced = !fenced;
        } else if !fenced && line.starts_with('#') {
            out.insert(anchor(line.trim_start_matches('#')));
        }
    }
    out
}

/// The targets of the inline links `[text](target)` of a Markdown text,
/// outside code blocks and code spans.
fn links(text: &str) -> Vec<String> {
    let mut fenced = false;
    let mut out = Vec::new();
    for line in text.lines() {
        if line.starts_with("```") {
            fenced = !fenced;
            continue;
        }
        if fenced || line.starts_with("    ") {
            continue;
        }
        // Drop code spans, so that `a[i](x)` in code is no link.
        let plain: String = line.split('`').step_by(2).collect::<Vec<_>>().join(" ");
        let mut rest = plain.as_str();
        while let Some(at) = rest.find("](") {
            let after = &rest[at + 2..];
            let Some(end) = after.find(')') else { break };
            out.push(after[..end].to_owned());
            rest = &after[end..];
        }
    }
    out
}

#[test]
fn every_relative_link_in_the_docs_points_to_a_file_that_exists() {
    let root = root();
    let mut files = vec![root.join("README.md")];
    let mut docs: Vec<PathBuf> = std::fs::read_dir(root.join("docs"))
        .expect("docs/")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "md"))
        .collect();
    docs.sort();
    files.extend(docs);
    let mut broken = Vec::new();
    let mut checked = 0;
    for file in &files {
        let text = std::fs::read_to_string(file).expect("readable");
        for target in links(&text) {
            if target.contains("://") || target.starts_with("mailto:") {
                continue;
            }
            let (path, fragment) = match target.split_once('#') {
                Some((p, f)) => (p, Some(f)),
                None => (target.as_str(), None),
            };
            let dest = if path.is_empty() {
                file.clone()
            } else {
                file.parent().expect("folder").join(path)
            };
            checked += 1;
            if !dest.exists() {
                broken.push(format!("{}: {target} (no such file)", file.display()));
                continue;
            }
            if let Some(fragment) = fragment {
                let is_md = dest.extension().is_some_and(|x| x == "md");
                let text = std::fs::read_to_string(&dest).unwrap_or_default();
                if is_md && !anchors(&text).contains(fragment) {
                    broken.push(format!("{}: {target} (no such heading)", file.display()));
                }
            }
        }
    }
    assert!(checked > 20, "only {checked} links found");
    assert!(broken.is_empty(), "broken links: {broken:#?}");
}

#[test]
fn the_link_and_anchor_readers_find_what_they_should() {
    assert_eq!(
        links("see [a](b.md) and [c](d.md#e), `x[i](j)` not\n```\n[f](g)\n```"),
        ["b.md", "d.md#e"]
    );
    assert_eq!(
        anchor(" \"Above the horizon\" and the other statuses"),
        "above-the-horizon-and-the-other-statuses"
    );
    assert_eq!(anchor(" `[datum]`"), "datum");
    assert_eq!(
        long_options("  -o, --output <MAP.exr>  x (--water-levels L)"),
        ["--output", "--water-levels"].map(String::from).into()
    );
}

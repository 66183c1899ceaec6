//! OpenCV's YAML: read with `yaml-rust2`, written by hand.
//!
//! OpenCV 4 (and 3) begins its files with `%YAML:1.0`, which is no YAML
//! directive (YAML's is `%YAML 1.x`, with a space): `yaml-rust2` and
//! `serde_yaml` both refuse the file at its first line ("found unexpected
//! non-alphabetical character ... while scanning a directive"). The rest of
//! what OpenCV writes is plain YAML (OpenCV 5 writes `%YAML 1.2`), so the
//! `%YAML:1.x` line is blanked (line numbers kept) and the text handed to
//! `yaml-rust2`. A matrix is a mapping with `rows`, `cols`, `dt` and `data`
//! (its `!!opencv-matrix` tag is not needed to tell it); numbers are taken
//! as text and parsed here, correctly rounded.

use std::fmt::Write as _;

use yaml_rust2::{Yaml, YamlLoader};

use super::convert::Mat;
use super::{Node, Nodes};
use crate::{number, Error};

/// A scalar's text; `None` for a sequence or a mapping.
fn scalar(y: &Yaml) -> Option<String> {
    match y {
        Yaml::Real(s) | Yaml::String(s) => Some(s.clone()),
        Yaml::Integer(i) => Some(i.to_string()),
        Yaml::Boolean(b) => Some(b.to_string()),
        Yaml::Null => Some(String::new()),
        _ => None,
    }
}

fn node(value: &Yaml) -> Node {
    match value {
        Yaml::Hash(h) => {
            let get = |k: &str| h.get(&Yaml::String(k.into()));
            if ["rows", "cols", "dt", "data"]
                .iter()
                .all(|k| get(k).is_none())
            {
                return Node::Other;
            }
            let data = get("data").map(|d| match d {
                Yaml::Array(a) => a
                    .iter()
                    .map(|e| scalar(e).unwrap_or_else(|| "(a nested list)".into()))
                    .collect(),
                // One element written without brackets.
                other => vec![scalar(other).unwrap_or_else(|| "(a mapping)".into())],
            });
            Node::Matrix {
                rows: get("rows").and_then(scalar),
                cols: get("cols").and_then(scalar),
                dt: get("dt").and_then(scalar),
                data,
            }
        }
        Yaml::Array(_) => Node::Other,
        other => scalar(other).map_or(Node::Other, Node::Scalar),
    }
}

/// The top-level keys of an OpenCV YAML file.
pub(crate) fn parse(text: &str) -> Result<Nodes, Error> {
    let text = text.trim_start_matches('\u{feff}');
    let (first, rest) = text.split_once('\n').unwrap_or((text, ""));
    let blanked;
    let text = if first.trim_end().starts_with("%YAML:") {
        blanked = format!("\n{rest}");
        blanked.as_str()
    } else {
        text
    };
    let docs = YamlLoader::load_from_str(text).map_err(|e| {
        Error(format!(
            "not OpenCV YAML: {} (line {})",
            e.info(),
            e.marker().line()
        ))
    })?;
    let Some(Yaml::Hash(top)) = docs.first() else {
        return Err(Error(
            "not OpenCV YAML: no top-level mapping of keys".into(),
        ));
    };
    Ok(top
        .iter()
        .filter_map(|(k, v)| Some((scalar(k)?, node(v))))
        .collect())
}

/// The YAML text: `%YAML:1.0`, the image size, then each matrix as an
/// `!!opencv-matrix` of doubles.
pub(crate) fn write(width: u32, height: u32, matrices: &[(&str, Mat)]) -> String {
    let mut s = String::from("%YAML:1.0\n---\n");
    let _ = writeln!(s, "image_width: {width}\nimage_height: {height}");
    for (name, m) in matrices {
        let data: Vec<String> = m.data.iter().map(|&x| number::format(x)).collect();
        let _ = writeln!(
            s,
            "{name}: !!opencv-matrix\n   rows: {}\n   cols: {}\n   dt: d\n   data: [ {} ]",
            m.rows,
            m.cols,
            data.join(", ")
        );
    }
    s
}

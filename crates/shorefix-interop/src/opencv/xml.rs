//! OpenCV's XML, read with `roxmltree` and written by hand.
//!
//! The root element is `<opencv_storage>`; each child is a key. A matrix is
//! an element with `type_id="opencv-matrix"` (or with `rows`, `cols`, `dt`,
//! `data` children) whose `<data>` holds the elements separated by white
//! space; a scalar is an element's text, a string in double quotes.

use std::fmt::Write as _;

use super::convert::Mat;
use super::{Node, Nodes};
use crate::{number, Error};

fn text_of(e: roxmltree::Node<'_, '_>) -> String {
    e.children()
        .filter(roxmltree::Node::is_text)
        .filter_map(|t| t.text())
        .collect()
}

fn node(e: roxmltree::Node<'_, '_>) -> Node {
    let child = |name: &str| e.children().find(|c| c.has_tag_name(name));
    let has_parts = ["rows", "cols", "dt", "data"]
        .iter()
        .any(|n| child(n).is_some());
    if e.attribute("type_id") == Some("opencv-matrix") || has_parts {
        let part = |name: &str| child(name).map(|c| text_of(c).trim().to_string());
        return Node::Matrix {
            rows: part("rows"),
            cols: part("cols"),
            dt: part("dt"),
            data: child("data").map(|d| text_of(d).split_whitespace().map(String::from).collect()),
        };
    }
    if e.children().any(|c| c.is_element()) {
        return Node::Other;
    }
    let t = text_of(e);
    let t = t.trim();
    let t = t
        .strip_prefix('"')
        .and_then(|t| t.strip_suffix('"'))
        .unwrap_or(t);
    Node::Scalar(t.to_string())
}

/// The top-level keys of an OpenCV XML file.
pub(crate) fn parse(text: &str) -> Result<Nodes, Error> {
    let doc = roxmltree::Document::parse(text.trim_start_matches('\u{feff}'))
        .map_err(|e| Error(format!("not OpenCV XML: {e}")))?;
    let root = doc.root_element();
    if !root.has_tag_name("opencv_storage") {
        return Err(Error(format!(
            "not OpenCV XML: the root element is <{}>, not <opencv_storage>",
            root.tag_name().name()
        )));
    }
    Ok(root
        .children()
        .filter(roxmltree::Node::is_element)
        .map(|e| (e.tag_name().name().to_string(), node(e)))
        .collect())
}

/// The XML text: the image size, then each matrix as an `opencv-matrix` of
/// doubles.
pub(crate) fn write(width: u32, height: u32, matrices: &[(&str, Mat)]) -> String {
    let mut s = String::from("<?xml version=\"1.0\"?>\n<opencv_storage>\n");
    let _ = writeln!(
        s,
        "<image_width>{width}</image_width>\n<image_height>{height}</image_height>"
    );
    for (name, m) in matrices {
        let data: Vec<String> = m.data.iter().map(|&x| number::format(x)).collect();
        let _ = writeln!(
            s,
            "<{name} type_id=\"opencv-matrix\">\n  <rows>{}</rows>\n  <cols>{}</cols>\n  <dt>d</dt>\n  <data>\n    {}</data></{name}>",
            m.rows,
            m.cols,
            data.join(" ")
        );
    }
    s.push_str("</opencv_storage>\n");
    s
}

//! FileStorage nodes ⇄ [`OpenCvCalibration`]: shapes, element types and
//! the refusals of `crate::opencv`'s module docs.

use shorefix_core::{Distortion, Lens};

use super::{Node, Nodes, OpenCvCalibration, OpenCvPose};
use crate::{number, shown, Error};

/// A matrix's numbers, row-major.
pub(crate) struct Mat {
    pub rows: usize,
    pub cols: usize,
    pub data: Vec<f64>,
}

/// Names of the 12- and 14-term models' terms past k6, from the ninth.
const UNMODELLED: [&str; 6] = ["s1", "s2", "s3", "s4", "τx", "τy"];

fn node<'a>(nodes: &'a Nodes, key: &str) -> Option<&'a Node> {
    nodes.iter().find(|(k, _)| k == key).map(|(_, n)| n)
}

/// The matrix `key`, `None` when the file has no such key.
fn matrix(nodes: &Nodes, key: &str) -> Result<Option<Mat>, Error> {
    let Some(n) = node(nodes, key) else {
        return Ok(None);
    };
    let Node::Matrix {
        rows,
        cols,
        dt,
        data,
    } = n
    else {
        return Err(Error::new(key, "is not an opencv-matrix"));
    };
    let part = |name: &str, v: &Option<String>| -> Result<usize, Error> {
        let t = v
            .as_deref()
            .ok_or_else(|| Error::new(key, format!("the matrix has no `{name}`")))?;
        t.trim()
            .parse::<usize>()
            .map_err(|_| Error::new(key, format!("{name}: `{}` is not a whole number", shown(t))))
    };
    let (r, c) = (part("rows", rows)?, part("cols", cols)?);
    let dt = dt
        .as_deref()
        .ok_or_else(|| Error::new(key, "the matrix has no `dt`"))?
        .trim();
    // OpenCV reads every element as a double and stores it as the matrix's
    // type: f is a double rounded to f32, the integer types hold integers.
    let single = match dt {
        "d" | "i" | "u" | "c" | "s" | "w" => false,
        "f" => true,
        _ => {
            return Err(Error::new(
                key,
                format!(
                    "dt `{}`: expected one channel of d, f, i, u, c, s or w",
                    shown(dt)
                ),
            ))
        }
    };
    let data = data
        .as_ref()
        .ok_or_else(|| Error::new(key, "the matrix has no `data`"))?;
    if r.checked_mul(c) != Some(data.len()) {
        return Err(Error::new(
            key,
            format!(
                "rows x cols = {r} x {c} but data has {} number{}",
                data.len(),
                if data.len() == 1 { "" } else { "s" }
            ),
        ));
    }
    let mut values = Vec::with_capacity(data.len());
    for (i, t) in data.iter().enumerate() {
        let x = number::parse(t)
            .ok_or_else(|| Error::new(key, format!("data[{i}]: `{}` is not a number", shown(t))))?;
        values.push(if single { f64::from(x as f32) } else { x });
    }
    Ok(Some(Mat {
        rows: r,
        cols: c,
        data: values,
    }))
}

/// `image_width` or `image_height`: a whole number of pixels (0 and values
/// above 65 536 are left to the lens check).
fn side(nodes: &Nodes, key: &str) -> Result<u32, Error> {
    let t = match node(nodes, key) {
        None => return Err(Error(format!("missing {key}"))),
        Some(Node::Scalar(t)) => t,
        Some(_) => return Err(Error::new(key, "must be a number of pixels, not a matrix")),
    };
    let x = number::parse(t)
        .filter(|x| *x >= 0.0 && x.fract() == 0.0)
        .ok_or_else(|| {
            Error::new(
                key,
                format!("`{}` is not a whole number of pixels", shown(t)),
            )
        })?;
    // Past u32 the lens check's "at most 65536" says what is wrong.
    Ok(if x > f64::from(u32::MAX) {
        u32::MAX
    } else {
        x as u32
    })
}

/// A 3-vector (3 × 1 or 1 × 3) of finite numbers.
fn vec3(nodes: &Nodes, key: &str) -> Result<Option<[f64; 3]>, Error> {
    let Some(m) = matrix(nodes, key)? else {
        return Ok(None);
    };
    if !((m.rows == 3 && m.cols == 1) || (m.rows == 1 && m.cols == 3)) {
        return Err(Error::new(
            key,
            format!("must be 3 x 1, got {} x {}", m.rows, m.cols),
        ));
    }
    if m.data.iter().any(|x| !x.is_finite()) {
        return Err(Error::new(key, "must be finite numbers"));
    }
    Ok(Some([m.data[0], m.data[1], m.data[2]]))
}

/// The camera-file key → this format's name, for the lens check's errors.
fn source(field: &str) -> &'static str {
    match field {
        "camera.width" => "image_width",
        "camera.height" => "image_height",
        "camera.fx" => "camera_matrix[0][0]",
        "camera.fy" => "camera_matrix[1][1]",
        "camera.cx" => "camera_matrix[0][2]",
        "camera.cy" => "camera_matrix[1][2]",
        "camera.skew" => "camera_matrix[0][1]",
        _ => "distortion_coefficients",
    }
}

/// The calibration in a file's nodes.
pub(crate) fn calibration(nodes: &Nodes) -> Result<OpenCvCalibration, Error> {
    let k = matrix(nodes, "camera_matrix")?
        .ok_or_else(|| Error("missing camera_matrix (the 3 x 3 matrix K)".into()))?;
    if (k.rows, k.cols) != (3, 3) {
        return Err(Error::new(
            "camera_matrix",
            format!("must be 3 x 3, got {} x {}", k.rows, k.cols),
        ));
    }
    for (i, j, want) in [(1, 0, 0.0), (2, 0, 0.0), (2, 1, 0.0), (2, 2, 1.0)] {
        let got = k.data[3 * i + j];
        if got != want {
            return Err(Error::new(
                &format!("camera_matrix[{i}][{j}]"),
                format!("must be {want}, got {got:?}"),
            ));
        }
    }
    let d = matrix(nodes, "distortion_coefficients")?.ok_or_else(|| {
        Error("missing distortion_coefficients (k1 k2 p1 p2 [k3 [k4 k5 k6 ...]])".into())
    })?;
    if d.rows != 1 && d.cols != 1 {
        return Err(Error::new(
            "distortion_coefficients",
            format!("must be 1 x N or N x 1, got {} x {}", d.rows, d.cols),
        ));
    }
    let n = d.data.len();
    if ![4, 5, 8, 12, 14].contains(&n) {
        return Err(Error::new(
            "distortion_coefficients",
            format!("{n} coefficients; OpenCV's models have 4, 5, 8, 12 or 14 (k1 k2 p1 p2 [k3 [k4 k5 k6 [s1 s2 s3 s4 [τx τy]]]])"),
        ));
    }
    let unmodelled: Vec<String> = d
        .data
        .iter()
        .skip(8)
        .zip(UNMODELLED)
        .filter(|(x, _)| **x != 0.0)
        .map(|(x, name)| format!("{name} = {x:?}"))
        .collect();
    if !unmodelled.is_empty() {
        return Err(Error::new(
            "distortion_coefficients",
            format!(
                "{} not modelled by shorefix (thin prism s1..s4 and tilt τx τy must be 0; shorefix has k1 k2 p1 p2 k3 k4 k5 k6)",
                unmodelled.join(", ")
            ),
        ));
    }
    let lens = Lens {
        width: side(nodes, "image_width")?,
        height: side(nodes, "image_height")?,
        fx: k.data[0],
        fy: k.data[4],
        cx: k.data[2],
        cy: k.data[5],
        skew: k.data[1],
        distortion: Distortion::from_slice(&d.data[..n.min(8)]).unwrap_or_default(),
    };
    crate::validate_lens(&lens, &source)?;
    let pose = match (vec3(nodes, "rvec")?, vec3(nodes, "tvec")?) {
        (Some(rvec), Some(tvec)) => Some(OpenCvPose { rvec, tvec }),
        (None, None) => None,
        (Some(_), None) => return Err(Error("rvec without tvec: a pose needs both".into())),
        (None, Some(_)) => return Err(Error("tvec without rvec: a pose needs both".into())),
    };
    Ok(OpenCvCalibration { lens, pose })
}

/// The matrices a written file holds, in order (the lens checked first).
pub(crate) fn matrices(c: &OpenCvCalibration) -> Result<Vec<(&'static str, Mat)>, Error> {
    let l = &c.lens;
    crate::validate_lens(l, &source)?;
    let k = l.distortion.0;
    // k4..k6 left out only when they read back as the same bits (+0).
    let n = if k[5..].iter().all(|x| x.to_bits() == 0) {
        5
    } else {
        8
    };
    let mut out = vec![
        (
            "camera_matrix",
            Mat {
                rows: 3,
                cols: 3,
                data: vec![l.fx, l.skew, l.cx, 0.0, l.fy, l.cy, 0.0, 0.0, 1.0],
            },
        ),
        (
            "distortion_coefficients",
            Mat {
                rows: 1,
                cols: n,
                data: k[..n].to_vec(),
            },
        ),
    ];
    if let Some(p) = c.pose {
        for (name, v) in [("rvec", p.rvec), ("tvec", p.tvec)] {
            if v.iter().any(|x| !x.is_finite()) {
                return Err(Error::new(name, "must be finite numbers"));
            }
            out.push((
                name,
                Mat {
                    rows: 3,
                    cols: 1,
                    data: v.to_vec(),
                },
            ));
        }
    }
    Ok(out)
}

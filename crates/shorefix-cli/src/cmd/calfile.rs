//! What `import` and `export` share: the formats, the CIRN angles between
//! radians and the camera file's degrees, and writing a text output.

use std::path::Path;

use shorefix_core::Lens;

use crate::CliError;

/// A calibration format of `shorefix import` and `shorefix export`.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// OpenCV `cv::FileStorage`, YAML or XML (`camera_matrix`,
    /// `distortion_coefficients`, `image_width`, `image_height`, `rvec`, `tvec`).
    Opencv,
    /// CIRN/Argus `intrinsics` (1 × 11) and `extrinsics` (1 × 6), a MATLAB
    /// `.mat` file or the text form.
    Cirn,
}

/// The degrees d written for a CIRN angle of `rad` radians: among the
/// doubles whose `d.to_radians()` (d × π/180, rounded) is nearest `rad`,
/// the one with the shortest decimal form (then the smallest). Exported
/// back, d gives `rad` bit for bit whenever some double of degrees does
/// (most do, see `docs/interop.md`); otherwise the nearest radians, an ulp
/// or so away, and from then on import and export repeat exactly:
/// `deg_of_rad(deg_of_rad(r).to_radians()) == deg_of_rad(r)` for every
/// finite r, since the choice depends only on the set of doubles mapping to
/// the nearest radians.
#[must_use]
pub fn deg_of_rad(rad: f64) -> f64 {
    let start = rad.to_degrees();
    if !start.is_finite() {
        return start;
    }
    // The candidates: 8 doubles either side of rad × 180/π, which is within
    // an ulp or two of the exact quotient; to_radians is monotonic, so all
    // the doubles mapping nearest rad are among them.
    let mut d = start;
    for _ in 0..8 {
        d = d.next_down();
    }
    let mut candidates = Vec::with_capacity(17);
    for _ in 0..17 {
        candidates.push(((d.to_radians() - rad).abs(), d));
        d = d.next_up();
    }
    let best = candidates.iter().map(|c| c.0).fold(f64::INFINITY, f64::min);
    candidates
        .iter()
        .filter(|c| c.0 == best)
        .map(|c| c.1)
        .min_by(|a, b| {
            let len = |d: &f64| format!("{d:?}").len();
            len(a).cmp(&len(b)).then(a.total_cmp(b))
        })
        .unwrap_or(start)
}

/// `name`: must be a finite number.
pub fn finite(name: &str, v: f64) -> Result<f64, CliError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(CliError(format!(
            "{name}: must be a finite number, got {v}"
        )))
    }
}

/// f64 as TOML: Rust's shortest round-trip digits, always with a decimal
/// point or an exponent so that TOML reads a float.
#[must_use]
pub fn num(x: f64) -> String {
    let s = format!("{x:?}");
    if s.contains(['.', 'e', 'E']) || !x.is_finite() {
        s
    } else {
        format!("{s}.0")
    }
}

/// A TOML basic string (quotes and backslashes escaped, control characters
/// as `\uXXXX`).
#[must_use]
pub fn quoted(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if c.is_control() => out.push_str(&format!("\\u{:04X}", u32::from(c))),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// The `[camera]` table of a lens, every field (numbers in their shortest
/// round-trip form; trailing zero distortion terms left out, as the camera
/// file zero-pads).
#[must_use]
pub fn camera_table(l: &Lens) -> String {
    let k = l.distortion.0;
    // −0 is kept: a coefficient is left out only when it is +0.
    let used = k
        .iter()
        .rposition(|&c| c.to_bits() != 0)
        .map_or(0, |i| i + 1);
    let list: Vec<String> = k.iter().take(used).map(|&c| num(c)).collect();
    format!(
        "[camera]\nwidth = {}\nheight = {}\nfx = {}\nfy = {}\ncx = {}\ncy = {}\nskew = {}\ndistortion = [{}]\n",
        l.width,
        l.height,
        num(l.fx),
        num(l.fy),
        num(l.cx),
        num(l.cy),
        num(l.skew),
        list.join(", ")
    )
}

/// Writes `text` to `output` atomically (`shorefix_io::write_file`), or to
/// stdout for `-`. `inputs` are the files read, which `-o` may not be.
pub fn write_output(output: &Path, text: &str, inputs: &[(&str, &Path)]) -> Result<(), CliError> {
    if output == Path::new("-") {
        return crate::output::emit(text);
    }
    super::check_output(output, inputs)?;
    shorefix_io::write_file(output, text.as_bytes()).map_err(|e| CliError(e.0))
}

#[cfg(test)]
mod tests {
    use super::deg_of_rad;

    /// Import, export and import again give the same degrees, for angles
    /// spread over CIRN's ranges; most radians come back bit for bit.
    #[test]
    fn degrees_repeat_exactly() {
        let mut exact = 0;
        let n = 50_000;
        for i in 0..n {
            let r = -7.0 + 14.0 * f64::from(i) / f64::from(n) + 1e-9 * f64::from(i % 7);
            let d = deg_of_rad(r);
            let back = d.to_radians();
            assert_eq!(deg_of_rad(back).to_bits(), d.to_bits(), "r = {r:e}");
            assert!(
                (back - r).abs() <= 2.0 * f64::EPSILON * r.abs().max(1e-300),
                "r = {r:e}"
            );
            if back.to_bits() == r.to_bits() {
                exact += 1;
            }
        }
        // About 91 % (a double of degrees spans 0.56 or 1.12 doubles of
        // radians, so where it spans more some radians are skipped).
        assert!(exact > n * 85 / 100, "only {exact} of {n} exact");
    }

    /// Degrees that are whole or simple come back as themselves.
    #[test]
    fn simple_degrees_are_kept() {
        for d in [0.0, 1.0, 45.0, 58.0, 84.0, 90.0, -0.5, 180.0, 270.0, 359.0] {
            assert_eq!(deg_of_rad(f64::to_radians(d)), d, "{d}");
        }
    }
}

//! Intrinsics and OpenCV's lens distortion.
//!
//! Coordinates: pixel (u, v), u right, v down, the centre of the top-left pixel
//! at (0, 0). Normalised camera coordinates (x, y) = (X/Z, Y/Z) in the OpenCV
//! camera frame (x right, y down, z forward); "distorted" (x_d, y_d) are what
//! the lens makes of them.
//!
//! ## The branch a lens is inverted on
//!
//! OpenCV's radial factor maps the undistorted radius r = |(x, y)| to the
//! distorted one, r_d(r) = r q(r²) with q(s) = N(s)/D(s),
//! N = 1 + k1 s + k2 s² + k3 s³, D = 1 + k4 s + k5 s² + k6 s³. A calibrated
//! polynomial is only fitted out to the image corners, and beyond them it may
//! turn: r_d rises from the optical axis to a first turning point r_f (a
//! *fold*, dr_d/dr = 0) and falls (or turns again) past it, so one distorted
//! radius has two or more undistorted ones, and the outer ones are not what
//! the lens does. The inverse is taken on the branch that holds the image
//! centre, the disc r < r_f ([`Branch`]), with r_f² the smallest positive
//! root of
//!
//! dr_d/dr · D² = H(s) = N D + 2 s (N′ D − N D′),  s = r²
//!
//! (for the five-coefficient lens H = 1 + 3 k1 s + 5 k2 s² + 7 k3 s³), or of
//! the rational denominator D when that comes first. On the disc r_d rises
//! from 0 to r_d(r_f), so a pixel whose distorted radius is r_d(r_f) or more
//! has no undistorted point on the branch: [`Lens::undistort`] says `None`
//! (`no_convergence`), and [`crate::Camera::project`] reports a point whose
//! undistorted radius is r_f or more as outside the image (its pixel is also
//! the pixel of another point, on the branch). The tangential terms p1, p2
//! are not part of the bound: the branch is the radial part's disc, and the
//! inverse also needs a positive Jacobian determinant at every iterate and
//! at its answer (a real lens's p1, p2 move a point by a fraction of a
//! pixel; a pixel next to the fold's image may then find no answer).

use crate::error::{ConfigError, ConfigErrorKind};
use crate::math::{abs, sqrt};
use crate::pipeline::{undistort_residual, undistort_step, undistorted_jacobian};

/// Largest `camera.width` and `camera.height`, pixels: an image wider than
/// any sensor made (and a lookup map of 65 536 × 65 536 pixels is already
/// 4.3 billion of them).
pub const MAX_IMAGE_SIDE_PX: u32 = 65_536;

/// The part of the undistorted plane a lens is inverted on (see the module
/// docs, "The branch a lens is inverted on"): the disc x² + y² < `r2_max`
/// around the optical axis, up to the radial mapping's first fold or the
/// rational model's pole, whichever comes first.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Branch {
    /// r_f², the disc's squared radius in normalised coordinates;
    /// `f64::INFINITY` when the radial mapping never turns.
    pub r2_max: f64,
    /// r_d(r_f)², the squared distorted radius the branch reaches: without
    /// tangential terms every pixel with x_d² + y_d² ≥ `rd2_max` has no
    /// undistorted point on the branch. `f64::INFINITY` when unbounded (no
    /// fold, or the pole first: r_d grows without bound towards it).
    pub rd2_max: f64,
}

impl Branch {
    /// The whole plane (no fold, no pole).
    pub const WHOLE: Branch = Branch {
        r2_max: f64::INFINITY,
        rd2_max: f64::INFINITY,
    };

    /// True when undistorted (x, y) is on the branch (false for NaN).
    #[inline(always)]
    #[must_use]
    pub fn contains(&self, x: f64, y: f64) -> bool {
        x * x + y * y < self.r2_max
    }
}

/// Roots of a polynomial beyond this s = r² are not looked for: a direction
/// 1e15 times as far from the axis as it is along it is 90° off the axis to
/// 1e-15 rad.
const ROOT_SEARCH_MAX: f64 = 1e30;
/// Most bisection steps of one root (of [`first_positive_root`], or of the
/// radial solve [`Lens::radial_start`]): each stops when the midpoint is an
/// endpoint, after about 60 steps for a root near 1 and at most about 1100
/// (a bracket of [`ROOT_SEARCH_MAX`] down to the smallest f64 spacing).
const BISECT_MAX: usize = 1200;
/// Coefficients of H·D (degree at most 9; see [`Distortion::branch`]).
const POLY_LEN: usize = 10;

/// Σ c_i s^i by Horner's rule.
#[inline(never)]
fn horner(c: &[f64; POLY_LEN], s: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &a| acc * s + a)
}

/// The bisection of a change of the predicate `f` on [lo, hi] (`above` is
/// `f(lo)`), until the midpoint is an endpoint: the last point on `lo`'s
/// side and the first on the other. (One copy for every caller: the core's
/// flash on a Cortex-M is budgeted.)
#[inline(never)]
fn bisect(mut lo: f64, mut hi: f64, above: bool, f: &dyn Fn(f64) -> bool) -> (f64, f64) {
    for _ in 0..BISECT_MAX {
        let mid = 0.5 * (lo + hi);
        if !(mid > lo && mid < hi) {
            break;
        }
        if f(mid) == above {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    (lo, hi)
}

/// The smallest s > 0 where the polynomial Σ c_i s^i (with c_0 > 0) is no
/// longer positive, or `f64::INFINITY` when it stays positive on
/// (0, [`ROOT_SEARCH_MAX`]].
///
/// Exact root isolation, no scan that could step over a pair of close roots:
/// between consecutive roots of its derivative a polynomial is monotone, so
/// it has at most one root there, found by bisection; the derivative's roots
/// come the same way from the next derivative's, down from the linear one.
fn first_positive_root(c: &[f64; POLY_LEN]) -> f64 {
    let Some(n) = c.iter().rposition(|&a| a != 0.0) else {
        return f64::INFINITY;
    };
    // Every root the search looks for lies below it (bisection from it to
    // a root near 1 takes about 160 steps).
    let bound = ROOT_SEARCH_MAX;
    // The sorted roots in (0, bound] of the derivative one order up.
    let mut breaks = [f64::INFINITY; POLY_LEN];
    for m in (0..n).rev() {
        // The m-th derivative.
        let mut d = *c;
        for _ in 0..m {
            // d_i ← (i + 1) d_{i+1}, from the top (the coefficient above
            // the highest is 0).
            let mut above = 0.0;
            for (i, di) in d.iter_mut().enumerate().rev() {
                let here = *di;
                *di = (i + 1) as f64 * above;
                above = here;
            }
        }
        let positive = |s: f64| horner(&d, s) > 0.0;
        let mut roots = [f64::INFINITY; POLY_LEN];
        let mut found = roots.iter_mut();
        let mut a = 0.0;
        for &b in breaks
            .iter()
            .take_while(|b| b.is_finite())
            .chain([bound].iter())
        {
            let pa = positive(a);
            if b > a && pa != positive(b) {
                if let Some(r) = found.next() {
                    // The first s on the other side of the sign change.
                    *r = bisect(a, b, pa, &positive).1;
                }
            }
            a = b;
        }
        breaks = roots;
    }
    breaks.first().copied().unwrap_or(f64::INFINITY)
}

/// OpenCV's distortion coefficients in OpenCV's order:
/// `[k1, k2, p1, p2, k3, k4, k5, k6]` (radial k1–k3, tangential p1 p2,
/// rational denominator k4–k6). Shorter lists from `cv2.calibrateCamera` are
/// zero-padded.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Distortion(pub [f64; 8]);

/// A 2 × 2 matrix, row-major: `[[∂a/∂x, ∂a/∂y], [∂b/∂x, ∂b/∂y]]`.
pub type Jacobian2 = [[f64; 2]; 2];

impl Distortion {
    /// No distortion.
    pub const NONE: Distortion = Distortion([0.0; 8]);

    /// From 0–8 coefficients in OpenCV order, zero-padded; `None` for more than 8.
    #[must_use]
    pub fn from_slice(k: &[f64]) -> Option<Self> {
        let mut out = [0.0; 8];
        out.get_mut(..k.len())?.copy_from_slice(k);
        Some(Self(out))
    }

    /// True when every coefficient is zero (the identity lens).
    #[must_use]
    pub fn is_none(&self) -> bool {
        self.0.iter().all(|&k| k == 0.0)
    }

    /// True when the tangential coefficients p1, p2 are zero: the lens maps
    /// each radius to a radius.
    #[must_use]
    pub fn is_radial(&self) -> bool {
        self.0[2] == 0.0 && self.0[3] == 0.0
    }

    /// The branch the lens is inverted on (module docs, "The branch a lens
    /// is inverted on"): r_f² the smallest positive root of
    /// H(s) = N D + 2 s (N′ D − N D′) (dr_d/dr = H/D², s = r²) or of D —
    /// the first positive root of H·D, found by exact root isolation — and
    /// r_d(r_f)² there (unbounded when the pole comes first). Computed once
    /// per camera ([`crate::Camera::new`]); a few thousand polynomial
    /// evaluations.
    #[must_use]
    pub fn branch(&self) -> Branch {
        let [k1, k2, _, _, k3, k4, k5, k6] = self.0;
        let n = [1.0, k1, k2, k3];
        let d = [1.0, k4, k5, k6];
        // H's coefficient of s^(i+j) from n_i d_j: 1 from N D, 2i from
        // 2 s N′ D, −2j from −2 s N D′.
        let mut h = [0.0; POLY_LEN];
        for (i, &ni) in n.iter().enumerate() {
            for (j, &dj) in d.iter().enumerate() {
                if let Some(hm) = h.get_mut(i + j) {
                    *hm += (1.0 + 2.0 * i as f64 - 2.0 * j as f64) * ni * dj;
                }
            }
        }
        let mut hd = [0.0; POLY_LEN];
        for (i, &hi) in h.iter().enumerate() {
            for (j, &dj) in d.iter().enumerate() {
                if let Some(m) = hd.get_mut(i + j) {
                    *m += hi * dj;
                }
            }
        }
        let s = first_positive_root(&hd);
        if !s.is_finite() {
            return Branch::WHOLE;
        }
        // D reached 0 first (H still positive): r_d grows without bound.
        let rd = self.radial(sqrt(s));
        let rd2_max = if horner(&h, s) > 0.0 {
            f64::INFINITY
        } else {
            rd * rd
        };
        Branch { r2_max: s, rd2_max }
    }

    /// The radial part r_d(r) = r N(r²)/D(r²) (see [`Distortion::branch`]).
    #[inline(never)]
    #[must_use]
    pub fn radial(&self, r: f64) -> f64 {
        let [k1, k2, _, _, k3, k4, k5, k6] = self.0;
        let s = r * r;
        r * (1.0 + s * (k1 + s * (k2 + s * k3))) / (1.0 + s * (k4 + s * (k5 + s * k6)))
    }

    /// Forward distortion (OpenCV `projectPoints`):
    /// r² = x² + y², q = (1 + k1 r² + k2 r⁴ + k3 r⁶)/(1 + k4 r² + k5 r⁴ + k6 r⁶),
    /// x_d = x q + 2 p1 x y + p2 (r² + 2x²), y_d = y q + p1 (r² + 2y²) + 2 p2 x y.
    /// Also returns ∂(x_d, y_d)/∂(x, y), and the rational denominator (≤ 0 is
    /// past the model's pole).
    #[inline(always)]
    #[must_use]
    pub fn apply(&self, x: f64, y: f64) -> ((f64, f64), Jacobian2, f64) {
        crate::pipeline::distort(self, x, y)
    }
}

/// Pixel-space tolerance of the distortion inverse.
pub const UNDISTORT_TOL_PX: f64 = 1e-9;
/// Newton iterations allowed for the distortion inverse. A mild lens needs
/// 3–4, the strongest in `tests/data/undistortion.csv` about 8.
pub const UNDISTORT_MAX_ITER: usize = 40;

/// The pinhole intrinsics plus the distortion: a whole lens.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lens {
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
    /// Focal length along u, pixels.
    pub fx: f64,
    /// Focal length along v, pixels.
    pub fy: f64,
    /// Principal point u, pixels.
    pub cx: f64,
    /// Principal point v, pixels.
    pub cy: f64,
    /// Skew, acting on distorted normalised coordinates: u = fx x_d + skew y_d + cx.
    pub skew: f64,
    /// OpenCV distortion.
    pub distortion: Distortion,
}

/// The last two pixels a scan solved, for [`Lens::undistort_scan`] (and
/// [`crate::Camera::locate_near`]): their (u, v) and [`Undistorted`].
/// `Default` is the empty hint (a cold start); start each row with one.
#[derive(Clone, Copy, Debug, Default)]
pub struct ScanHint {
    last: Option<(f64, f64, Undistorted)>,
    before: Option<(f64, f64, Undistorted)>,
}

impl ScanHint {
    /// The predicted undistorted (x, y) of pixel (u, v) (see
    /// [`Lens::undistort_scan`]), or `None` for a cold start.
    #[inline]
    pub(crate) fn start(&self, u: f64, v: f64) -> Option<(f64, f64)> {
        let (u1, v1, b) = self.last.as_ref()?;
        let (du, dv) = (u - u1, v - v1);
        let jb = b.jacobian;
        if let Some((u0, v0, a)) = self.before.as_ref() {
            if dv == 0.0 && v0 == v1 && du == 1.0 && u1 - u0 == 1.0 {
                let ja = a.jacobian;
                return Some((
                    5.0 * a.x + 2.0 * ja[0][0] - 4.0 * b.x + 4.0 * jb[0][0],
                    5.0 * a.y + 2.0 * ja[1][0] - 4.0 * b.y + 4.0 * jb[1][0],
                ));
            }
        }
        Some((
            b.x + jb[0][0] * du + jb[0][1] * dv,
            b.y + jb[1][0] * du + jb[1][1] * dv,
        ))
    }

    /// Moves the hint on to pixel (u, v) and its solution (`None`: the next
    /// pixel starts cold).
    #[inline]
    pub(crate) fn push(&mut self, u: f64, v: f64, found: Option<Undistorted>) {
        match found {
            Some(n) => {
                self.before = self.last;
                self.last = Some((u, v, n));
            }
            None => *self = ScanHint::default(),
        }
    }
}

/// A pixel's undistorted normalised coordinates and ∂(x, y)/∂(u, v).
#[derive(Clone, Copy, Debug)]
pub struct Undistorted {
    /// x = X/Z.
    pub x: f64,
    /// y = Y/Z.
    pub y: f64,
    /// ∂(x, y)/∂(u, v).
    pub jacobian: Jacobian2,
}

impl Lens {
    /// Checks the lens: finite numbers, fx, fy > 0,
    /// 0 < width, height ≤ [`MAX_IMAGE_SIDE_PX`].
    pub fn validate(&self) -> Result<(), ConfigError> {
        for (field, side) in [("camera.width", self.width), ("camera.height", self.height)] {
            if side == 0 {
                return Err(ConfigError::new(field, ConfigErrorKind::NotPositive));
            }
            if side > MAX_IMAGE_SIDE_PX {
                return Err(ConfigError::new(
                    field,
                    ConfigErrorKind::OutOfRange("at most 65536 pixels"),
                ));
            }
        }
        for (field, value) in [
            ("camera.fx", self.fx),
            ("camera.fy", self.fy),
            ("camera.cx", self.cx),
            ("camera.cy", self.cy),
            ("camera.skew", self.skew),
        ] {
            if !value.is_finite() {
                return Err(ConfigError::new(field, ConfigErrorKind::NotFinite));
            }
        }
        if self.fx <= 0.0 {
            return Err(ConfigError::new("camera.fx", ConfigErrorKind::NotPositive));
        }
        if self.fy <= 0.0 {
            return Err(ConfigError::new("camera.fy", ConfigErrorKind::NotPositive));
        }
        if self.distortion.0.iter().any(|k| !k.is_finite()) {
            return Err(ConfigError::new(
                "camera.distortion",
                ConfigErrorKind::NotFinite,
            ));
        }
        Ok(())
    }

    /// Distorted normalised → pixel: u = fx x_d + skew y_d + cx, v = fy y_d + cy.
    #[inline]
    #[must_use]
    pub fn to_pixel(&self, xd: f64, yd: f64) -> (f64, f64) {
        (
            self.fx * xd + self.skew * yd + self.cx,
            self.fy * yd + self.cy,
        )
    }

    /// Pixel → distorted normalised (the inverse of [`Lens::to_pixel`]).
    #[inline]
    #[must_use]
    pub fn from_pixel(&self, u: f64, v: f64) -> (f64, f64) {
        crate::pipeline::pixel_to_distorted(self, u, v)
    }

    /// ∂(x_d, y_d)/∂(u, v) of the affine part of K (the inverse of
    /// [`Lens::to_pixel`]'s matrix).
    #[inline(always)]
    pub(crate) fn affine_jacobian(&self) -> Jacobian2 {
        [
            [1.0 / self.fx, -self.skew / (self.fx * self.fy)],
            [0.0, 1.0 / self.fy],
        ]
    }

    /// Undistorted normalised (x, y) → pixel, with OpenCV's forward model.
    /// `None` past the rational model's pole (denominator ≤ 0). This is the
    /// model alone: [`crate::Camera::project`] also refuses a point off the
    /// lens's [`Branch`].
    #[must_use]
    pub fn project(&self, x: f64, y: f64) -> Option<(f64, f64)> {
        let ((xd, yd), _, den) = self.distortion.apply(x, y);
        if den <= 0.0 {
            return None;
        }
        Some(self.to_pixel(xd, yd))
    }

    /// Pixel → undistorted normalised coordinates on the lens's branch
    /// ([`Distortion::branch`], found here on every call: a
    /// [`crate::Camera`] finds it once and calls [`Lens::undistort_within`]).
    #[must_use]
    pub fn undistort(&self, u: f64, v: f64) -> Option<Undistorted> {
        self.undistort_within(u, v, &self.distortion.branch())
    }

    /// Pixel → undistorted normalised coordinates on `branch` (the lens's
    /// own, [`Distortion::branch`]): Newton's method on the forward model
    /// until the reprojection error is below [`UNDISTORT_TOL_PX`] in both u
    /// and v, every iterate on the branch.
    ///
    /// Newton starts from one fixed-point step of the radial polynomial; when
    /// that does not converge (or steps off the branch) it starts again from
    /// the radial solve (`Lens::radial_start`). `None` when neither
    /// converges in [`UNDISTORT_MAX_ITER`] steps on the branch, when an
    /// iterate meets the rational model's pole or a non-positive Jacobian
    /// determinant, and at once for a
    /// lens without tangential terms when x_d² + y_d² ≥ `branch.rd2_max`
    /// (the pixel has no point on the branch).
    #[must_use]
    pub fn undistort_within(&self, u: f64, v: f64, branch: &Branch) -> Option<Undistorted> {
        self.solve_cold(u, v, branch)
    }

    /// [`Lens::undistort_scan_within`] on the lens's own branch, found here on
    /// every call.
    pub fn undistort_scan(&self, u: f64, v: f64, hint: &mut ScanHint) -> Option<Undistorted> {
        self.undistort_scan_within(u, v, &self.distortion.branch(), hint)
    }

    /// [`Lens::undistort_within`] for pixels visited in order (a map row, left
    /// to right), Newton started next to the answer predicted from the pixels
    /// `hint` holds, and `hint` moved on to (u, v):
    ///
    /// * after two pixels of the same row one and two columns back, the
    ///   cubic Hermite extrapolation of their solutions and ∂(x, y)/∂u,
    ///   p = 5 f₋₂ + 2 f′₋₂ − 4 f₋₁ + 4 f′₋₁ (exact for cubics; on the bundled
    ///   lenses it lands within 1e-9 px for 85–99 % of pixels, which then
    ///   take one evaluation of the model and no Newton step);
    /// * after one pixel, its solution moved by its Jacobian,
    ///   (x, y)₀ + ∂(x, y)/∂(u, v) · (u − u₀, v − v₀) (one Newton step);
    /// * else the cold start of [`Lens::undistort_within`].
    ///
    /// The stopping rule and the branch are [`Lens::undistort_within`]'s, so
    /// the answer meets the same tolerance and differs from it only
    /// below it (≲ 1e-9 px); when a warm start fails (off the branch, a fold,
    /// no convergence) the cold starts are tried before giving up.
    pub fn undistort_scan_within(
        &self,
        u: f64,
        v: f64,
        branch: &Branch,
        hint: &mut ScanHint,
    ) -> Option<Undistorted> {
        let found = match hint.start(u, v) {
            Some(start) => self
                .newton(u, v, Some(start), branch)
                .or_else(|| self.solve_cold(u, v, branch)),
            None => self.solve_cold(u, v, branch),
        };
        hint.push(u, v, found);
        found
    }

    /// Newton from the fixed-point start, then from the radial solve.
    fn solve_cold(&self, u: f64, v: f64, branch: &Branch) -> Option<Undistorted> {
        self.newton(u, v, None, branch).or_else(|| {
            let start = self.radial_start(u, v, branch)?;
            self.newton(u, v, Some(start), branch)
        })
    }

    /// The start for pixel (u, v) from the radial part alone, on a bounded
    /// branch: r in [0, r_f] with r_d(r) = |(x_d, y_d)| by bisection (r_d
    /// rises on the branch, so [0, r_f] brackets the root when r_d(r_f) is
    /// beyond it), and (x, y) = (x_d, y_d) r / r_d. Exact without tangential
    /// terms. `None` when r_d is not reached on the branch, or the branch is
    /// the whole plane (Newton's usual start then serves).
    fn radial_start(&self, u: f64, v: f64, branch: &Branch) -> Option<(f64, f64)> {
        if !branch.r2_max.is_finite() {
            return None;
        }
        let (xd, yd) = self.from_pixel(u, v);
        let rd = sqrt(xd * xd + yd * yd);
        let hi = sqrt(branch.r2_max);
        if !(rd < self.distortion.radial(hi)) {
            return None;
        }
        let (r, _) = bisect(0.0, hi, true, &|r| self.distortion.radial(r) < rd);
        let scale = if rd > 0.0 { r / rd } else { 0.0 };
        Some((xd * scale, yd * scale))
    }

    /// The Newton iteration of [`Lens::undistort_within`] from `start`
    /// (undistorted normalised), or from the radial fixed-point step when
    /// `None`; every iterate on `branch`.
    fn newton(
        &self,
        u: f64,
        v: f64,
        start: Option<(f64, f64)>,
        branch: &Branch,
    ) -> Option<Undistorted> {
        if !(u.is_finite() && v.is_finite()) {
            return None;
        }
        let (xd, yd) = self.from_pixel(u, v);
        // ∂(x_d, y_d)/∂(u, v) of the affine part.
        let a = self.affine_jacobian();
        if self.distortion.is_none() {
            return Some(Undistorted {
                x: xd,
                y: yd,
                jacobian: a,
            });
        }
        // Past the fold's image circle a radial lens has no point on the
        // branch (r_d rises to r_d(r_f) on it).
        if self.distortion.is_radial() && !(xd * xd + yd * yd < branch.rd2_max) {
            return None;
        }
        // Start from one fixed-point step of the radial polynomial,
        // x ≈ x_d / (1 + k1 r_d² + k2 r_d⁴ + k3 r_d⁶): one Newton step fewer on a
        // typical lens (3.3 → 2.8 evaluations a pixel on the Gdynia camera).
        let (mut x, mut y) = match start {
            Some(s) if s.0.is_finite() && s.1.is_finite() => s,
            _ => {
                let [k1, k2, _, _, k3, ..] = self.distortion.0;
                let rd2 = xd * xd + yd * yd;
                let q0 = 1.0 + rd2 * (k1 + rd2 * (k2 + rd2 * k3));
                if q0 > 0.5 && q0 < 2.0 {
                    (xd / q0, yd / q0)
                } else {
                    (xd, yd)
                }
            }
        };
        if !branch.contains(x, y) {
            return None;
        }
        for _ in 0..UNDISTORT_MAX_ITER {
            let r = undistort_residual(self, x, y, xd, yd);
            if r.den <= 0.0 || !(r.det > 0.0) {
                return None;
            }
            if abs(r.eu) < UNDISTORT_TOL_PX && abs(r.ev) < UNDISTORT_TOL_PX {
                return Some(Undistorted {
                    x,
                    y,
                    jacobian: undistorted_jacobian(&r, a),
                });
            }
            (x, y) = undistort_step(&r, x, y);
            // A step off the branch would land on another sheet of the lens
            // (past the fold the Jacobian is positive again, and Newton
            // converges there to a point the lens does not image): this run
            // ends, and the radial start takes over. Also false for NaN.
            if !branch.contains(x, y) {
                return None;
            }
        }
        None
    }

    /// True when pixel (u, v) is inside the image, [−0.5, width − 0.5] ×
    /// [−0.5, height − 0.5]; outside it a pixel is `outside_image`.
    #[must_use]
    pub fn contains(&self, u: f64, v: f64) -> bool {
        u >= -0.5
            && u <= f64::from(self.width) - 0.5
            && v >= -0.5
            && v <= f64::from(self.height) - 0.5
    }
}

#[cfg(test)]
#[allow(clippy::indexing_slicing)]
mod tests {
    use super::*;

    /// Coefficients of Π (1 − s/r_k).
    fn from_roots(roots: &[f64]) -> [f64; POLY_LEN] {
        let mut c = [0.0; POLY_LEN];
        c[0] = 1.0;
        for &r in roots {
            let prev = c;
            for i in 1..POLY_LEN {
                c[i] = prev[i] - prev[i - 1] / r;
            }
        }
        c
    }

    /// The root search finds the first sign change however close the next
    /// root is (the pair 1e-9 apart is not stepped over), a root of even
    /// multiplicity (where the polynomial touches 0), and no root where there
    /// is none on s > 0.
    #[test]
    fn first_positive_root_is_exact() {
        for (roots, first) in [
            (&[0.5, 1.0][..], 0.5),
            (&[0.31, 0.62, 1.07], 0.31),
            (&[0.7, 0.7 * (1.0 + 1e-9), 3.0], 0.7),
            (&[2.0, 2.0], 2.0),
            (&[-1.0, 4.0e-3, 9.0, 11.0, 13.0, 17.0], 4.0e-3),
            (&[-1.0, -2.0, -3.0], f64::INFINITY),
        ] {
            let got = first_positive_root(&from_roots(roots));
            // Next to a double (or nearly double) root the polynomial is
            // flat, and its f64 rounding moves the sign change by up to
            // √ε relative.
            assert!(
                got == first || (got - first).abs() <= 1e-7 * first,
                "{roots:?}: {got}"
            );
        }
        // 1 + s², no real root.
        let mut c = [0.0; POLY_LEN];
        (c[0], c[2]) = (1.0, 1.0);
        assert_eq!(first_positive_root(&c), f64::INFINITY);
    }
}

//! Intrinsics and OpenCV's lens distortion (SPEC §1 "intrinsics", "distortion").
//!
//! Coordinates: pixel (u, v), u right, v down, the centre of the top-left pixel
//! at (0, 0). Normalised camera coordinates (x, y) = (X/Z, Y/Z) in the OpenCV
//! camera frame (x right, y down, z forward); "distorted" (x_d, y_d) are what
//! the lens makes of them.

use crate::error::{ConfigError, ConfigErrorKind};
use crate::math::{abs, Real};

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
    pub fn from_slice(k: &[f64]) -> Option<Self> {
        let mut out = [0.0; 8];
        out.get_mut(..k.len())?.copy_from_slice(k);
        Some(Self(out))
    }

    /// True when every coefficient is zero (the identity lens).
    pub fn is_none(&self) -> bool {
        self.0.iter().all(|&k| k == 0.0)
    }

    /// Forward distortion (OpenCV `projectPoints`):
    /// r² = x² + y², q = (1 + k1 r² + k2 r⁴ + k3 r⁶)/(1 + k4 r² + k5 r⁴ + k6 r⁶),
    /// x_d = x q + 2 p1 x y + p2 (r² + 2x²), y_d = y q + p1 (r² + 2y²) + 2 p2 x y.
    /// Also returns ∂(x_d, y_d)/∂(x, y), and the rational denominator (≤ 0 is
    /// past the model's pole).
    #[inline(always)]
    pub fn apply(&self, x: f64, y: f64) -> ((f64, f64), Jacobian2, f64) {
        self.apply_t(x, y)
    }

    /// [`Distortion::apply`] over any [`Real`] (several points side by side
    /// in [`crate::lanes::Lanes`]): the same formula, the same bits per point.
    #[inline(always)]
    pub fn apply_t<T: Real>(&self, x: T, y: T) -> ((T, T), [[T; 2]; 2], T) {
        // The order of every operation is `apply`'s historical scalar one
        // (r2 * k3 + k2 is k2 + r2 k3; products associate left to right).
        let [k1, k2, p1, p2, k3, k4, k5, k6] = self.0;
        let r2 = x * x + y * y;
        let num = r2 * ((r2 * (r2 * k3 + k2)) + k1) + 1.0;
        let dnum = r2 * (r2 * 3.0 * k3 + 2.0 * k2) + k1;
        // q and dq/d(r²); the rational denominator only when it is there (two
        // divisions saved for the common five-coefficient lens).
        let (q, dq, den) = if k4 == 0.0 && k5 == 0.0 && k6 == 0.0 {
            (num, dnum, T::splat(1.0))
        } else {
            let den = r2 * ((r2 * (r2 * k6 + k5)) + k4) + 1.0;
            let dden = r2 * (r2 * 3.0 * k6 + 2.0 * k5) + k4;
            (num / den, (dnum * den - num * dden) / (den * den), den)
        };
        let (two_p1, two_p2, six_p1, six_p2) = (2.0 * p1, 2.0 * p2, 6.0 * p1, 6.0 * p2);
        let xd = x * q + x * two_p1 * y + (r2 + x * 2.0 * x) * p2;
        let yd = y * q + (r2 + y * 2.0 * y) * p1 + x * two_p2 * y;
        let j = [
            [
                q + x * 2.0 * x * dq + y * two_p1 + x * six_p2,
                x * 2.0 * y * dq + x * two_p1 + y * two_p2,
            ],
            [
                x * 2.0 * y * dq + x * two_p1 + y * two_p2,
                q + y * 2.0 * y * dq + y * six_p1 + x * two_p2,
            ],
        ];
        ((xd, yd), j, den)
    }
}

/// Pixel-space tolerance of the distortion inverse (SPEC §2 item 1).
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
    /// Checks SPEC §2's conditions on the lens: finite numbers, fx, fy > 0,
    /// width, height > 0.
    pub fn validate(&self) -> Result<(), ConfigError> {
        if self.width == 0 {
            return Err(ConfigError::new(
                "camera.width",
                ConfigErrorKind::NotPositive,
            ));
        }
        if self.height == 0 {
            return Err(ConfigError::new(
                "camera.height",
                ConfigErrorKind::NotPositive,
            ));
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
    pub fn to_pixel(&self, xd: f64, yd: f64) -> (f64, f64) {
        (
            self.fx * xd + self.skew * yd + self.cx,
            self.fy * yd + self.cy,
        )
    }

    /// Pixel → distorted normalised (the inverse of [`Lens::to_pixel`]).
    #[inline]
    pub fn from_pixel(&self, u: f64, v: f64) -> (f64, f64) {
        self.from_pixel_t(u, v)
    }

    /// [`Lens::from_pixel`] over any [`Real`].
    #[inline(always)]
    pub fn from_pixel_t<T: Real>(&self, u: T, v: T) -> (T, T) {
        let yd = (v - self.cy) / self.fy;
        ((u - self.cx - yd * self.skew) / self.fx, yd)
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
    /// `None` past the rational model's pole (denominator ≤ 0).
    pub fn project(&self, x: f64, y: f64) -> Option<(f64, f64)> {
        let ((xd, yd), _, den) = self.distortion.apply(x, y);
        if den <= 0.0 {
            return None;
        }
        Some(self.to_pixel(xd, yd))
    }

    /// Pixel → undistorted normalised coordinates: Newton's method on the
    /// forward model, from (x_d, y_d), until the reprojection error is below
    /// [`UNDISTORT_TOL_PX`] in both u and v (SPEC §2 item 1). `None` when it does
    /// not converge in [`UNDISTORT_MAX_ITER`] steps, or meets a fold of the lens
    /// (Jacobian determinant ≤ 0: past it the inverse is not unique).
    pub fn undistort(&self, u: f64, v: f64) -> Option<Undistorted> {
        self.newton(u, v, None)
    }

    /// [`Lens::undistort`] for pixels visited in order (a map row, left to
    /// right), Newton started next to the answer predicted from the pixels
    /// `hint` holds, and `hint` moved on to (u, v):
    ///
    /// * after two pixels of the same row one and two columns back, the
    ///   cubic Hermite extrapolation of their solutions and ∂(x, y)/∂u,
    ///   p = 5 f₋₂ + 2 f′₋₂ − 4 f₋₁ + 4 f′₋₁ (exact for cubics; on the bundled
    ///   lenses it lands within 1e-9 px for 85–99 % of pixels, which then
    ///   take one evaluation of the model and no Newton step);
    /// * after one pixel, its solution moved by its Jacobian,
    ///   (x, y)₀ + ∂(x, y)/∂(u, v) · (u − u₀, v − v₀) (one Newton step);
    /// * else the cold start of [`Lens::undistort`].
    ///
    /// The stopping rule is [`Lens::undistort`]'s, so the answer meets the
    /// same SPEC §2 tolerance and differs from it only below it (≲ 1e-9 px);
    /// when a warm start fails (a fold, no convergence) the cold start is
    /// tried before giving up.
    pub fn undistort_scan(&self, u: f64, v: f64, hint: &mut ScanHint) -> Option<Undistorted> {
        let found = match hint.start(u, v) {
            Some(start) => self
                .newton(u, v, Some(start))
                .or_else(|| self.newton(u, v, None)),
            None => self.newton(u, v, None),
        };
        hint.push(u, v, found);
        found
    }

    /// The Newton iteration of [`Lens::undistort`] from `start` (undistorted
    /// normalised), or from the radial fixed-point step when `None`.
    fn newton(&self, u: f64, v: f64, start: Option<(f64, f64)>) -> Option<Undistorted> {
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
        for _ in 0..UNDISTORT_MAX_ITER {
            let ((fx_, fy_), j, den) = self.distortion.apply(x, y);
            let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
            if den <= 0.0 || !(det > 0.0) {
                return None;
            }
            let (ex, ey) = (fx_ - xd, fy_ - yd);
            // The residual in pixels (through the affine part of K).
            let eu = self.fx * ex + self.skew * ey;
            let ev = self.fy * ey;
            if abs(eu) < UNDISTORT_TOL_PX && abs(ev) < UNDISTORT_TOL_PX {
                // ∂(x, y)/∂(u, v) = J⁻¹ · ∂(x_d, y_d)/∂(u, v).
                let id = 1.0 / det;
                let inv = [[j[1][1] * id, -j[0][1] * id], [-j[1][0] * id, j[0][0] * id]];
                return Some(Undistorted {
                    x,
                    y,
                    jacobian: mul2(inv, a),
                });
            }
            let inv_det = 1.0 / det;
            x -= (j[1][1] * ex - j[0][1] * ey) * inv_det;
            y -= (-j[1][0] * ex + j[0][0] * ey) * inv_det;
            if !(x.is_finite() && y.is_finite()) {
                return None;
            }
        }
        None
    }

    /// True when pixel (u, v) is inside the image, [−0.5, width − 0.5] ×
    /// [−0.5, height − 0.5] (SPEC §2 "outside_image").
    pub fn contains(&self, u: f64, v: f64) -> bool {
        u >= -0.5
            && u <= f64::from(self.width) - 0.5
            && v >= -0.5
            && v <= f64::from(self.height) - 0.5
    }
}

/// a · b for 2 × 2 matrices, b constant.
#[inline(always)]
pub(crate) fn mul2<T: Real>(a: [[T; 2]; 2], b: Jacobian2) -> [[T; 2]; 2] {
    [
        [
            a[0][0] * b[0][0] + a[0][1] * b[1][0],
            a[0][0] * b[0][1] + a[0][1] * b[1][1],
        ],
        [
            a[1][0] * b[0][0] + a[1][1] * b[1][0],
            a[1][0] * b[0][1] + a[1][1] * b[1][1],
        ],
    ]
}

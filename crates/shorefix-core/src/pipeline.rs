//! The per-pixel stages of [`Camera::locate`](crate::Camera::locate), each
//! written once over [`Real`]: `f64` for one pixel ([`Camera::locate_near`]
//! (crate::Camera::locate_near) and the modules it calls), and
//! [`Lanes`](crate::Lanes) for [`LANES`](crate::LANES) pixels side by side
//! ([`crate::lanes`], which adds only which lanes are done and the hand-over
//! of the others to the one-pixel path). Every operation is the IEEE 754 one
//! in the same order either way, so a pixel gets the same bits on both paths.
//! `docs/pipeline.md` maps each stage to its function here and in the GPU
//! kernel (`shaders/lut.wgsl`).
//!
//! Frames: pixel (u, v) with u right and v down; normalised camera
//! coordinates (x, y) = (X/Z, Y/Z) in the OpenCV camera frame; ECEF metres
//! for rays and points; the camera's ENU result frame ([`Enu`]) for the fix.
//! What a stage cannot do side by side (a cold start of the distortion
//! inverse, the arc's closest approach, bisection, the plane, a point far from
//! the surface) stays in the one-pixel code that calls it.

use glam::{DMat3, DVec3};

use crate::ellipsoid::Ellipsoid;
use crate::frame::Enu;
use crate::lens::{Distortion, Jacobian2, Lens};
use crate::math::{atan2, deg, wrap_lon_deg, Real};

/// A 3-vector over [`Real`], with glam's order of operations (`dot` is
/// (x x′ + y y′) + z z′, a matrix product sums the columns left to right),
/// so that `V3<f64>` gives [`DVec3`]'s bits and `V3<Lanes>` the same bits
/// lane by lane.
#[derive(Clone, Copy, Debug)]
pub(crate) struct V3<T> {
    pub x: T,
    pub y: T,
    pub z: T,
}

impl From<DVec3> for V3<f64> {
    #[inline(always)]
    fn from(v: DVec3) -> Self {
        Self {
            x: v.x,
            y: v.y,
            z: v.z,
        }
    }
}

impl From<V3<f64>> for DVec3 {
    #[inline(always)]
    fn from(v: V3<f64>) -> Self {
        DVec3::new(v.x, v.y, v.z)
    }
}

impl<T: Real> V3<T> {
    /// The constant vector `v` in every lane.
    #[inline(always)]
    pub fn splat(v: DVec3) -> Self {
        Self {
            x: T::splat(v.x),
            y: T::splat(v.y),
            z: T::splat(v.z),
        }
    }
    #[inline(always)]
    pub fn dot(self, o: Self) -> T {
        self.x * o.x + self.y * o.y + self.z * o.z
    }
    /// `self · v` for a constant vector.
    #[inline(always)]
    pub fn dot_c(self, v: DVec3) -> T {
        self.x * v.x + self.y * v.y + self.z * v.z
    }
    #[inline(always)]
    pub fn add(self, o: Self) -> Self {
        Self {
            x: self.x + o.x,
            y: self.y + o.y,
            z: self.z + o.z,
        }
    }
    #[inline(always)]
    pub fn sub(self, o: Self) -> Self {
        Self {
            x: self.x - o.x,
            y: self.y - o.y,
            z: self.z - o.z,
        }
    }
    /// Each component times `s`.
    #[inline(always)]
    pub fn scale(self, s: T) -> Self {
        Self {
            x: self.x * s,
            y: self.y * s,
            z: self.z * s,
        }
    }
    /// Each component divided by `s`.
    #[inline(always)]
    pub fn div(self, s: T) -> Self {
        Self {
            x: self.x / s,
            y: self.y / s,
            z: self.z / s,
        }
    }
    /// The constant vector `v` times `s` (glam's `f64 * DVec3`).
    #[inline(always)]
    pub fn of(v: DVec3, s: T) -> Self {
        Self {
            x: s * v.x,
            y: s * v.y,
            z: s * v.z,
        }
    }
    #[inline(always)]
    pub fn length(self) -> T {
        self.dot(self).sqrt()
    }
}

/// `m · (a, b, c)` for a constant matrix `m`, glam's `mul_vec3`:
/// x_axis a + y_axis b + z_axis c, summed left to right.
#[inline(always)]
pub(crate) fn mat_mul<T: Real>(m: DMat3, a: T, b: T, c: T) -> V3<T> {
    V3::of(m.x_axis, a)
        .add(V3::of(m.y_axis, b))
        .add(V3::of(m.z_axis, c))
}

/// a · b for 2 × 2 matrices (row-major), b constant.
#[inline(always)]
pub(crate) fn mul2<T: Real>(a: [[T; 2]; 2], b: Jacobian2) -> [[T; 2]; 2] {
    let [[a00, a01], [a10, a11]] = a;
    let [[b00, b01], [b10, b11]] = b;
    [
        [a00 * b00 + a01 * b10, a00 * b01 + a01 * b11],
        [a10 * b00 + a11 * b10, a10 * b01 + a11 * b11],
    ]
}

// ---------------------------------------------------------------------------
// 1. The distortion inverse.

/// Pixel → distorted normalised coordinates, the inverse of the intrinsics
/// K: y_d = (v − c_y)/f_y, x_d = (u − c_x − skew y_d)/f_x (u, v in pixels;
/// x_d, y_d dimensionless, OpenCV camera frame).
#[inline(always)]
pub(crate) fn pixel_to_distorted<T: Real>(lens: &Lens, u: T, v: T) -> (T, T) {
    let yd = (v - lens.cy) / lens.fy;
    ((u - lens.cx - yd * lens.skew) / lens.fx, yd)
}

/// OpenCV's forward distortion (`projectPoints`) of undistorted normalised
/// (x, y): r² = x² + y²,
/// q = (1 + k1 r² + k2 r⁴ + k3 r⁶)/(1 + k4 r² + k5 r⁴ + k6 r⁶),
/// x_d = x q + 2 p1 x y + p2 (r² + 2x²), y_d = y q + p1 (r² + 2y²) + 2 p2 x y. Returns (x_d, y_d), the Jacobian
/// ∂(x_d, y_d)/∂(x, y) (row-major) and the rational denominator (≤ 0 is past
/// the model's pole). All dimensionless.
#[inline(always)]
pub(crate) fn distort<T: Real>(dist: &Distortion, x: T, y: T) -> ((T, T), [[T; 2]; 2], T) {
    // The order of every operation is the historical scalar one
    // (r2 * k3 + k2 is k2 + r2 k3; products associate left to right).
    let [k1, k2, p1, p2, k3, k4, k5, k6] = dist.0;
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

/// The forward model at a Newton iterate of the distortion inverse.
#[derive(Clone, Copy)]
pub(crate) struct UndistortResidual<T> {
    /// J = ∂(x_d, y_d)/∂(x, y) at the iterate, row-major.
    pub j: [[T; 2]; 2],
    /// det J (the inverse needs it positive).
    pub det: T,
    /// The rational denominator (the inverse needs it positive).
    pub den: T,
    /// distort(x, y) − (x_d, y_d), normalised.
    pub ex: T,
    /// The y part of it.
    pub ey: T,
    /// The residual in pixels through the affine part of K:
    /// e_u = f_x e_x + skew e_y.
    pub eu: T,
    /// e_v = f_y e_y, pixels.
    pub ev: T,
}

/// The residual of the distortion inverse at undistorted (x, y) for the
/// distorted target (x_d, y_d): e = distort(x, y) − (x_d, y_d), with J,
/// det J, the denominator and e in pixels (through f_x, f_y, skew).
#[inline(always)]
pub(crate) fn undistort_residual<T: Real>(
    lens: &Lens,
    x: T,
    y: T,
    xd: T,
    yd: T,
) -> UndistortResidual<T> {
    let ((fx, fy), j, den) = distort(&lens.distortion, x, y);
    let [[j00, j01], [j10, j11]] = j;
    let det = j00 * j11 - j01 * j10;
    let (ex, ey) = (fx - xd, fy - yd);
    UndistortResidual {
        j,
        det,
        den,
        ex,
        ey,
        eu: ex * lens.fx + ey * lens.skew,
        ev: ey * lens.fy,
    }
}

/// One Newton step of the distortion inverse: (x, y) − J⁻¹ e, with
/// J⁻¹ = [[J₁₁, −J₀₁], [−J₁₀, J₀₀]] / det J (normalised coordinates).
#[inline(always)]
pub(crate) fn undistort_step<T: Real>(r: &UndistortResidual<T>, x: T, y: T) -> (T, T) {
    let [[j00, j01], [j10, j11]] = r.j;
    let inv_det = T::splat(1.0) / r.det;
    (
        x - (j11 * r.ex - j01 * r.ey) * inv_det,
        y - (-j10 * r.ex + j00 * r.ey) * inv_det,
    )
}

/// ∂(x, y)/∂(u, v) of the solved distortion inverse, per pixel:
/// J⁻¹ · ∂(x_d, y_d)/∂(u, v), the second factor `affine` being the inverse
/// of the intrinsics' matrix ([`Lens::affine_jacobian`]).
#[inline(always)]
pub(crate) fn undistorted_jacobian<T: Real>(
    r: &UndistortResidual<T>,
    affine: Jacobian2,
) -> [[T; 2]; 2] {
    let [[j00, j01], [j10, j11]] = r.j;
    let id = T::splat(1.0) / r.det;
    mul2([[j11 * id, -j01 * id], [-j10 * id, j00 * id]], affine)
}

// ---------------------------------------------------------------------------
// 2. The ray.

/// The unit ray direction of undistorted (x, y): d = w/|w| with
/// w = R (x, y, 1), R the camera → ECEF rotation (columns: the camera's x,
/// y, z axes in ECEF); also returns 1/|w|.
#[inline(always)]
pub(crate) fn ray_direction<T: Real>(rotation: DMat3, x: T, y: T) -> (V3<T>, T) {
    let w = mat_mul(rotation, x, y, T::splat(1.0));
    let inv_len = T::splat(1.0) / w.length();
    (w.scale(inv_len), inv_len)
}

/// ∂d/∂u and ∂d/∂v (ECEF, 1/pixel) of the unit direction d of
/// [`ray_direction`], from ∂(x, y)/∂(u, v) = `jac`: with δw = R (δx, δy, 0),
/// ∂unit(w) = (δw − d (d·δw))/|w|.
#[inline(always)]
pub(crate) fn ray_derivatives<T: Real>(
    rotation: DMat3,
    d: V3<T>,
    inv_len: T,
    jac: [[T; 2]; 2],
) -> (V3<T>, V3<T>) {
    let [[xu, xv], [yu, yv]] = jac;
    let zero = T::splat(0.0);
    let wu = mat_mul(rotation, xu, yu, zero);
    let wv = mat_mul(rotation, xv, yv, zero);
    (
        wu.sub(d.scale(d.dot(wu))).scale(inv_len),
        wv.sub(d.scale(d.dot(wv))).scale(inv_len),
    )
}

/// The refraction plane's bending vector q = (up·d) d − up (ECEF, from the
/// unit direction d and the camera's unit geodetic up) and |q|: the ray
/// bends toward n = q/|q|, in the vertical plane span(d, up); |q| = 0 for a
/// vertical ray, which has no such plane.
#[inline(always)]
pub(crate) fn bend_direction<T: Real>(d: V3<T>, up: DVec3) -> (V3<T>, T) {
    let q = d.scale(d.dot_c(up)).sub(V3::splat(up));
    (q, q.length())
}

/// A ray from the camera as the stages see it (the one-pixel
/// [`crate::surface::Path`], or lanes of them): P(s) = c + α(s) d + β(s) n.
#[derive(Clone, Copy)]
pub(crate) struct Ray<T> {
    /// c, the projection centre, ECEF metres.
    pub origin: DVec3,
    /// Unit start direction d, ECEF.
    pub d: V3<T>,
    /// Unit bending direction n (zero for a straight ray).
    pub bend: V3<T>,
    /// 1/|q| of [`bend_direction`] (zero for a straight ray).
    pub inv_q: T,
    /// The camera's geodetic up, ECEF.
    pub up: DVec3,
    /// Curvature κ = k/R, 1/metres; 0 for a straight ray.
    pub kappa: f64,
}

// ---------------------------------------------------------------------------
// 3. The crossing with the surface of constant ellipsoidal height.

/// |κs| below which the arc's sine and versine come from their series.
pub(crate) const SERIES_MAX_ANGLE: f64 = 0.05;
/// How far (relative to qb²) the effective-radius discriminant must be from
/// zero for its verdict to stand; closer rays take the exact closest approach.
/// The approximation's relative error is ~(κs)², below 1e-5 on earth.
pub(crate) const EFFECTIVE_RADIUS_MARGIN: f64 = 1e-3;

/// The series coefficients of the arc's sine and versine.
const INV_6: f64 = 1.0 / 6.0;
const INV_12: f64 = 1.0 / 12.0;
const INV_20: f64 = 1.0 / 20.0;
const INV_30: f64 = 1.0 / 30.0;
const INV_42: f64 = 1.0 / 42.0;
const INV_56: f64 = 1.0 / 56.0;

/// A straight ray c + s d against the ellipsoid of semi-axes (A, B) =
/// (a + H, b + H): with ⟨x, y⟩ = (x₁y₁ + x₂y₂)/A² + x₃y₃/B² (ECEF),
/// ⟨c + s d, c + s d⟩ − 1 = qa s² + qb s + qc.
#[derive(Clone, Copy)]
pub(crate) struct Quadric<T> {
    /// 1/A², 1/metres².
    pub ia2: f64,
    /// 1/B², 1/metres².
    pub ib2: f64,
    /// qa = ⟨d, d⟩, 1/metres².
    pub qa: T,
    /// qb = 2⟨c, d⟩, 1/metres (< 0: the ray starts toward the surface).
    pub qb: T,
    /// qc = ⟨c, c⟩ − 1 (> 0: the camera is above it).
    pub qc: f64,
}

impl<T: Real> Quadric<T> {
    /// ⟨c, v⟩ for the ray's origin c.
    #[inline(always)]
    pub fn with_centre(&self, v: V3<T>, c: DVec3) -> T {
        (v.x * c.x + v.y * c.y) * self.ia2 + v.z * c.z * self.ib2
    }
}

/// The crossing's quadric ([`Quadric`]) for a ray from `centre` (ECEF
/// metres) along unit `d`, the surface at ellipsoidal height `height`
/// (metres): within 0.04 mm of the true surface at H = 31 m.
#[inline(always)]
pub(crate) fn crossing_quadric<T: Real>(
    ell: &Ellipsoid,
    height: f64,
    centre: DVec3,
    d: V3<T>,
) -> Quadric<T> {
    let ia2 = 1.0 / ((ell.a() + height) * (ell.a() + height));
    let ib2 = 1.0 / ((ell.b() + height) * (ell.b() + height));
    let c = centre;
    let mut q = Quadric {
        ia2,
        ib2,
        qa: T::splat(0.0),
        qb: T::splat(0.0),
        qc: (c.x * c.x + c.y * c.y) * ia2 + c.z * c.z * ib2 - 1.0,
    };
    q.qa = (d.x * d.x + d.y * d.y) * ia2 + d.z * d.z * ib2;
    q.qb = q.with_centre(d, c) * 2.0;
    q
}

/// The straight ray's crossing of [`Quadric`]: the stable near root
/// s = 2 qc/(−qb + √disc) (qb < 0), the closest approach s_m = −qb/(2 qa)
/// and disc = qb² − 4 qa qc (< 0: the ray misses), all in metres along the
/// ray (disc in 1/metres²). A NaN root where disc < 0.
#[inline(always)]
pub(crate) fn straight_crossing<T: Real>(q: &Quadric<T>) -> (T, T, T) {
    let closest = -q.qb / (q.qa * 2.0);
    let disc = q.qb * q.qb - q.qa * 4.0 * q.qc;
    let root = T::splat(2.0 * q.qc) / (-q.qb + disc.sqrt());
    (root, closest, disc)
}

/// The effective-radius quadratic of an arc of curvature κ bending along n:
/// with α ≈ s and the sag β ≈ κs²/2, G(s) ≈ qc + qb s + (qa + κ⟨c, n⟩) s².
#[derive(Clone, Copy)]
pub(crate) struct EffectiveCrossing<T> {
    /// qa + κ⟨c, n⟩, 1/metres².
    pub qa: T,
    /// qb² − 4 (qa + κ⟨c, n⟩) qc.
    pub disc: T,
    /// Its stable near root, metres: the refinement's start.
    pub start: T,
    /// Its closest approach −qb/(2 (qa + κ⟨c, n⟩)), metres: the refinement's
    /// upper end.
    pub far: T,
    /// The disc's margin [`EFFECTIVE_RADIUS_MARGIN`] qb²: a verdict closer
    /// to zero than it does not stand.
    pub margin: T,
}

/// [`EffectiveCrossing`] of the arc from `centre` bending along unit `bend`
/// with curvature `kappa` (1/metres).
#[inline(always)]
pub(crate) fn effective_crossing<T: Real>(
    q: &Quadric<T>,
    kappa: f64,
    centre: DVec3,
    bend: V3<T>,
) -> EffectiveCrossing<T> {
    let qa = q.qa + q.with_centre(bend, centre) * kappa;
    let disc = q.qb * q.qb - qa * 4.0 * q.qc;
    EffectiveCrossing {
        qa,
        disc,
        start: T::splat(2.0 * q.qc) / (-q.qb + disc.sqrt()),
        far: -q.qb / (qa * 2.0),
        margin: q.qb * EFFECTIVE_RADIUS_MARGIN * q.qb,
    }
}

/// The arc's (α, β, α′, β′, α″, β″) at arc length s (metres): for κ = 0 the
/// straight ray (s, 0, 1, 0, 0, 0); else α = sin(t)/κ, β = (1 − cos t)/κ,
/// t = κs, by their series, exact to f64 for |t| < [`SERIES_MAX_ANGLE`]
/// (2000 km of path at k = 0.13: the first omitted terms are below 1e-16 of
/// the value). With sin t = t S and 1 − cos t = (t²/2) V, α = s S and
/// β = (κ s²/2) V need no division. Beyond the series' range the one-pixel
/// [`crate::surface::Path`] uses sin and cos.
#[inline(always)]
pub(crate) fn arc_coeffs<T: Real>(kappa: f64, s: T) -> [T; 6] {
    let (zero, one) = (T::splat(0.0), T::splat(1.0));
    if kappa == 0.0 {
        return [s, zero, one, zero, zero, zero];
    }
    let k = kappa;
    let t = s * k;
    let t2 = t * t;
    let sv = one - t2 * INV_6 * (one - t2 * INV_20 * (one - t2 * INV_42));
    let vv = one - t2 * INV_12 * (one - t2 * INV_30 * (one - t2 * INV_56));
    let (alpha, beta, sn, vers) = (s * sv, s * (0.5 * k) * s * vv, t * sv, t2 * 0.5 * vv);
    let cs = one - vers;
    [alpha, beta, cs, sn, sn * -k, cs * k]
}

/// The ray's point P = c + α d + β n (ECEF metres) and unit tangent
/// P′ = α′ d + β′ n, from the arc's coefficients `c` ([`arc_coeffs`]).
#[inline(always)]
pub(crate) fn arc_point<T: Real>(ray: &Ray<T>, c: &[T; 6]) -> (V3<T>, V3<T>) {
    let [a, b, a1, b1, ..] = *c;
    (
        V3::splat(ray.origin)
            .add(ray.d.scale(a))
            .add(ray.bend.scale(b)),
        ray.d.scale(a1).add(ray.bend.scale(b1)),
    )
}

/// The height refinement at one point of the ray ([`height_step`]).
#[derive(Clone, Copy)]
pub(crate) struct HeightStep<T> {
    /// p = √(x² + y²), metres (> 0 for the step to hold).
    pub rho: T,
    /// sin φ, cos φ of the geodetic latitude.
    pub sin_lat: T,
    /// cos φ.
    pub cos_lat: T,
    /// sin λ, cos λ of the longitude.
    pub sin_lon: T,
    /// cos λ.
    pub cos_lon: T,
    /// Ellipsoidal height h, metres.
    pub h: T,
    /// Unit geodetic normal N = ∇h = (cos φ cos λ, cos φ sin λ, sin φ), ECEF.
    pub normal: V3<T>,
    /// g = h − H, metres.
    pub g: T,
    /// g′ = N·P′ (dimensionless; < 0 while the ray descends).
    pub gp: T,
    /// The Newton step's next arc length s − g/g′, metres.
    pub next: T,
}

/// One Newton step for the crossing g(s) = h(P(s)) − H = 0 at arc length s
/// (metres) with point P and unit tangent P′ (ECEF): h, φ and N from one
/// Bowring step from the reduced latitude tan β = a z/(b p)
/// ([`Ellipsoid::bowring_start`], [`Ellipsoid::bowring_step`]; exact to f64
/// for |h| ≤ 300 m), λ from (x, y)/p, g′ = N·P′ and s − g/g′.
#[inline(always)]
pub(crate) fn height_step<T: Real>(
    ell: &Ellipsoid,
    height: f64,
    p: V3<T>,
    tangent: V3<T>,
    s: T,
) -> HeightStep<T> {
    let rho2 = p.x * p.x + p.y * p.y;
    let rho = rho2.sqrt();
    let (sb, cb) = ell.bowring_start(rho2, rho, p.z);
    let (sp, cp, h) = ell.bowring_step(rho, p.z, sb, cb);
    let inv_rho = T::splat(1.0) / rho;
    let (cl, sl) = (p.x * inv_rho, p.y * inv_rho);
    let normal = V3 {
        x: cp * cl,
        y: cp * sl,
        z: sp,
    };
    let g = h - height;
    let gp = normal.dot(tangent);
    HeightStep {
        rho,
        sin_lat: sp,
        cos_lat: cp,
        sin_lon: sl,
        cos_lon: cl,
        h,
        normal,
        g,
        gp,
        next: s - g / gp,
    }
}

/// The surface normal at P + P′ Δs from the normal `n` at P, whose geodetic
/// latitude and longitude have sines and cosines `(sp, cp, sl, cl)`, for a
/// step `ds` (metres) along the unit tangent `t`, to first order:
/// dN = n̂ (t·n̂) Δs / (M + h) + ê (t·ê) Δs / (N + h) with ê = (−sin λ, cos λ, 0)
/// and n̂ = (−sin φ cos λ, −sin φ sin λ, cos φ) the east and north directions
/// and M, N the meridian and prime-vertical radii of curvature, here from
/// W = √(1 − e² sin² φ) by its series (the step is below a metre, so the
/// neglected terms are below 1e-13 rad; the height of the surface is left
/// out of the radii, a relative 1e-5 of a correction that is itself ~1e-7).
#[inline(always)]
pub(crate) fn normal_stepped<T: Real>(
    ell: &Ellipsoid,
    n: V3<T>,
    (sp, cp, sl, cl): (T, T, T, T),
    t: V3<T>,
    ds: T,
) -> V3<T> {
    let e2 = ell.e2();
    let q = sp * sp * e2;
    // W ≈ 1 − q/2 − q²/8 − q³/16 (q ≤ e² < 0.0067: the next term is < 1e-11).
    let w = T::splat(1.0) - q * (q * (q * 0.0625 + 0.125) + 0.5);
    let inv_n = w * (1.0 / ell.a());
    let inv_m = w * w * w * (1.0 / (ell.a() * (1.0 - e2)));
    let north = V3 {
        x: -(sp * cl),
        y: -(sp * sl),
        z: cp,
    };
    let east = V3 {
        x: -sl,
        y: cl,
        z: T::splat(0.0),
    };
    let kn = north.dot(t) * inv_m * ds;
    let ke = east.dot(t) * inv_n * ds;
    n.add(north.scale(kn)).add(east.scale(ke))
}

// ---------------------------------------------------------------------------
// 4. The fix: frame, footprint, sensitivity.

/// ECEF point p → (east, north, up) metres in `frame`: Rᵀ (p − o), R's
/// columns the frame's east, north, up axes.
#[inline(always)]
pub(crate) fn to_frame<T: Real>(frame: &Enu, p: V3<T>) -> V3<T> {
    let rel = p.sub(V3::splat(frame.origin));
    let r = frame.rotation;
    V3 {
        x: rel.dot_c(r.x_axis),
        y: rel.dot_c(r.y_axis),
        z: rel.dot_c(r.z_axis),
    }
}

/// ∂P(s)/∂d · δd at fixed arc length s for a change δd ⊥ d of the unit start
/// direction (ECEF metres per unit of δd): straight, s δd; arc, α δd + β δn
/// with δn from n = q/|q|, q = (up·d) d − up, δq = (up·δd) d + (up·d) δd,
/// δn = (δq − n (n·δq))/|q|. `c` holds the arc's coefficients at s.
#[inline(always)]
pub(crate) fn arc_dir_derivative<T: Real>(ray: &Ray<T>, c: &[T; 6], dd: V3<T>) -> V3<T> {
    let [a, b, ..] = *c;
    if ray.kappa == 0.0 {
        return dd.scale(a);
    }
    let (d, n) = (ray.d, ray.bend);
    let dq = d.scale(dd.dot_c(ray.up)).add(dd.scale(d.dot_c(ray.up)));
    let dn = dq.sub(n.scale(n.dot(dq))).scale(ray.inv_q);
    dd.scale(a).add(dn.scale(b))
}

/// The implicit derivative of the crossing h(P(s, d)) = H: a change F = F_d δd
/// of the point at fixed s ([`arc_dir_derivative`]) moves the crossing by
/// dP = F − P′ (N·F)/(N·P′) (ECEF metres), N the surface normal, P′ the
/// tangent, `n_t` = N·P′.
#[inline(always)]
pub(crate) fn crossing_derivative<T: Real>(
    f: V3<T>,
    tangent: V3<T>,
    normal: V3<T>,
    n_t: T,
) -> V3<T> {
    f.sub(tangent.scale(normal.dot(f) / n_t))
}

/// The water-level sensitivity (m/m): raising the surface by δH along its
/// normal N moves the crossing along the ray by δs with N·P′ δs = δH, so
/// ∂P/∂H = P′/(N·P′); returned as its (east, north) components. The frame
/// origin rises along its own up, which leaves east/north unchanged.
#[inline(always)]
pub(crate) fn level_sensitivity<T: Real>(
    tangent: V3<T>,
    n_t: T,
    east: DVec3,
    north: DVec3,
) -> (T, T) {
    let dl = tangent.div(n_t);
    (dl.dot_c(east), dl.dot_c(north))
}

/// The pixel's footprint, metres: with J_u = (∂P/∂u·ê, ∂P/∂u·n̂) and J_v
/// alike (east and north components of the crossing's derivatives) and
/// a = (a_e, a_n) the horizontal unit vector from the nadir toward the
/// point, c = (−a_n, a_e) across it: along = |J_u·a| + |J_v·a|,
/// cross = |J_u·c| + |J_v·c|. Returns (along, cross).
#[inline(always)]
pub(crate) fn footprint<T: Real>(ju: (T, T), jv: (T, T), ae: T, an: T) -> (T, T) {
    let along = (ju.0 * ae + ju.1 * an).abs() + (jv.0 * ae + jv.1 * an).abs();
    let cross = (-ju.0 * an + ju.1 * ae).abs() + (-jv.0 * an + jv.1 * ae).abs();
    (along, cross)
}

/// The frame-dependent terms of a fix ([`fix_terms`]).
#[derive(Clone, Copy)]
pub(crate) struct FixTerms<T> {
    /// The point in the result frame, metres.
    pub enu: V3<T>,
    /// |P − c|, metres (the chord, also for an arc).
    pub range: T,
    /// √(east² + north²), metres: the horizontal distance from the nadir.
    pub dist: T,
    /// (∂P/∂u·ê, ∂P/∂u·n̂), metres per pixel.
    pub ju: (T, T),
    /// (∂P/∂v·ê, ∂P/∂v·n̂), metres per pixel.
    pub jv: (T, T),
    /// ∂east/∂level, ∂north/∂level, m/m ([`level_sensitivity`]).
    pub d_level: (T, T),
}

/// Everything of a fix at the crossing P (unit tangent P′, surface normal N,
/// the arc's coefficients `c` there) that the frame gives: the point in the
/// result frame ([`to_frame`]), the range, the crossing's derivatives by u
/// and v ([`arc_dir_derivative`], [`crossing_derivative`]) in east/north,
/// and the level sensitivity. `du`, `dv`: ∂d/∂u, ∂d/∂v
/// ([`ray_derivatives`]).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub(crate) fn fix_terms<T: Real>(
    ray: &Ray<T>,
    frame: &Enu,
    c: &[T; 6],
    p: V3<T>,
    tangent: V3<T>,
    normal: V3<T>,
    du: V3<T>,
    dv: V3<T>,
) -> FixTerms<T> {
    let enu = to_frame(frame, p);
    let n_t = normal.dot(tangent);
    let pu = crossing_derivative(arc_dir_derivative(ray, c, du), tangent, normal, n_t);
    let pv = crossing_derivative(arc_dir_derivative(ray, c, dv), tangent, normal, n_t);
    let (east, north) = (frame.east(), frame.north());
    FixTerms {
        enu,
        range: p.sub(V3::splat(ray.origin)).length(),
        dist: (enu.x * enu.x + enu.y * enu.y).sqrt(),
        ju: (pu.dot_c(east), pu.dot_c(north)),
        jv: (pv.dot_c(east), pv.dot_c(north)),
        d_level: level_sensitivity(tangent, n_t, east, north),
    }
}

/// Geodetic latitude and longitude, degrees, of a point with geodetic
/// sin φ, cos φ (from the height refinement) and ECEF x, y (metres):
/// φ = atan2(sin φ, cos φ), λ = atan2(y, x) wrapped into (−180, 180].
#[inline]
pub(crate) fn lat_lon_deg(sin_lat: f64, cos_lat: f64, x: f64, y: f64) -> (f64, f64) {
    (deg(atan2(sin_lat, cos_lat)), wrap_lon_deg(deg(atan2(y, x))))
}

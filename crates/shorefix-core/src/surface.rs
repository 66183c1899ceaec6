//! The water surface and the crossing of a (possibly refracted) ray with it
//! (paper eqs. 8–10; the refracted ray is a circular arc of curvature k/R).

use glam::DVec3;

use crate::ellipsoid::{Ellipsoid, Reverse, ONE_STEP_MAX_H_M};
use crate::error::LocateError;
use crate::math::{abs, sin_cos};
use crate::pipeline::{
    arc_coeffs, arc_dir_derivative, arc_point, bend_direction, crossing_quadric,
    effective_crossing, height_step, straight_crossing, Ray, SERIES_MAX_ANGLE, V3,
};

/// The surface model named in the camera file (`surface.model`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum SurfaceModel {
    /// The surface of constant ellipsoidal height (curvature included). Default.
    #[default]
    Ellipsoid,
    /// The paper's topocentric horizon plane Π through P_H (eqs. 8–10).
    Plane,
}

/// A resolved water surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Surface {
    /// Points of ellipsoidal height `height_m` (metres).
    Ellipsoid {
        /// The surface's ellipsoidal height, metres.
        height_m: f64,
    },
    /// The plane through `point` (ECEF, metres) with unit `normal` (ECEF).
    Plane {
        /// P_H, ECEF metres.
        point: DVec3,
        /// e₃^H, unit ECEF.
        normal: DVec3,
    },
}

/// A ray from the camera: straight, or a circular arc bent by refraction.
///
/// P(s) = c + α(s) d + β(s) n with arc length s (metres), α = sin(κs)/κ,
/// β = (1 − cos κs)/κ and n = unit((up·d) d − up), the direction the ray bends
/// toward, in the vertical plane span(d, up). κ = 0 is the straight ray
/// P = c + s d.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Path {
    /// Start, ECEF metres (the projection centre P_C).
    pub origin: DVec3,
    /// Unit start direction, ECEF.
    pub dir: DVec3,
    /// Unit bending direction n ⊥ d (zero for a straight ray).
    pub bend: DVec3,
    /// Curvature κ = k / R, 1/metres.
    pub kappa: f64,
    /// Geodetic up at the camera, which defines the bending plane.
    up: DVec3,
    /// 1/|q|, q = (up·d) d − up (zero for a straight ray).
    inv_q: f64,
}

/// |(up·d) d − up| below which a ray is vertical and does not bend.
pub(crate) const VERTICAL_TOL: f64 = 1e-12;

impl Path {
    /// A straight ray from `origin` along unit `dir`.
    #[must_use]
    pub fn straight(origin: DVec3, dir: DVec3) -> Self {
        Self {
            origin,
            dir,
            bend: DVec3::ZERO,
            kappa: 0.0,
            up: DVec3::ZERO,
            inv_q: 0.0,
        }
    }

    /// A ray bent with curvature `kappa` (1/m) in the vertical plane of the
    /// camera's geodetic `up`. A vertical ray (d ∥ up) has no bending plane and
    /// stays straight.
    #[must_use]
    pub fn refracted(origin: DVec3, dir: DVec3, up: DVec3, kappa: f64) -> Self {
        let (q, len) = bend_direction(V3::from(dir), up);
        if kappa == 0.0 || len < VERTICAL_TOL {
            return Self::straight(origin, dir);
        }
        let inv_q = 1.0 / len;
        Self {
            origin,
            dir,
            bend: q.scale(inv_q).into(),
            kappa,
            up,
            inv_q,
        }
    }

    /// The ray as the pipeline's stages take it.
    #[inline(always)]
    pub(crate) fn ray(&self) -> Ray<f64> {
        Ray {
            origin: self.origin,
            d: self.dir.into(),
            bend: self.bend.into(),
            inv_q: self.inv_q,
            up: self.up,
            kappa: self.kappa,
        }
    }

    /// (α, β, α′, β′, α″, β″) at arc length s: [`arc_coeffs`] (the straight
    /// ray, or the series for |κs| < [`SERIES_MAX_ANGLE`]), else from sin and
    /// cos.
    #[inline]
    pub(crate) fn coeffs(&self, s: f64) -> [f64; 6] {
        let k = self.kappa;
        let t = k * s;
        if k == 0.0 || abs(t) < SERIES_MAX_ANGLE {
            return arc_coeffs(k, s);
        }
        let (sn, _) = sin_cos(t);
        let (sh, _) = sin_cos(0.5 * t);
        // 1 − cos t = 2 sin²(t/2), without cancellation.
        let vers = 2.0 * sh * sh;
        let (alpha, beta) = (sn / k, vers / k);
        let cs = 1.0 - vers;
        [alpha, beta, cs, sn, -k * sn, k * cs]
    }

    /// P(s) and P′(s) from one evaluation of the arc's coefficients.
    #[inline]
    #[must_use]
    pub fn at_and_tangent(&self, s: f64) -> (DVec3, DVec3) {
        let (p, t) = arc_point(&self.ray(), &self.coeffs(s));
        (p.into(), t.into())
    }

    /// P(s), ECEF metres.
    #[inline]
    #[must_use]
    pub fn at(&self, s: f64) -> DVec3 {
        self.at_and_tangent(s).0
    }

    /// Unit tangent P′(s).
    #[inline]
    #[must_use]
    pub fn tangent(&self, s: f64) -> DVec3 {
        self.at_and_tangent(s).1
    }

    /// P″(s).
    #[inline]
    fn second(&self, s: f64) -> DVec3 {
        let [.., a2, b2] = self.coeffs(s);
        a2 * self.dir + b2 * self.bend
    }

    /// ∂P(s)/∂d · δd for a change δd ⊥ d of the unit start direction, at fixed s.
    /// Straight: s δd. Arc: α δd + β δn with δn from n = q/|q|,
    /// q = (up·d) d − up, δq = (up·δd) d + (up·d) δd, δn = (δq − n (n·δq))/|q|.
    #[must_use]
    pub fn d_at_d_dir(&self, s: f64, dd: DVec3) -> DVec3 {
        arc_dir_derivative(&self.ray(), &self.coeffs(s), dd.into()).into()
    }
}

/// Where a ray meets the surface.
#[derive(Clone, Copy, Debug)]
pub struct Crossing {
    /// Arc length from the camera, metres.
    pub s: f64,
    /// The point, ECEF metres.
    pub point: DVec3,
    /// Unit normal of the surface at the point (∇h for `Ellipsoid`, e₃^H for `Plane`).
    pub normal: DVec3,
    /// Geodetic reverse of the point.
    pub(crate) reverse: Reverse,
}

/// |h − height| accepted as "on the surface": 0.1 µm, ten times inside
/// the 1 µm the crossing must meet, and above the ~3 nm rounding of h
/// computed from f64 ECEF.
pub const HEIGHT_TOL_M: f64 = 1e-7;
/// Newton/bisection steps allowed for the height refinement.
const REFINE_MAX_ITER: usize = 100;
/// Newton steps for the arc's closest approach.
const ARC_MIN_MAX_ITER: usize = 30;

impl Surface {
    /// The first crossing of `path` with this surface, or
    /// [`LocateError::AboveHorizon`] when it misses.
    pub fn cross(&self, ellipsoid: &Ellipsoid, path: &Path) -> Result<Crossing, LocateError> {
        match *self {
            Surface::Plane { point, normal } => {
                // Paper eq. 8: H = (P_C − P_H)·e₃; eq. 9: h = r·e₃; eq. 10: P = P_C − (H/h) r.
                let hgt = (path.origin - point).dot(normal);
                let hd = path.dir.dot(normal);
                if !(hd < 0.0) {
                    return Err(LocateError::AboveHorizon);
                }
                let s = -hgt / hd;
                let p = path.origin + s * path.dir;
                Ok(Crossing {
                    s,
                    point: p,
                    normal,
                    reverse: ellipsoid.reverse(p),
                })
            }
            Surface::Ellipsoid { height_m } => cross_height(ellipsoid, path, height_m),
        }
    }
}

/// First crossing with the surface of ellipsoidal height `height`.
///
/// 1. The ellipsoid with semi-axes (a + H, b + H) is within 0.04 mm of the
///    true surface at H = 31 m: its quadratic (straight ray) gives the
///    closest approach s_m and a start point; a ray that misses it, or whose
///    closest approach lies behind the camera, is above the horizon.
///    For an arc, s_m is refined by Newton on the quadratic form's derivative
///    (convex along the arc while the ray bends less than the sea, which
///    [`crate::camera::REFRACTION_MAX`] ensures).
/// 2. Safeguarded Newton on g(s) = h(P(s)) − H, g′ = ∇h·P′, inside [0, s_m]:
///    the true surface, to [`HEIGHT_TOL_M`]. If g(s_m) > 0 the ray clears
///    the true surface: above the horizon.
fn cross_height(ell: &Ellipsoid, path: &Path, height: f64) -> Result<Crossing, LocateError> {
    let c = path.origin;
    let q = crossing_quadric(ell, height, c, V3::from(path.dir));
    // <x, y> = (x₁y₁ + x₂y₂)/A² + x₃y₃/B²; the quadric is <X, X> = 1.
    let form = |x: DVec3, y: DVec3| (x.x * y.x + x.y * y.y) * q.ia2 + x.z * y.z * q.ib2;
    if q.qb >= 0.0 {
        // Moving away from the surface from the start; bending less than the
        // sea (k ≤ REFRACTION_MAX), it never returns.
        return Err(LocateError::AboveHorizon);
    }
    // Stable root of qa s² + qb s + qc = 0 (qb < 0): 2qc / (−qb + √disc),
    // NaN for disc < 0.
    let (s_root_straight, s_min_straight, disc) = straight_crossing(&q);

    let (start, s_hi) = if path.kappa == 0.0 {
        if disc < 0.0 {
            return Err(LocateError::AboveHorizon);
        }
        (s_root_straight, s_min_straight)
    } else {
        // Effective-radius quadratic: with α ≈ s and the sag β ≈ κs²/2 along n,
        // G(s) ≈ qc + qb s + (qa + κ<C, n>) s². Its verdict and roots stand when
        // its discriminant is clearly away from zero (EFFECTIVE_RADIUS_MARGIN);
        // near grazing the exact closest approach below decides.
        let eff = effective_crossing(&q, path.kappa, c, V3::from(path.bend));
        if eff.qa > 0.0 && eff.disc > eff.margin {
            return refine_height(ell, path, height, eff.start, eff.far);
        }
        if eff.qa > 0.0 && eff.disc < -eff.margin {
            return Err(LocateError::AboveHorizon);
        }
        // Closest approach along the arc: Newton on G′(s) = 2<P, P′>,
        // G″ = 2(<P′, P′> + <P, P″>) ≈ 2(1 − k)/A² > 0.
        let mut s = s_min_straight;
        let mut converged = false;
        for _ in 0..ARC_MIN_MAX_ITER {
            let (p, t, q) = (path.at(s), path.tangent(s), path.second(s));
            let g1 = 2.0 * form(p, t);
            let g2 = 2.0 * (form(t, t) + form(p, q));
            if !(g2 > 0.0) {
                return Err(LocateError::NoConvergence);
            }
            let step = g1 / g2;
            s -= step;
            if abs(step) <= 1e-6 * (1.0 + abs(s)) {
                converged = true;
                break;
            }
        }
        if !converged {
            return Err(LocateError::NoConvergence);
        }
        if s <= 0.0 {
            return Err(LocateError::AboveHorizon);
        }
        let p = path.at(s);
        if form(p, p) - 1.0 > 0.0 {
            return Err(LocateError::AboveHorizon);
        }
        let start = if s_root_straight < s {
            s_root_straight
        } else {
            0.5 * s
        };
        (start, s)
    };
    refine_height(ell, path, height, start, s_hi)
}

/// Safeguarded Newton for g(s) = h(P(s)) − H = 0 on (0, hi], g(0) > 0.
fn refine_height(
    ell: &Ellipsoid,
    path: &Path,
    height: f64,
    start: f64,
    mut hi: f64,
) -> Result<Crossing, LocateError> {
    let mut lo = 0.0;
    let mut hi_below = false; // g(hi) ≤ 0 established
    let mut s = if start > lo && start < hi {
        start
    } else {
        0.5 * hi
    };
    let crossing = |s: f64, p: DVec3, r: Reverse| Crossing {
        s,
        point: p,
        normal: r.normal,
        reverse: r,
    };
    for _ in 0..REFINE_MAX_ITER {
        let (p, tangent) = path.at_and_tangent(s);
        let (r, g, gp, newton) = height_at(ell, height, p, tangent, s);
        if abs(g) <= HEIGHT_TOL_M {
            return Ok(crossing(s, p, r));
        }
        if g > 0.0 {
            lo = s;
        } else {
            hi = s;
            hi_below = true;
        }
        let mut next = newton;
        if !(gp < 0.0 && next > lo && next < hi) {
            if !hi_below {
                // Does the ray reach the true surface at all? Check its deepest point.
                let ph = path.at(hi);
                let rh = ell.reverse(ph);
                let gh = rh.h - height;
                if abs(gh) <= HEIGHT_TOL_M {
                    return Ok(crossing(hi, ph, rh));
                }
                if gh > 0.0 {
                    return Err(LocateError::AboveHorizon);
                }
                hi_below = true;
            }
            next = 0.5 * (lo + hi);
        }
        if !(hi - lo > 1e-12 * hi) {
            return Err(LocateError::NoConvergence);
        }
        s = next;
    }
    Err(LocateError::NoConvergence)
}

/// [`height_step`] at one point: the geodetic reverse of `p`, g = h − H,
/// g′ = N·P′ and the Newton step s − g/g′. Where one Bowring step is not
/// exact (|h| > 300 m, the axis, the centre) the full
/// [`Ellipsoid::reverse`] instead.
#[inline(always)]
fn height_at(
    ell: &Ellipsoid,
    height: f64,
    p: DVec3,
    tangent: DVec3,
    s: f64,
) -> (Reverse, f64, f64, f64) {
    let st = height_step(ell, height, V3::from(p), V3::from(tangent), s);
    if st.rho > 0.0 && abs(st.h) <= ONE_STEP_MAX_H_M {
        let r = Reverse {
            sin_lat: st.sin_lat,
            cos_lat: st.cos_lat,
            h: st.h,
            normal: st.normal.into(),
        };
        return (r, st.g, st.gp, st.next);
    }
    let r = ell.reverse(p);
    let g = r.h - height;
    let gp = r.normal.dot(tangent);
    (r, g, gp, s - g / gp)
}

//! Several pixels at once: [`Camera::locate_lanes`] runs the per-pixel
//! pipeline of [`Camera::locate_near`] over [`LANES`] pixels side
//! by side in [`Lanes`], so that the compiler puts them in the CPU's vector
//! registers (two f64 in an SSE2 or NEON register, the baseline of x86-64
//! and AArch64; a value of four lanes is two of them) for the chains of
//! square roots and divisions that bound a pixel's time. The lookup-map
//! generator walks four map rows at one column at a time this way, and
//! compiles the same code once more for AVX2 (one register a value), picked
//! at run time where the CPU has it; the speed-ups are in BENCHMARKS.md.
//!
//! The formulas are the core's own, written once over [`Real`]
//! ([`Distortion::apply_t`](crate::lens::Distortion::apply_t), the Bowring
//! step of [`Ellipsoid`](crate::Ellipsoid), the arc's series); the glue
//! between them repeats `locate_near`'s operations in its order. Every
//! pixel is either finished
//! here on the common path — warm distortion inverse, a clear verdict from
//! the effective-radius quadratic, a height refinement that converges
//! within [`REFINE_STEPS`] Newton steps — or handed, whole, to
//! `locate_near` itself. Either way the answer is `locate_near`'s, bit for
//! bit (`tests/lanes.rs` checks every pixel of whole frames).
//!
//! [`Camera::locate_lanes_local`] is the lookup map's variant: the same
//! path, but a crossing is taken from the Newton step itself once the step's
//! own error bound is below the height tolerance (one height evaluation a
//! pixel instead of two), and no geodetic position is made — a map stores
//! latitude and longitude in f32 and gets them from east/north. Its answers
//! are `locate_near`'s to the refinement's tolerance, not bit for bit.

use core::ops::{Add, Div, Mul, Neg, Sub};

use glam::DVec3;

use crate::camera::{Camera, Fix, ScanHint};
use crate::error::LocateError;
use crate::lens::{Undistorted, UNDISTORT_TOL_PX};
use crate::math::{abs, atan2, deg, wrap_lon_deg, Real};
use crate::surface::{Surface, HEIGHT_TOL_M};

/// Pixels per [`Camera::locate_lanes`] call.
pub const LANES: usize = 4;

/// Newton steps of the distortion inverse tried side by side before a lane
/// is handed to [`Camera::locate_near`] (a warm start needs zero or one).
const UNDISTORT_STEPS: usize = 3;
/// Height evaluations of the crossing tried side by side (two on the
/// common path: the start and one Newton step; one for
/// [`Camera::locate_lanes_local`]).
pub const REFINE_STEPS: usize = 3;

/// A pixel's fix in the camera's ENU frame alone ([`Camera::locate_lanes_local`]):
/// everything a lookup map stores of it but its f32 latitude
/// and longitude, which a map gets from east/north and the frame origin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LocalFix {
    /// East of the frame origin, metres.
    pub east_m: f64,
    /// North of the frame origin, metres.
    pub north_m: f64,
    /// Straight-line distance from the camera, metres.
    pub range_m: f64,
    /// The pixel's extent along the line of sight, metres.
    pub footprint_along_m: f64,
    /// The pixel's extent across the line of sight, metres.
    pub footprint_cross_m: f64,
}

impl From<Fix> for LocalFix {
    #[inline(always)]
    fn from(f: Fix) -> Self {
        LocalFix {
            east_m: f.east_m,
            north_m: f.north_m,
            range_m: f.range_m,
            footprint_along_m: f.footprint_along_m,
            footprint_cross_m: f.footprint_cross_m,
        }
    }
}

/// [`LANES`] f64 values operated on together, lane by lane.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(align(16))]
pub struct Lanes(pub [f64; LANES]);

impl Lanes {
    /// Lane `k` of `self` where `take[k]`, else of `other`.
    #[inline(always)]
    pub fn select(take: [bool; LANES], a: Lanes, b: Lanes) -> Lanes {
        let mut out = b.0;
        for ((o, t), x) in out.iter_mut().zip(take).zip(a.0) {
            if t {
                *o = x;
            }
        }
        Lanes(out)
    }
}

#[inline(always)]
fn zip(a: Lanes, b: Lanes, f: impl Fn(f64, f64) -> f64) -> Lanes {
    let mut out = a.0;
    for (o, y) in out.iter_mut().zip(b.0) {
        *o = f(*o, y);
    }
    Lanes(out)
}

#[inline(always)]
fn map(a: Lanes, f: impl Fn(f64) -> f64) -> Lanes {
    let mut out = a.0;
    for o in out.iter_mut() {
        *o = f(*o);
    }
    Lanes(out)
}

macro_rules! lane_ops {
    ($($tr:ident $f:ident $op:tt),*) => {$(
        impl $tr for Lanes {
            type Output = Lanes;
            #[inline(always)]
            fn $f(self, r: Lanes) -> Lanes { zip(self, r, |a, b| a $op b) }
        }
        impl $tr<f64> for Lanes {
            type Output = Lanes;
            #[inline(always)]
            fn $f(self, r: f64) -> Lanes { map(self, |a| a $op r) }
        }
        impl $tr<Lanes> for f64 {
            type Output = Lanes;
            #[inline(always)]
            fn $f(self, r: Lanes) -> Lanes { map(r, |b| self $op b) }
        }
    )*};
}
lane_ops!(Add add +, Sub sub -, Mul mul *, Div div /);

impl Neg for Lanes {
    type Output = Lanes;
    #[inline(always)]
    fn neg(self) -> Lanes {
        map(self, |a| -a)
    }
}

impl Real for Lanes {
    #[inline(always)]
    fn splat(x: f64) -> Self {
        Lanes([x; LANES])
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        let mut out = self.0;
        for pair in out.chunks_exact_mut(2) {
            if let [a, b] = pair {
                (*a, *b) = sqrt2(*a, *b);
            }
        }
        Lanes(out)
    }
}

/// √a, √b, correctly rounded (IEEE 754), as one packed instruction where
/// the target has one in its baseline: libm's scalar `sqrt` is an opaque
/// `sqrtsd` (inline assembly) that the compiler can neither pair up nor
/// re-encode for AVX, and that stalls when it runs inside AVX code.
#[inline(always)]
fn sqrt2(a: f64, b: f64) -> (f64, f64) {
    #[cfg(target_arch = "x86_64")]
    {
        use core::arch::x86_64::{_mm_cvtsd_f64, _mm_set_pd, _mm_sqrt_pd, _mm_unpackhi_pd};
        // SAFETY: SSE2 is part of the x86_64 baseline, so these intrinsics
        // exist on every x86_64 CPU; they work on registers only.
        unsafe {
            let r = _mm_sqrt_pd(_mm_set_pd(b, a));
            (_mm_cvtsd_f64(r), _mm_cvtsd_f64(_mm_unpackhi_pd(r, r)))
        }
    }
    #[cfg(target_arch = "aarch64")]
    {
        use core::arch::aarch64::{vdupq_n_f64, vgetq_lane_f64, vsetq_lane_f64, vsqrtq_f64};
        // SAFETY: NEON is part of the AArch64 baseline; register-only.
        unsafe {
            let r = vsqrtq_f64(vsetq_lane_f64::<1>(b, vdupq_n_f64(a)));
            (vgetq_lane_f64::<0>(r), vgetq_lane_f64::<1>(r))
        }
    }
    #[cfg(not(any(target_arch = "x86_64", target_arch = "aarch64")))]
    {
        (libm::sqrt(a), libm::sqrt(b))
    }
}

/// A 3-vector over [`Real`], with glam's order of operations (`dot` is
/// (x x′ + y y′) + z z′, a matrix product sums the columns left to right),
/// so that it gives [`DVec3`]'s bits lane by lane.
#[derive(Clone, Copy, Debug)]
pub(crate) struct V3<T> {
    pub x: T,
    pub y: T,
    pub z: T,
}

impl<T: Real> V3<T> {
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

/// `m · (a, b, c)` for a constant matrix of columns `m`, glam's
/// `mul_vec3`: x_axis a + y_axis b + z_axis c, summed left to right.
#[inline(always)]
pub(crate) fn mat_mul<T: Real>(m: [DVec3; 3], a: T, b: T, c: T) -> V3<T> {
    let [x, y, z] = m;
    V3::of(x, a).add(V3::of(y, b)).add(V3::of(z, c))
}

/// What became of a lane.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Lane {
    /// Still on the common path.
    Open,
    /// Finished: the surface is not reached.
    Sky,
    /// Off the common path: `locate_near` does this pixel.
    Scalar,
}

/// One lane's value.
#[inline(always)]
fn at(x: Lanes, k: usize) -> f64 {
    x.0.get(k).copied().unwrap_or(f64::NAN)
}

impl Camera {
    /// [`Camera::locate_near`] for [`LANES`] pixels (`u[k]`, `v[k]`) at
    /// once, each with its own scan hint `hints[k]` (which moves on to its
    /// pixel as `locate_near` would move it): the answers are
    /// `locate_near`'s, bit for bit. Pixels of [`LANES`] neighbouring map
    /// rows at one column, each row with its hint, are the intended use.
    #[inline(always)]
    pub fn locate_lanes(
        &self,
        u: [f64; LANES],
        v: [f64; LANES],
        hints: &mut [ScanHint; LANES],
    ) -> [Result<Fix, LocateError>; LANES] {
        self.lanes::<false>(u, v, hints)
    }

    /// [`Camera::locate_lanes`] for a lookup map: the fixes in the ENU frame
    /// alone, with a crossing taken from a Newton step of the height
    /// refinement once that step's error bound is below
    /// [`HEIGHT_TOL_M`] — the Taylor remainder
    /// |g(s₁)| ≤ ½ max|g″| (g/g′)² of the height g along the ray, with
    /// |g″| ≤ 1/(b²/a + h) + |κ| (the surface's sharpest curvature plus the
    /// ray's), taken twice over — instead of from a second height
    /// evaluation. So the crossing meets the surface to the same tolerance as
    /// [`Camera::locate_near`]'s, and differs from it by at most that
    /// tolerance over the grazing angle's sine along the ray; pixels off the
    /// common path are `locate_near`'s own. The hints move on as
    /// `locate_lanes` moves them.
    #[inline(always)]
    pub fn locate_lanes_local(
        &self,
        u: [f64; LANES],
        v: [f64; LANES],
        hints: &mut [ScanHint; LANES],
    ) -> [Result<LocalFix, LocateError>; LANES] {
        self.lanes::<true>(u, v, hints)
            .map(|r| r.map(LocalFix::from))
    }

    /// [`Camera::locate_lanes`] (`LOCAL` false) or the fixes of
    /// [`Camera::locate_lanes_local`] (`LOCAL` true: latitude, longitude and
    /// height of the common path's fixes are not computed and hold NaN).
    #[inline(always)]
    fn lanes<const LOCAL: bool>(
        &self,
        u: [f64; LANES],
        v: [f64; LANES],
        hints: &mut [ScanHint; LANES],
    ) -> [Result<Fix, LocateError>; LANES] {
        let mut state = [Lane::Open; LANES];
        let mut und = [None; LANES];
        let found = self.lanes_common::<LOCAL>(u, v, hints, &mut state, &mut und);
        let mut out = [Err(LocateError::AboveHorizon); LANES];
        let lanes = out.iter_mut().zip(state).zip(hints.iter_mut());
        for (k, ((o, s), hint)) in lanes.enumerate() {
            let (uk, vk) = (u.get(k).copied(), v.get(k).copied());
            let solved = und.get(k).copied().flatten();
            *o = match (s, found.get(k).copied().flatten(), solved, uk, vk) {
                (Lane::Open, Some(fix), Some(n), Some(uk), Some(vk)) => {
                    hint.push(uk, vk, Some(n));
                    Ok(fix)
                }
                (Lane::Sky, _, Some(n), Some(uk), Some(vk)) => {
                    hint.push(uk, vk, Some(n));
                    Err(LocateError::AboveHorizon)
                }
                (_, _, _, Some(uk), Some(vk)) => self.locate_near(uk, vk, hint),
                _ => Err(LocateError::NotFinite),
            };
        }
        out
    }

    /// The common path of [`Camera::locate_lanes`] (`LOCAL`: of
    /// [`Camera::locate_lanes_local`]): the fixes of the lanes left
    /// [`Lane::Open`]; `state` marks the others, and `und` gets the
    /// distortion inverse of the lanes finished here (open and sky), with
    /// which the caller moves their hints on.
    #[inline(always)]
    fn lanes_common<const LOCAL: bool>(
        &self,
        u: [f64; LANES],
        v: [f64; LANES],
        hints: &[ScanHint; LANES],
        state: &mut [Lane; LANES],
        und: &mut [Option<Undistorted>; LANES],
    ) -> [Option<Fix>; LANES] {
        let none = [None; LANES];
        let lens = self.lens();
        let height = match *self.surface() {
            Surface::Ellipsoid { height_m } => height_m,
            Surface::Plane { .. } => {
                *state = [Lane::Scalar; LANES];
                return none;
            }
        };
        // 1. The distortion inverse from each hint's prediction (Lens::newton).
        let mut start = [(0.0, 0.0); LANES];
        for ((s, st), ((hint, &uk), &vk)) in start
            .iter_mut()
            .zip(state.iter_mut())
            .zip(hints.iter().zip(&u).zip(&v))
        {
            match hint.start(uk, vk) {
                Some(p)
                    if uk.is_finite() && vk.is_finite() && p.0.is_finite() && p.1.is_finite() =>
                {
                    *s = p
                }
                _ => *st = Lane::Scalar,
            }
        }
        if lens.distortion.is_none() || state.iter().all(|s| *s == Lane::Scalar) {
            *state = [Lane::Scalar; LANES];
            return none;
        }
        let (uu, vv) = (Lanes(u), Lanes(v));
        let (xd, yd) = lens.from_pixel_t(uu, vv);
        let mut x = Lanes(start.map(|s| s.0));
        let mut y = Lanes(start.map(|s| s.1));
        // Lens::newton's branch checks: a radial lens's pixel past the
        // fold's image circle, or a start off the branch, is locate_near's
        // (which says no_convergence, or starts cold).
        let branch = *self.branch();
        let radial = lens.distortion.is_radial();
        for (k, st) in state.iter_mut().enumerate() {
            let (xdk, ydk) = (at(xd, k), at(yd, k));
            let past_fold = radial && !(xdk * xdk + ydk * ydk < branch.rd2_max);
            if past_fold || !branch.contains(at(x, k), at(y, k)) {
                *st = Lane::Scalar;
            }
        }
        let mut done = [false; LANES];
        let mut jac = [[Lanes::splat(0.0); 2]; 2];
        let affine = lens.affine_jacobian();
        for _ in 0..=UNDISTORT_STEPS {
            let ((fx_, fy_), j, den) = lens.distortion.apply_t(x, y);
            let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
            let (ex, ey) = (fx_ - xd, fy_ - yd);
            let eu = lens.fx * ex + lens.skew * ey;
            let ev = lens.fy * ey;
            let mut converged = [false; LANES];
            for (k, (st, dn)) in state.iter_mut().zip(done.iter_mut()).enumerate() {
                if *st != Lane::Open || *dn {
                    continue;
                }
                if at(den, k) <= 0.0 || !(at(det, k) > 0.0) {
                    *st = Lane::Scalar;
                } else if abs(at(eu, k)) < UNDISTORT_TOL_PX && abs(at(ev, k)) < UNDISTORT_TOL_PX {
                    *dn = true;
                    if let Some(c) = converged.get_mut(k) {
                        *c = true;
                    }
                }
            }
            // 1/det serves both the converged lanes' Jacobian and the others'
            // Newton step (Lens::newton computes the same quotient for each).
            let inv_det = 1.0 / det;
            if converged.contains(&true) {
                let inv = [
                    [j[1][1] * inv_det, -j[0][1] * inv_det],
                    [-j[1][0] * inv_det, j[0][0] * inv_det],
                ];
                let jnew = crate::lens::mul2(inv, affine);
                for (r, rn) in jac.iter_mut().zip(jnew) {
                    for (c, cn) in r.iter_mut().zip(rn) {
                        *c = Lanes::select(converged, cn, *c);
                    }
                }
            }
            if state.iter().zip(&done).all(|(s, d)| *s != Lane::Open || *d) {
                break;
            }
            let nx = x - (j[1][1] * ex - j[0][1] * ey) * inv_det;
            let ny = y - (-j[1][0] * ex + j[0][0] * ey) * inv_det;
            x = Lanes::select(done, x, nx);
            y = Lanes::select(done, y, ny);
            // A non-finite step, or one that leaves the branch (which ends
            // Lens::newton's run), is locate_near's.
            for (k, (st, dn)) in state.iter_mut().zip(&done).enumerate() {
                if *st == Lane::Open
                    && !*dn
                    && !(at(x, k).is_finite()
                        && at(y, k).is_finite()
                        && branch.contains(at(x, k), at(y, k)))
                {
                    *st = Lane::Scalar;
                }
            }
        }
        for (st, dn) in state.iter_mut().zip(&done) {
            if *st == Lane::Open && !*dn {
                *st = Lane::Scalar;
            }
        }
        if state.iter().all(|s| *s == Lane::Scalar) {
            return none;
        }
        // The solutions, for the hints of the lanes finished here (the
        // caller moves those on; a lane handed to locate_near is moved on
        // there, from the hint as it was).
        for (k, (u_k, st)) in und.iter_mut().zip(state.iter()).enumerate() {
            if *st == Lane::Open {
                *u_k = Some(Undistorted {
                    x: at(x, k),
                    y: at(y, k),
                    jacobian: jac.map(|r| r.map(|c| at(c, k))),
                });
            }
        }

        // 2. The ray (Camera::ray_near).
        let rot = self.rotation();
        let m = [rot.x_axis, rot.y_axis, rot.z_axis];
        let w = mat_mul(m, x, y, Lanes::splat(1.0));
        let inv_len = 1.0 / w.length();
        let d = w.scale(inv_len);
        // Path::refracted.
        let (centre, up, kappa) = (self.centre(), self.up(), self.kappa());
        let q = d.scale(d.dot_c(up)).sub(V3::splat(up));
        let q_len = q.length();
        let straight = kappa == 0.0;
        for (k, st) in state.iter_mut().enumerate() {
            if *st == Lane::Open && !straight && !(at(q_len, k) >= crate::surface::VERTICAL_TOL) {
                *st = Lane::Scalar;
            }
        }
        let inv_q = 1.0 / q_len;
        let bend = if straight {
            V3::splat(DVec3::ZERO)
        } else {
            q.scale(inv_q)
        };
        let inv_q = if straight { Lanes::splat(0.0) } else { inv_q };

        // 3. The crossing's start (surface::cross_height).
        let ell = *self.ellipsoid();
        let ia2 = 1.0 / ((ell.a() + height) * (ell.a() + height));
        let ib2 = 1.0 / ((ell.b() + height) * (ell.b() + height));
        let form_c = |y: V3<Lanes>| (y.x * centre.x + y.y * centre.y) * ia2 + y.z * centre.z * ib2;
        let form = |x: V3<Lanes>, y: V3<Lanes>| (x.x * y.x + x.y * y.y) * ia2 + x.z * y.z * ib2;
        let qa = form(d, d);
        let qb = 2.0 * form_c(d);
        let qc =
            (centre.x * centre.x + centre.y * centre.y) * ia2 + centre.z * centre.z * ib2 - 1.0;
        let s_min_straight = -qb / (2.0 * qa);
        let disc = qb * qb - 4.0 * qa * qc;
        let s_root_straight = 2.0 * qc / (-qb + disc.sqrt());
        let qa_eff = qa + kappa * form_c(bend);
        let disc_eff = qb * qb - 4.0 * qa_eff * qc;
        let start_eff = 2.0 * qc / (-qb + disc_eff.sqrt());
        let hi_eff = -qb / (2.0 * qa_eff);
        let margin = crate::surface::EFFECTIVE_RADIUS_MARGIN * qb * qb;
        let mut s0 = [0.0; LANES];
        let mut hi = [0.0; LANES];
        for (k, ((st, s0k), hik)) in state.iter_mut().zip(&mut s0).zip(&mut hi).enumerate() {
            if *st != Lane::Open {
                continue;
            }
            if at(qb, k) >= 0.0 {
                *st = Lane::Sky;
            } else if straight {
                if at(disc, k) < 0.0 {
                    *st = Lane::Sky;
                } else {
                    (*s0k, *hik) = (at(s_root_straight, k), at(s_min_straight, k));
                }
            } else if at(qa_eff, k) > 0.0 && at(disc_eff, k) > at(margin, k) {
                (*s0k, *hik) = (at(start_eff, k), at(hi_eff, k));
            } else if at(qa_eff, k) > 0.0 && at(disc_eff, k) < -at(margin, k) {
                *st = Lane::Sky;
            } else {
                *st = Lane::Scalar;
            }
        }
        if !state.contains(&Lane::Open) {
            return none;
        }

        // ∂d/∂u, ∂d/∂v (Camera::ray_near), only now that some lane reaches
        // the water.
        let wu = mat_mul(m, jac[0][0], jac[1][0], Lanes::splat(0.0));
        let wv = mat_mul(m, jac[0][1], jac[1][1], Lanes::splat(0.0));
        let du = wu.sub(d.scale(d.dot(wu))).scale(inv_len);
        let dv = wv.sub(d.scale(d.dot(wv))).scale(inv_len);

        // 4. The height refinement (surface::refine_height), safeguarded
        // Newton without its bisection: a lane that would bisect goes scalar.
        let mut lo = [0.0f64; LANES];
        let mut s = Lanes(s0);
        for (sk, &hk) in s.0.iter_mut().zip(&hi) {
            if !(*sk > 0.0 && *sk < hk) {
                *sk = 0.5 * hk;
            }
        }
        let mut hit = [false; LANES];
        let zero = Lanes::splat(0.0);
        let (mut p_hit, mut t_hit) = (
            V3 {
                x: zero,
                y: zero,
                z: zero,
            },
            V3 {
                x: zero,
                y: zero,
                z: zero,
            },
        );
        let (mut sp_hit, mut cp_hit, mut h_hit, mut n_hit) = (
            zero,
            zero,
            zero,
            V3 {
                x: zero,
                y: zero,
                z: zero,
            },
        );
        let mut s_hit = zero;
        // The bound of |g″| for a crossing taken from a Newton step (LOCAL).
        let g2_max = 1.0 / (ell.b() * ell.b() / ell.a() + height) + abs(kappa);
        for _ in 0..REFINE_STEPS {
            let c = arc_coeffs(kappa, s);
            let [a, b, a1, b1, ..] = c;
            let p = V3::splat(centre).add(d.scale(a)).add(bend.scale(b));
            let tangent = d.scale(a1).add(bend.scale(b1));
            if !straight {
                for (k, st) in state.iter_mut().enumerate() {
                    if *st == Lane::Open
                        && !hit.get(k).copied().unwrap_or(true)
                        && !(abs(kappa * at(s, k)) < crate::surface::SERIES_MAX_ANGLE)
                    {
                        *st = Lane::Scalar;
                    }
                }
            }
            // Ellipsoid::reverse, one Bowring step (|h| ≤ 300 m).
            let rho2 = p.x * p.x + p.y * p.y;
            let rho = rho2.sqrt();
            let (sb, cb) = ell.bowring_start(rho2, rho, p.z);
            let (sp, cp, h) = ell.bowring_step(rho, p.z, sb, cb);
            let inv_rho = 1.0 / rho;
            let (cl, sl) = (p.x * inv_rho, p.y * inv_rho);
            let normal = V3 {
                x: cp * cl,
                y: cp * sl,
                z: sp,
            };
            let g = h - height;
            let gp = normal.dot(tangent);
            let next = s - g / gp;
            let mut landed = [false; LANES];
            let mut stepped = [false; LANES];
            for (k, ((st, stp), (hk, (lk, lnd)))) in state
                .iter_mut()
                .zip(stepped.iter_mut())
                .zip(hi.iter_mut().zip(lo.iter_mut().zip(landed.iter_mut())))
                .enumerate()
            {
                if *st != Lane::Open || hit.get(k).copied().unwrap_or(true) {
                    continue;
                }
                if !(at(rho, k) > 0.0) || !(abs(at(h, k)) <= crate::ellipsoid::ONE_STEP_MAX_H_M) {
                    *st = Lane::Scalar;
                    continue;
                }
                let (gk, sk) = (at(g, k), at(s, k));
                if abs(gk) <= HEIGHT_TOL_M {
                    *lnd = true;
                    continue;
                }
                if gk > 0.0 {
                    *lk = sk;
                } else {
                    // g(hi) ≤ 0 is now known: refine_height's deepest-point
                    // check is not needed.
                    *hk = sk;
                }
                let nk = at(next, k);
                let bracketed = at(gp, k) < 0.0 && nk > *lk && nk < *hk;
                if !(bracketed && *hk - *lk > 1e-12 * *hk) {
                    *st = Lane::Scalar;
                } else if LOCAL {
                    let step = gk / at(gp, k);
                    // |g(next)| ≤ ½ g2_max step², taken twice over; the
                    // series must hold at next as it did at s.
                    *stp = g2_max * step * step <= HEIGHT_TOL_M
                        && (straight || abs(kappa * nk) < crate::surface::SERIES_MAX_ANGLE);
                }
            }
            // A lane that stepped onto the surface ends at next, with the
            // normal carried there from s (normal_stepped) and its point and
            // tangent made at next below.
            s_hit = Lanes::select(stepped, next, Lanes::select(landed, s, s_hit));
            let normal = if LOCAL {
                let moved = normal_stepped(&ell, normal, (sp, cp, sl, cl), tangent, next - s);
                V3 {
                    x: Lanes::select(stepped, moved.x, normal.x),
                    y: Lanes::select(stepped, moved.y, normal.y),
                    z: Lanes::select(stepped, moved.z, normal.z),
                }
            } else {
                normal
            };
            for (l, st) in landed.iter_mut().zip(stepped) {
                *l |= st;
            }
            p_hit = V3 {
                x: Lanes::select(landed, p.x, p_hit.x),
                y: Lanes::select(landed, p.y, p_hit.y),
                z: Lanes::select(landed, p.z, p_hit.z),
            };
            t_hit = V3 {
                x: Lanes::select(landed, tangent.x, t_hit.x),
                y: Lanes::select(landed, tangent.y, t_hit.y),
                z: Lanes::select(landed, tangent.z, t_hit.z),
            };
            n_hit = V3 {
                x: Lanes::select(landed, normal.x, n_hit.x),
                y: Lanes::select(landed, normal.y, n_hit.y),
                z: Lanes::select(landed, normal.z, n_hit.z),
            };
            sp_hit = Lanes::select(landed, sp, sp_hit);
            cp_hit = Lanes::select(landed, cp, cp_hit);
            h_hit = Lanes::select(landed, h, h_hit);
            for (hk, l) in hit.iter_mut().zip(landed) {
                *hk |= l;
            }
            s = Lanes::select(hit, s, next);
            if state
                .iter()
                .zip(&hit)
                .all(|(st, h)| *st != Lane::Open || *h)
            {
                break;
            }
        }
        for (st, h) in state.iter_mut().zip(&hit) {
            if *st == Lane::Open && !*h {
                *st = Lane::Scalar;
            }
        }
        if !state.contains(&Lane::Open) {
            return none;
        }

        if LOCAL {
            let [a, b, a1, b1, ..] = arc_coeffs(kappa, s_hit);
            p_hit = V3::splat(centre).add(d.scale(a)).add(bend.scale(b));
            t_hit = d.scale(a1).add(bend.scale(b1));
        }

        // 5. The fix (Camera::locate_near).
        let frame = self.frame();
        let fr = frame.rotation;
        let rel = p_hit.sub(V3::splat(frame.origin));
        let enu = V3 {
            x: rel.dot_c(fr.x_axis),
            y: rel.dot_c(fr.y_axis),
            z: rel.dot_c(fr.z_axis),
        };
        let tangent = t_hit;
        let n_t = n_hit.dot(tangent);
        let [a, b, ..] = arc_coeffs(kappa, s_hit);
        let dir_up = d.dot_c(up);
        // dP = F_d δd − P′ (N·F_d δd)/(N·P′) for δd = ∂d/∂u and ∂d/∂v, side by
        // side (written out: a closure called twice is not inlined into the
        // AVX2 build).
        let (fu, fv) = if straight {
            (du.scale(a), dv.scale(a))
        } else {
            let dqu = d.scale(du.dot_c(up)).add(du.scale(dir_up));
            let dqv = d.scale(dv.dot_c(up)).add(dv.scale(dir_up));
            let dnu = dqu.sub(bend.scale(bend.dot(dqu))).scale(inv_q);
            let dnv = dqv.sub(bend.scale(bend.dot(dqv))).scale(inv_q);
            (du.scale(a).add(dnu.scale(b)), dv.scale(a).add(dnv.scale(b)))
        };
        let pu = fu.sub(tangent.scale(n_hit.dot(fu) / n_t));
        let pv = fv.sub(tangent.scale(n_hit.dot(fv) / n_t));
        let dp_dlevel = tangent.div(n_t);
        let (east, north) = (fr.x_axis, fr.y_axis);
        let ju = (pu.dot_c(east), pu.dot_c(north));
        let jv = (pv.dot_c(east), pv.dot_c(north));
        let dist = (enu.x * enu.x + enu.y * enu.y).sqrt();
        let (ae, an) = (enu.x / dist, enu.y / dist);
        let along = map(ju.0 * ae + ju.1 * an, abs) + map(jv.0 * ae + jv.1 * an, abs);
        let cross = map(-ju.0 * an + ju.1 * ae, abs) + map(-jv.0 * an + jv.1 * ae, abs);
        let range = p_hit.sub(V3::splat(centre)).length();
        let (dl_e, dl_n) = (dp_dlevel.dot_c(east), dp_dlevel.dot_c(north));
        // Made here, side by side: left to the compiler, the lane loop below
        // (no calls in it for LOCAL) would get them computed lane by lane.
        let made = [enu.x, enu.y, range, along, cross, dist, dl_e, dl_n];
        let [enu_x, enu_y, range, along, cross, dist, dl_e, dl_n] = if LOCAL {
            core::hint::black_box(made)
        } else {
            made
        };
        // A plain loop (not `array::from_fn`, whose closure is not inlined
        // into the AVX2 build of the caller).
        let mut out = none;
        for (k, (o, st)) in out.iter_mut().zip(state.iter_mut()).enumerate() {
            if *st != Lane::Open {
                continue;
            }
            if !(at(dist, k) > 0.0) {
                *st = Lane::Scalar;
                continue;
            }
            let (lat_deg, lon_deg, h_m) = if LOCAL {
                (f64::NAN, f64::NAN, f64::NAN)
            } else {
                (
                    deg(atan2(at(sp_hit, k), at(cp_hit, k))),
                    wrap_lon_deg(deg(atan2(at(p_hit.y, k), at(p_hit.x, k)))),
                    at(h_hit, k),
                )
            };
            let fix = Fix {
                lat_deg,
                lon_deg,
                h_m,
                range_m: at(range, k),
                east_m: at(enu_x, k),
                north_m: at(enu_y, k),
                footprint_along_m: at(along, k),
                footprint_cross_m: at(cross, k),
                d_east_d_level: at(dl_e, k),
                d_north_d_level: at(dl_n, k),
            };
            if fix.footprint_along_m.is_finite()
                && fix.footprint_cross_m.is_finite()
                && (LOCAL || fix.lat_deg.is_finite())
            {
                *o = Some(fix);
            } else {
                // locate_near reports this as NoConvergence; let it.
                *st = Lane::Scalar;
            }
        }
        out
    }
}

/// The surface normal at P + t Δs from the normal `n` at P, whose geodetic
/// latitude and longitude have sines and cosines `(sp, cp, sl, cl)`, for a
/// step `ds` (metres) along the unit tangent `t`, to first order:
/// dN = n̂ (t·n̂) Δs / (M + h) + ê (t·ê) Δs / (N + h) with ê = (−sin λ, cos λ, 0)
/// and n̂ = (−sin φ cos λ, −sin φ sin λ, cos φ) the east and north directions
/// and M, N the meridian and prime-vertical radii of curvature, here from
/// W = √(1 − e² sin² φ) by its series (the step is below a metre, so the
/// neglected terms are below 1e-13 rad; the height of the surface is left
/// out of the radii, a relative 1e-5 of a correction that is itself ~1e-7).
#[inline(always)]
fn normal_stepped(
    ell: &crate::Ellipsoid,
    n: V3<Lanes>,
    (sp, cp, sl, cl): (Lanes, Lanes, Lanes, Lanes),
    t: V3<Lanes>,
    ds: Lanes,
) -> V3<Lanes> {
    let e2 = ell.e2();
    let q = sp * sp * e2;
    // W ≈ 1 − q/2 − q²/8 − q³/16 (q ≤ e² < 0.0067: the next term is < 1e-11).
    let w = 1.0 - q * (0.5 + q * (0.125 + q * 0.0625));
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
        z: Lanes::splat(0.0),
    };
    let kn = north.dot(t) * inv_m * ds;
    let ke = east.dot(t) * inv_n * ds;
    n.add(north.scale(kn)).add(east.scale(ke))
}

/// [`crate::surface::Path`]'s (α, β, α′, β′, α″, β″) at arc lengths `s`:
/// the straight ray for κ = 0, else the series (lanes with |κ s| beyond
/// the series' range are sent to the scalar path by the caller).
#[inline(always)]
fn arc_coeffs(kappa: f64, s: Lanes) -> [Lanes; 6] {
    if kappa == 0.0 {
        let (zero, one) = (Lanes::splat(0.0), Lanes::splat(1.0));
        return [s, zero, one, zero, zero, zero];
    }
    crate::surface::series_coeffs(kappa, s)
}

#[cfg(test)]
#[allow(clippy::expect_used, clippy::panic, clippy::indexing_slicing)]
mod tests {
    use super::*;
    use crate::camera::{CameraConfig, SurfaceConfig};
    use crate::ellipsoid::{Ellipsoid, Geodetic};
    use crate::lens::{Distortion, Lens};
    use crate::pose::{Attitude, Pose};

    /// The common path is the path: on a strongly distorted cliff camera
    /// with refraction the pixels past each row's first two are finished
    /// side by side (sea or sky; measured: all of them; required: 99.5 %),
    /// not handed to `locate_near` — so
    /// `tests/lanes.rs`'s bit-for-bit comparison tests this code and not the
    /// fallback.
    #[test]
    fn warm_rows_stay_on_the_common_path() {
        let cam = Camera::new(&CameraConfig {
            ellipsoid: Ellipsoid::WGS84,
            lens: Lens {
                width: 320,
                height: 180,
                fx: 175.0,
                fy: 174.9,
                cx: 160.1,
                cy: 89.8,
                skew: 0.0,
                distortion: Distortion([-0.28, 0.09, 0.0006, -0.0004, -0.012, 0.0, 0.0, 0.0]),
            },
            pose: Pose {
                camera: Geodetic::new(50.7361, -1.9792, 248.0),
                attitude: Attitude::Explicit {
                    yaw_deg: 215.0,
                    pitch_deg: -4.5,
                    roll_deg: 0.3,
                },
            },
            surface: SurfaceConfig {
                height_m: Some(48.2),
                refraction: 0.13,
                ..SurfaceConfig::default()
            },
        })
        .expect("valid camera");
        let (mut common, mut sea, mut sky, mut scalar) = (0, 0, 0, 0);
        for j0 in (0..180 - LANES as u32 + 1).step_by(LANES) {
            let mut hints = [ScanHint::default(); LANES];
            let v: [f64; LANES] = core::array::from_fn(|k| f64::from(j0) + k as f64);
            for i in 0..320 {
                let u = [f64::from(i); LANES];
                let mut state = [Lane::Open; LANES];
                let mut und = [None; LANES];
                let found = cam.lanes_common::<false>(u, v, &hints, &mut state, &mut und);
                for (s, f) in state.iter().zip(found) {
                    match (s, f) {
                        (Lane::Open, Some(_)) => sea += 1,
                        (Lane::Sky, None) => sky += 1,
                        (Lane::Scalar, None) => scalar += 1,
                        other => panic!("({i}, {j0}): {other:?}"),
                    }
                }
                if i >= 2 {
                    common += state.iter().filter(|s| **s != Lane::Scalar).count();
                }
                let _ = cam.locate_lanes(u, v, &mut hints);
            }
        }
        let warm = (180 / LANES) * LANES * 318;
        assert!(sea > 0 && sky > 0, "sea {sea}, sky {sky}");
        assert!(
            common * 1000 >= warm * 995,
            "{common} of {warm} warm lanes on the common path ({scalar} handed on)"
        );
    }
}

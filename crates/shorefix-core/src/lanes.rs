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
//! The stages are the one-pixel path's own, written once over [`Real`] in
//! `crate::pipeline` (`docs/pipeline.md`); this module only keeps track
//! of which lanes are done. Every pixel is either finished here on the
//! common path — warm distortion inverse, a clear verdict from the
//! effective-radius quadratic, a height refinement that converges within
//! [`REFINE_STEPS`] Newton steps — or handed, whole, to `locate_near`
//! itself. Either way the answer is `locate_near`'s, bit for bit
//! (`tests/lanes.rs` checks every pixel of whole frames).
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
use crate::ellipsoid::ONE_STEP_MAX_H_M;
use crate::error::LocateError;
use crate::lens::{Jacobian2, Undistorted, UNDISTORT_TOL_PX};
use crate::math::{abs, Real};
use crate::pipeline::{
    arc_coeffs, arc_point, bend_direction, crossing_quadric, effective_crossing, fix_terms,
    footprint, height_step, lat_lon_deg, normal_stepped, pixel_to_distorted, ray_derivatives,
    ray_direction, straight_crossing, undistort_residual, undistort_step, undistorted_jacobian,
    Ray, SERIES_MAX_ANGLE, V3,
};
use crate::surface::{Surface, HEIGHT_TOL_M, VERTICAL_TOL};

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
    #[must_use]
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
    #[inline(always)]
    fn abs(self) -> Self {
        map(self, libm::fabs)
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

/// [`Lanes::select`] of each component.
#[inline(always)]
fn select3(take: Mask, a: V3<Lanes>, b: V3<Lanes>) -> V3<Lanes> {
    V3 {
        x: Lanes::select(take, a.x, b.x),
        y: Lanes::select(take, a.y, b.y),
        z: Lanes::select(take, a.z, b.z),
    }
}

// ---------------------------------------------------------------------------
// Masks: which lanes a condition holds in, and what became of each lane.

/// One flag a lane.
type Mask = [bool; LANES];

/// The lanes where `f` of the lane's value holds.
#[inline(always)]
fn test(a: Lanes, f: impl Fn(f64) -> bool) -> Mask {
    let mut out = [false; LANES];
    for (o, x) in out.iter_mut().zip(&a.0) {
        *o = f(*x);
    }
    out
}

/// The lanes where `f` of the two lanes' values holds.
#[inline(always)]
fn test2(a: Lanes, b: Lanes, f: impl Fn(f64, f64) -> bool) -> Mask {
    let mut out = [false; LANES];
    for (o, (x, y)) in out.iter_mut().zip(a.0.iter().zip(&b.0)) {
        *o = f(*x, *y);
    }
    out
}

#[inline(always)]
fn and(a: Mask, b: Mask) -> Mask {
    let mut out = a;
    for (o, y) in out.iter_mut().zip(&b) {
        *o &= *y;
    }
    out
}

#[inline(always)]
fn or(a: Mask, b: Mask) -> Mask {
    let mut out = a;
    for (o, y) in out.iter_mut().zip(&b) {
        *o |= *y;
    }
    out
}

#[inline(always)]
fn not(a: Mask) -> Mask {
    let mut out = a;
    for o in out.iter_mut() {
        *o = !*o;
    }
    out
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

/// The lanes still open.
#[inline(always)]
fn open(state: &[Lane; LANES]) -> Mask {
    let mut out = [false; LANES];
    for (o, st) in out.iter_mut().zip(state) {
        *o = *st == Lane::Open;
    }
    out
}

/// The open lanes where `mask` holds become `to`.
#[inline(always)]
fn mark(state: &mut [Lane; LANES], mask: Mask, to: Lane) {
    for (st, m) in state.iter_mut().zip(&mask) {
        if *st == Lane::Open && *m {
            *st = to;
        }
    }
}

/// The open lanes where `fail` holds are handed to `locate_near`.
#[inline(always)]
fn hand_on(state: &mut [Lane; LANES], fail: Mask) {
    mark(state, fail, Lane::Scalar);
}

/// The distortion inverse solved side by side: (x, y) and ∂(x, y)/∂(u, v).
struct Solved {
    x: Lanes,
    y: Lanes,
    jac: [[Lanes; 2]; 2],
}

/// The crossing found side by side.
struct Hit {
    /// Arc length, metres.
    s: Lanes,
    /// The point, ECEF metres.
    p: V3<Lanes>,
    /// The unit tangent there.
    tangent: V3<Lanes>,
    /// The surface normal there.
    normal: V3<Lanes>,
    /// sin φ, cos φ and h of the point.
    sin_lat: Lanes,
    cos_lat: Lanes,
    h: Lanes,
}

/// Per lane, the Jacobians of `j`.
#[inline(always)]
fn jacobians(j: [[Lanes; 2]; 2]) -> [Jacobian2; LANES] {
    let [[a, b], [c, d]] = j;
    let mut out = [[[0.0; 2]; 2]; LANES];
    let lanes = a.0.iter().zip(&b.0).zip(c.0.iter().zip(&d.0));
    for (o, ((a, b), (c, d))) in out.iter_mut().zip(lanes) {
        *o = [[*a, *b], [*c, *d]];
    }
    out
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
        let found = self.side_by_side::<LOCAL>(u, v, hints, &mut state, &mut und);
        let mut out = [Err(LocateError::AboveHorizon); LANES];
        let lanes = out
            .iter_mut()
            .zip(state)
            .zip(hints.iter_mut())
            .zip(found.iter().zip(&und))
            .zip(u.iter().zip(&v));
        for ((((o, s), hint), (fix, solved)), (&uk, &vk)) in lanes {
            *o = match (s, *fix, *solved) {
                (Lane::Open, Some(fix), Some(n)) => {
                    hint.push(uk, vk, Some(n));
                    Ok(fix)
                }
                (Lane::Sky, _, Some(n)) => {
                    hint.push(uk, vk, Some(n));
                    Err(LocateError::AboveHorizon)
                }
                _ => self.locate_near(uk, vk, hint),
            };
        }
        out
    }

    /// The pipeline's stages side by side, for [`Camera::locate_lanes`]
    /// (`LOCAL`: for [`Camera::locate_lanes_local`]): the fixes of the lanes
    /// left [`Lane::Open`]; `state` marks the others, and `und` gets the
    /// distortion inverse of the lanes finished here (open and sky), with
    /// which the caller moves their hints on.
    #[inline(always)]
    fn side_by_side<const LOCAL: bool>(
        &self,
        u: [f64; LANES],
        v: [f64; LANES],
        hints: &[ScanHint; LANES],
        state: &mut [Lane; LANES],
        und: &mut [Option<Undistorted>; LANES],
    ) -> [Option<Fix>; LANES] {
        let none = [None; LANES];
        let height = match *self.surface() {
            Surface::Ellipsoid { height_m } => height_m,
            Surface::Plane { .. } => {
                *state = [Lane::Scalar; LANES];
                return none;
            }
        };
        let Some(solved) = self.undistort_lanes(u, v, hints, state) else {
            return none;
        };
        // The solutions, for the hints of the lanes finished here (the
        // caller moves those on; a lane handed to locate_near is moved on
        // there, from the hint as it was).
        let jacobians = jacobians(solved.jac);
        let lanes = und
            .iter_mut()
            .zip(state.iter())
            .zip(solved.x.0.iter().zip(&solved.y.0))
            .zip(&jacobians);
        for (((n, st), (&x, &y)), &jacobian) in lanes {
            if *st == Lane::Open {
                *n = Some(Undistorted { x, y, jacobian });
            }
        }
        let Some((ray, inv_len, s, hi)) = self.crossing_start_lanes(&solved, height, state) else {
            return none;
        };
        // ∂d/∂u, ∂d/∂v, only now that some lane reaches the water.
        let (du, dv) = ray_derivatives(self.rotation(), ray.d, inv_len, solved.jac);
        let Some(hit) = self.refine_lanes::<LOCAL>(&ray, height, s, hi, state) else {
            return none;
        };
        self.fix_lanes::<LOCAL>(&ray, (du, dv), &hit, state)
    }

    /// The distortion inverse side by side ([`Lens::newton`](crate::Lens)'s
    /// steps from each hint's prediction): lanes without a warm start, past
    /// the fold, off the branch, at the model's pole or not converged within
    /// [`UNDISTORT_STEPS`] are handed on. `None` when no lane is left.
    #[inline(always)]
    fn undistort_lanes(
        &self,
        u: [f64; LANES],
        v: [f64; LANES],
        hints: &[ScanHint; LANES],
        state: &mut [Lane; LANES],
    ) -> Option<Solved> {
        let lens = self.lens();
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
        if lens.distortion.is_none() || !open(state).contains(&true) {
            *state = [Lane::Scalar; LANES];
            return None;
        }
        let (xd, yd) = pixel_to_distorted(lens, Lanes(u), Lanes(v));
        let mut x = Lanes(start.map(|s| s.0));
        let mut y = Lanes(start.map(|s| s.1));
        // Lens::newton's branch checks: a radial lens's pixel past the
        // fold's image circle, or a start off the branch, is locate_near's
        // (which says no_convergence, or starts cold).
        let branch = *self.branch();
        if lens.distortion.is_radial() {
            hand_on(state, test(xd * xd + yd * yd, |r| !(r < branch.rd2_max)));
        }
        hand_on(state, not(test2(x, y, |x, y| branch.contains(x, y))));
        let mut done = [false; LANES];
        let mut jac = [[Lanes::splat(0.0); 2]; 2];
        let affine = lens.affine_jacobian();
        for _ in 0..=UNDISTORT_STEPS {
            let r = undistort_residual(lens, x, y, xd, yd);
            let pending = and(open(state), not(done));
            let bad = test2(r.den, r.det, |den, det| den <= 0.0 || !(det > 0.0));
            hand_on(state, and(pending, bad));
            let within = test2(r.eu, r.ev, |eu, ev| {
                abs(eu) < UNDISTORT_TOL_PX && abs(ev) < UNDISTORT_TOL_PX
            });
            let converged = and(and(pending, not(bad)), within);
            done = or(done, converged);
            if converged.contains(&true) {
                let jnew = undistorted_jacobian(&r, affine);
                for (row, row_new) in jac.iter_mut().zip(jnew) {
                    for (c, c_new) in row.iter_mut().zip(row_new) {
                        *c = Lanes::select(converged, c_new, *c);
                    }
                }
            }
            if !and(open(state), not(done)).contains(&true) {
                break;
            }
            let (nx, ny) = undistort_step(&r, x, y);
            x = Lanes::select(done, x, nx);
            y = Lanes::select(done, y, ny);
            // A non-finite step, or one that leaves the branch (which ends
            // Lens::newton's run), is locate_near's.
            let on = test2(x, y, |x, y| {
                x.is_finite() && y.is_finite() && branch.contains(x, y)
            });
            hand_on(state, and(not(done), not(on)));
        }
        hand_on(state, not(done));
        open(state).contains(&true).then_some(Solved { x, y, jac })
    }

    /// The ray ([`Camera::ray_near`]) and the start of the crossing
    /// (the straight quadratic, or the effective-radius one for an arc):
    /// the ray, 1/|w| of its direction ([`ray_direction`]), the
    /// refinement's start and its upper end. Lanes that miss
    /// the surface are sky; vertical rays of a refracting camera and
    /// effective-radius verdicts too close to call are handed on. `None`
    /// when no lane is left open.
    #[inline(always)]
    fn crossing_start_lanes(
        &self,
        solved: &Solved,
        height: f64,
        state: &mut [Lane; LANES],
    ) -> Option<(Ray<Lanes>, Lanes, Lanes, Lanes)> {
        let (d, inv_len) = ray_direction(self.rotation(), solved.x, solved.y);
        let (centre, up, kappa) = (self.centre(), self.up(), self.kappa());
        let (q, q_len) = bend_direction(d, up);
        let straight = kappa == 0.0;
        if !straight {
            hand_on(state, test(q_len, |l| !(l >= VERTICAL_TOL)));
        }
        let inv_q = Lanes::splat(1.0) / q_len;
        let (bend, inv_q) = if straight {
            (V3::splat(DVec3::ZERO), Lanes::splat(0.0))
        } else {
            (q.scale(inv_q), inv_q)
        };
        let ray = Ray {
            origin: centre,
            d,
            bend,
            inv_q,
            up,
            kappa,
        };
        let quad = crossing_quadric(self.ellipsoid(), height, centre, d);
        mark(state, test(quad.qb, |b| b >= 0.0), Lane::Sky);
        let (start, hi) = if straight {
            let (root, closest, disc) = straight_crossing(&quad);
            mark(state, test(disc, |d| d < 0.0), Lane::Sky);
            (root, closest)
        } else {
            let eff = effective_crossing(&quad, kappa, centre, bend);
            let convex = test(eff.qa, |a| a > 0.0);
            let meets = and(convex, test2(eff.disc, eff.margin, |d, m| d > m));
            let misses = and(convex, test2(eff.disc, eff.margin, |d, m| d < -m));
            mark(state, misses, Lane::Sky);
            hand_on(state, not(meets));
            (eff.start, eff.far)
        };
        open(state)
            .contains(&true)
            .then_some((ray, inv_len, start, hi))
    }

    /// The height refinement (surface::refine_height) side by side:
    /// safeguarded Newton without its bisection, at most [`REFINE_STEPS`]
    /// height evaluations. A lane that would bisect, leaves the series' or
    /// the one-step reverse's range, or does not land is handed on. `None`
    /// when no lane is left open.
    #[inline(always)]
    fn refine_lanes<const LOCAL: bool>(
        &self,
        ray: &Ray<Lanes>,
        height: f64,
        start: Lanes,
        hi: Lanes,
        state: &mut [Lane; LANES],
    ) -> Option<Hit> {
        let ell = self.ellipsoid();
        let kappa = ray.kappa;
        let straight = kappa == 0.0;
        let mut lo = Lanes::splat(0.0);
        let mut hi = hi;
        let inside = test2(start, hi, |s, h| s > 0.0 && s < h);
        let mut s = Lanes::select(inside, start, hi * 0.5);
        let zero = Lanes::splat(0.0);
        let zero3 = V3::splat(DVec3::ZERO);
        let mut hit = [false; LANES];
        let mut at = Hit {
            s: zero,
            p: zero3,
            tangent: zero3,
            normal: zero3,
            sin_lat: zero,
            cos_lat: zero,
            h: zero,
        };
        // The bound of |g″| for a crossing taken from a Newton step (LOCAL).
        let g2_max = 1.0 / (ell.b() * ell.b() / ell.a() + height) + abs(kappa);
        for _ in 0..REFINE_STEPS {
            let c = arc_coeffs(kappa, s);
            let (p, tangent) = arc_point(ray, &c);
            if !straight {
                let beyond = test(s, |s| !(abs(kappa * s) < SERIES_MAX_ANGLE));
                hand_on(state, and(not(hit), beyond));
            }
            let st = height_step(ell, height, p, tangent, s);
            let pending = and(open(state), not(hit));
            let far = test2(st.rho, st.h, |rho, h| {
                !(rho > 0.0) || !(abs(h) <= ONE_STEP_MAX_H_M)
            });
            hand_on(state, and(pending, far));
            let pending = and(pending, not(far));
            let on = and(pending, test(st.g, |g| abs(g) <= HEIGHT_TOL_M));
            let moving = and(pending, not(on));
            let above = test(st.g, |g| g > 0.0);
            lo = Lanes::select(and(moving, above), s, lo);
            // g(hi) ≤ 0 is now known: refine_height's deepest-point check is
            // not needed.
            hi = Lanes::select(and(moving, not(above)), s, hi);
            let bracketed = and(
                and(test(st.gp, |g| g < 0.0), test2(st.next, lo, |n, l| n > l)),
                and(
                    test2(st.next, hi, |n, h| n < h),
                    test2(hi - lo, hi * 1e-12, |w, m| w > m),
                ),
            );
            hand_on(state, and(moving, not(bracketed)));
            // A lane that steps onto the surface (LOCAL) ends at next, with
            // the normal carried there from s (normal_stepped) and its point
            // and tangent made at next below: |g(next)| ≤ ½ g2_max step²,
            // taken twice over, and the series must hold at next as it did
            // at s.
            let stepped = if LOCAL {
                let small = test(st.g / st.gp, |step| g2_max * step * step <= HEIGHT_TOL_M);
                let series = if straight {
                    [true; LANES]
                } else {
                    test(st.next, |n| abs(kappa * n) < SERIES_MAX_ANGLE)
                };
                and(and(moving, bracketed), and(small, series))
            } else {
                [false; LANES]
            };
            at.s = Lanes::select(stepped, st.next, Lanes::select(on, s, at.s));
            let normal = if LOCAL {
                let trig = (st.sin_lat, st.cos_lat, st.sin_lon, st.cos_lon);
                let moved = normal_stepped(ell, st.normal, trig, tangent, st.next - s);
                select3(stepped, moved, st.normal)
            } else {
                st.normal
            };
            let landed = or(on, stepped);
            at.p = select3(landed, p, at.p);
            at.tangent = select3(landed, tangent, at.tangent);
            at.normal = select3(landed, normal, at.normal);
            at.sin_lat = Lanes::select(landed, st.sin_lat, at.sin_lat);
            at.cos_lat = Lanes::select(landed, st.cos_lat, at.cos_lat);
            at.h = Lanes::select(landed, st.h, at.h);
            hit = or(hit, landed);
            s = Lanes::select(hit, s, st.next);
            if !and(open(state), not(hit)).contains(&true) {
                break;
            }
        }
        hand_on(state, not(hit));
        if !open(state).contains(&true) {
            return None;
        }
        if LOCAL {
            (at.p, at.tangent) = arc_point(ray, &arc_coeffs(kappa, at.s));
        }
        Some(at)
    }

    /// The fixes of the open lanes ([`Camera::locate_near`]'s last part):
    /// the frame, footprint and sensitivity stages; a lane at the nadir or
    /// with a non-finite result is handed on.
    #[inline(always)]
    fn fix_lanes<const LOCAL: bool>(
        &self,
        ray: &Ray<Lanes>,
        (du, dv): (V3<Lanes>, V3<Lanes>),
        hit: &Hit,
        state: &mut [Lane; LANES],
    ) -> [Option<Fix>; LANES] {
        let c = arc_coeffs(ray.kappa, hit.s);
        let t = fix_terms(
            ray,
            self.frame(),
            &c,
            hit.p,
            hit.tangent,
            hit.normal,
            du,
            dv,
        );
        let (ae, an) = (t.enu.x / t.dist, t.enu.y / t.dist);
        let (along, cross) = footprint(t.ju, t.jv, ae, an);
        // Made here, side by side: left to the compiler, the lane loop below
        // (no calls in it for LOCAL) would get them computed lane by lane.
        let made = [
            t.enu.x,
            t.enu.y,
            t.range,
            along,
            cross,
            t.dist,
            t.d_level.0,
            t.d_level.1,
        ];
        let [east, north, range, along, cross, dist, dl_e, dl_n] = if LOCAL {
            core::hint::black_box(made)
        } else {
            made
        };
        // A plain loop (not `array::from_fn`, whose closure is not inlined
        // into the AVX2 build of the caller).
        let mut out = [None; LANES];
        let lanes = out
            .iter_mut()
            .zip(state.iter_mut())
            .zip(
                east.0
                    .iter()
                    .zip(&north.0)
                    .zip(range.0.iter().zip(&along.0)),
            )
            .zip(cross.0.iter().zip(&dist.0).zip(dl_e.0.iter().zip(&dl_n.0)))
            .zip(
                hit.sin_lat
                    .0
                    .iter()
                    .zip(&hit.cos_lat.0)
                    .zip(hit.p.x.0.iter().zip(&hit.p.y.0).zip(&hit.h.0)),
            );
        for (
            (((o, st), ((&e, &n), (&r, &al))), ((&cr, &di), (&de, &dn))),
            ((&sp, &cp), ((&px, &py), &h)),
        ) in lanes
        {
            if *st != Lane::Open {
                continue;
            }
            if !(di > 0.0) {
                // At the nadir locate_near takes north for the direction.
                *st = Lane::Scalar;
                continue;
            }
            let (lat_deg, lon_deg, h_m) = if LOCAL {
                (f64::NAN, f64::NAN, f64::NAN)
            } else {
                let (lat, lon) = lat_lon_deg(sp, cp, px, py);
                (lat, lon, h)
            };
            let fix = Fix {
                lat_deg,
                lon_deg,
                h_m,
                range_m: r,
                east_m: e,
                north_m: n,
                footprint_along_m: al,
                footprint_cross_m: cr,
                d_east_d_level: de,
                d_north_d_level: dn,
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
                let found = cam.side_by_side::<false>(u, v, &hints, &mut state, &mut und);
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

//! The camera as the kernel sees it: [`CameraUniform`], built in f64 from the
//! core's validated [`Camera`] and rounded to f32 once.
//!
//! **Must be kept in sync with `shaders/lut.wgsl` (`struct Camera`, `struct
//! Tile`)**: same fields, same order, every field 16 bytes (`vec4` on the WGSL
//! side; WGSL's `vec3` alignment is not to be trusted across the boundary).
//!
//! ## The local frame
//!
//! Everything is expressed in the camera's result frame, [`Camera::frame`]:
//! ENU at the frame origin O (camera latitude and longitude, surface height;
//! the frame of a fix's east/north), metres, with `rotation` Mᶠ mapping ENU → ECEF. A point is
//! p = Mᶠᵀ (P − O). The quantities the core computed are passed, only turned
//! into this frame:
//!
//! | field | from |
//! |---|---|
//! | `branch` | [`Camera::branch`]: the disc of the undistorted plane the lens is inverted on (r_f², r_d(r_f)²) |
//! | `rot_*` | Mᶠᵀ · [`Camera::rotation`] (camera → frame, columns x, y, z) |
//! | `centre` | [`Enu::to_local`](shorefix_core::Enu::to_local)([`Camera::centre`]), κ = [`Camera::kappa`] |
//! | `up` | Mᶠᵀ · [`Camera::up`] |
//! | `surf` (plane) | Mᶠᵀ n and (C − P_H)·n of [`Surface::Plane`] |
//!
//! ## The ellipsoid model as a local quadric
//!
//! The surface of ellipsoidal height H is, to 0.04 mm at H = 31 m (the
//! `ellipsoid` surface model), the quadric Q(X) = (x² + y²)/A² + z²/B² − 1 = 0 with A = a + H,
//! B = b + H. With 𝐆 = diag(A⁻², A⁻², B⁻²), X = O + Mᶠ p and g₀ = Mᶠᵀ𝐆O,
//! dividing by 2|g₀| gives a function in metres that is ≈ the height above
//! the surface near O:
//!
//! f(p) = q₀ + ĝ·p + pᵀ S p,  q₀ = (Oᵀ𝐆O − 1)/(2|g₀|),  ĝ = g₀/|g₀|,
//! S = Mᶠᵀ𝐆Mᶠ / (2|g₀|).
//!
//! Along a ray from C, f(C) = γ (the camera's height, m) and ∇f(C) = ĝ + 2 S C
//! are per-camera constants, computed here in f64; the kernel only ever forms
//! products of unit vectors with these and with kilometre-sized offsets, so
//! f32 keeps sub-millimetre digits.
//!
//! ## Latitude and longitude
//!
//! The kernel takes the point to the origin's meridian frame (ECEF turned by
//! −λ₀ about Z, origin at O) with `mer_*` = Rz(−λ₀)·Mᶠ, and solves for the
//! latitude offset from φ₀ there (see `geodetic()` in the shader), with the
//! origin's sin φ₀, cos φ₀, N₀ + h₀, M₀ + h₀ (radii of curvature of the
//! ellipsoid) and ρ₀ = |(O_x, O_y)|. Latitude and longitude of O go in as
//! f32 hi + lo pairs so λ₀ + Δλ rounds once.

use bytemuck::{Pod, Zeroable};
use shorefix_core::{Camera, DMat3, DVec3, Surface};

/// Tolerance of the kernel's distortion inverse, pixels: the residual below
/// which Newton is taken as converged (after which one more step is made).
///
/// The f64 core inverts the distortion to 1e-9 px; f32 rounding of a normalised
/// coordinate near 1 times fx ≈ 2000 px is already ≈ 2.5e-4 px, so the kernel
/// tests 4e-3 px: well above that noise floor (no spurious failures), and a
/// direction error of 0.4 % of a pixel at most — inside the 1 % of the
/// footprint that the lookup map promises.
pub const UNDISTORT_TOL_PX: f32 = 4e-3;

/// Surface-model code in `dims.z`: the ellipsoid.
pub const MODEL_ELLIPSOID: u32 = 0;
/// Surface-model code in `dims.z`: the paper's plane.
pub const MODEL_PLANE: u32 = 1;

/// The camera uniform (binding 0 of `shaders/lut.wgsl`).
///
/// Must be kept in sync with `shaders/lut.wgsl` (`struct Camera`). Units:
/// pixels for the lens, metres and the frame ENU of [`Camera::frame`] for
/// geometry (see the module docs for every field's meaning).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct CameraUniform {
    /// fx, fy, cx_hi, cy_hi (pixels).
    pub intrinsics: [f32; 4],
    /// skew, cx_lo, cy_lo (pixels), the undistortion tolerance (pixels).
    pub intrinsics2: [f32; 4],
    /// k1, k2, p1, p2 (OpenCV order).
    pub dist_a: [f32; 4],
    /// k3, k4, k5, k6.
    pub dist_b: [f32; 4],
    /// The lens's branch ([`Camera::branch`]): r_f², r_d(r_f)² (normalised,
    /// [`f32::MAX`] for an unbounded one), z, w unused.
    pub branch: [f32; 4],
    /// Camera x axis in frame ENU.
    pub rot_x: [f32; 4],
    /// Camera y axis in frame ENU.
    pub rot_y: [f32; 4],
    /// Camera z (optical) axis in frame ENU.
    pub rot_z: [f32; 4],
    /// Projection centre in frame ENU (m); w: κ (1/m).
    pub centre: [f32; 4],
    /// Geodetic up at the camera in frame ENU.
    pub up: [f32; 4],
    /// Ellipsoid: ∇f(C) and w = f(C) (m). Plane: the normal and w = the
    /// camera's height above the plane (m).
    pub surf: [f32; 4],
    /// S diagonal (1/m).
    pub s_diag: [f32; 4],
    /// S off-diagonal xy, xz, yz (1/m).
    pub s_off: [f32; 4],
    /// Row 1 of frame → meridian frame.
    pub mer_x: [f32; 4],
    /// Row 2 of frame → meridian frame.
    pub mer_y: [f32; 4],
    /// Row 3 of frame → meridian frame.
    pub mer_z: [f32; 4],
    /// sin φ₀, cos φ₀, N₀ + h₀ (m), M₀ + h₀ (m).
    pub geo_a: [f32; 4],
    /// a (m), e², ρ₀ (m), W₀ = √(1 − e² sin² φ₀).
    pub geo_b: [f32; 4],
    /// Origin latitude hi, lo, longitude hi, lo (degrees).
    pub origin_deg: [f32; 4],
    /// width, height, surface model, undistortion step limit.
    pub dims: [u32; 4],
    /// x: 1 when the lens has distortion; y: 1 when it has no tangential
    /// terms (a pixel past r_d(r_f) then has no point on the branch).
    pub flags: [u32; 4],
}

/// The tile uniform (binding 1): which pixels one dispatch covers.
///
/// Must be kept in sync with `shaders/lut.wgsl` (`struct Tile`).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Pod, Zeroable)]
pub struct TileUniform {
    /// col0, row0 (the tile's top-left pixel), cols, rows.
    pub origin: [u32; 4],
}

/// An f64 as the f32 pair (hi, lo) with hi + lo = x to ~1e-15 relative.
fn split(x: f64) -> (f32, f32) {
    let hi = x as f32;
    (hi, (x - f64::from(hi)) as f32)
}

fn v4(v: DVec3, w: f64) -> [f32; 4] {
    [v.x as f32, v.y as f32, v.z as f32, w as f32]
}

impl CameraUniform {
    /// The uniform for `camera`, from its accessors only (one source of
    /// truth: nothing the core computed is recomputed here or in the kernel).
    #[must_use]
    pub fn new(camera: &Camera) -> Self {
        let lens = camera.lens();
        let ell = camera.ellipsoid();
        let frame = camera.frame();
        let m = frame.rotation;
        let mt = m.transpose();
        let o = frame.origin;
        let origin = camera.frame_origin();

        let (cx_hi, cx_lo) = split(lens.cx);
        let (cy_hi, cy_lo) = split(lens.cy);
        let k = lens.distortion.0;
        let branch = camera.branch();
        // f32::MAX for "unbounded": every f32 r² compares below it.
        let bound = |x: f64| {
            if x < f64::from(f32::MAX) {
                x as f32
            } else {
                f32::MAX
            }
        };

        let rot = mt * camera.rotation();
        let c = frame.to_local(camera.centre());
        let up = mt * camera.up();

        let (model, surf, s) = match *camera.surface() {
            Surface::Ellipsoid { height_m } => {
                let ia2 = 1.0 / ((ell.a() + height_m) * (ell.a() + height_m));
                let ib2 = 1.0 / ((ell.b() + height_m) * (ell.b() + height_m));
                let g = DMat3::from_diagonal(DVec3::new(ia2, ia2, ib2));
                let g0 = mt * (g * o);
                let scale = 1.0 / (2.0 * g0.length());
                let q0 = (o.dot(g * o) - 1.0) * scale;
                let ghat = g0 / g0.length();
                let s = (mt * g * m) * scale;
                let gamma = q0 + ghat.dot(c) + c.dot(s * c);
                let grad_c = ghat + 2.0 * (s * c);
                (MODEL_ELLIPSOID, v4(grad_c, gamma), s)
            }
            Surface::Plane { point, normal } => {
                let height = (camera.centre() - point).dot(normal);
                (MODEL_PLANE, v4(mt * normal, height), DMat3::ZERO)
            }
        };

        // Frame → meridian frame: Rz(−λ₀) Mᶠ, λ₀ from O itself (its ECEF
        // direction; at a pole, where λ is arbitrary, the 0° meridian).
        let rho0 = o.x.hypot(o.y);
        let (cl, sl) = if rho0 > 0.0 {
            (o.x / rho0, o.y / rho0)
        } else {
            (1.0, 0.0)
        };
        let rz = DMat3::from_cols(
            DVec3::new(cl, -sl, 0.0),
            DVec3::new(sl, cl, 0.0),
            DVec3::new(0.0, 0.0, 1.0),
        );
        let mer = (rz * m).transpose(); // columns of the transpose = rows

        let (sp, cp) = origin.lat_deg.to_radians().sin_cos();
        let e2 = ell.e2();
        let w0 = (1.0 - e2 * sp * sp).sqrt();
        let n0 = ell.a() / w0;
        let m0 = ell.a() * (1.0 - e2) / (w0 * w0 * w0);
        let h0 = origin.h_m;
        let (lat_hi, lat_lo) = split(origin.lat_deg);
        let (lon_hi, lon_lo) = split(origin.lon_deg);

        Self {
            intrinsics: [lens.fx as f32, lens.fy as f32, cx_hi, cy_hi],
            intrinsics2: [lens.skew as f32, cx_lo, cy_lo, UNDISTORT_TOL_PX],
            dist_a: [k[0] as f32, k[1] as f32, k[2] as f32, k[3] as f32],
            dist_b: [k[4] as f32, k[5] as f32, k[6] as f32, k[7] as f32],
            branch: [bound(branch.r2_max), bound(branch.rd2_max), 0.0, 0.0],
            rot_x: v4(rot.x_axis, 0.0),
            rot_y: v4(rot.y_axis, 0.0),
            rot_z: v4(rot.z_axis, 0.0),
            centre: v4(c, camera.kappa()),
            up: v4(up, 0.0),
            surf,
            s_diag: [s.x_axis.x as f32, s.y_axis.y as f32, s.z_axis.z as f32, 0.0],
            s_off: [s.y_axis.x as f32, s.z_axis.x as f32, s.z_axis.y as f32, 0.0],
            mer_x: v4(mer.x_axis, 0.0),
            mer_y: v4(mer.y_axis, 0.0),
            mer_z: v4(mer.z_axis, 0.0),
            geo_a: [sp as f32, cp as f32, (n0 + h0) as f32, (m0 + h0) as f32],
            geo_b: [ell.a() as f32, e2 as f32, rho0 as f32, w0 as f32],
            origin_deg: [lat_hi, lat_lo, lon_hi, lon_lo],
            dims: [
                lens.width,
                lens.height,
                model,
                shorefix_core::lens::UNDISTORT_MAX_ITER as u32,
            ],
            flags: [
                u32::from(!lens.distortion.is_none()),
                u32::from(lens.distortion.is_radial()),
                0,
                0,
            ],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layout_is_vec4_packed() {
        // 21 fields of 16 bytes, no padding: the WGSL struct's size.
        assert_eq!(core::mem::size_of::<CameraUniform>(), 21 * 16);
        assert_eq!(core::mem::size_of::<TileUniform>(), 16);
    }

    #[test]
    fn split_keeps_the_digits() {
        let x = 179.990_000_123_4_f64;
        let (hi, lo) = split(x);
        assert!((f64::from(hi) + f64::from(lo) - x).abs() < 1e-12);
    }
}

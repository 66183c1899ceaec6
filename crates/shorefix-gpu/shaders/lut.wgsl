// shorefix lookup-map kernel: the whole `locate` pipeline for one pixel per
// invocation, written as the seven map channels (docs/map.md).
//
// Everything is f32, in a LOCAL frame: the camera's result frame (ENU at the
// camera's nadir on the water, `Camera::frame`), metres. In it every quantity
// a pixel needs is small (the camera sits a few hundred metres above the
// origin, points are kilometres away), so f32 keeps millimetres where ECEF
// f32 would keep half-metres. The host (crates/shorefix-gpu/src/uniform.rs)
// builds the uniform in f64 from the core's validated `Camera` and never asks
// the shader to re-derive what the core computed (rotation, centre, up, κ,
// frame).
//
// Pipeline per pixel (u, v) = (column, row); the functions carry the names
// of the core's stages (crates/shorefix-core/src/pipeline.rs; the table is
// docs/pipeline.md):
//  1. distortion inverse (pixel_to_distorted, distort, undistort_residual,
//     undistort_step, undistorted_jacobian): Newton on OpenCV's forward model, at most
//     `dims.w` steps, from the same starts as the core's `Lens::undistort`,
//     every iterate on the lens's branch `cam.branch` as in the core;
//  2. ray d = unit(R (x', y', 1)), R: camera → frame (columns x, y, z)
//     (ray_direction, ray_derivatives, bend_direction);
//  3. surface crossing (cross_plane, effective_crossing, arc_coeffs):
//     - ellipsoid: the quadric with semi-axes (a + H, b + H) written in the
//       local frame and scaled to metres,
//         f(p) = q₀ + ĝ·p + pᵀ S p            (f ≈ height above the surface),
//       so that along the ray every coefficient is a well-conditioned local
//       number. Straight ray: f(c + s d) = γ + B s + A s², solved with the
//       stable root. Refracted ray: the arc P(s) = c + α d + β n,
//       α = sin(κs)/κ, β = (1 − cos κs)/κ (refraction), started from the
//       effective-radius quadratic γ + B s + (A + κ Bₙ/2) s² and finished by
//       Newton on the exact f(P(s));
//     - plane: s = −H / (d·n) (paper eqs. 8–10);
//  4. geodetic latitude (lat_lon_deg) by Newton on the distance of the point from the
//     normal line at φ₀ + δ, in the meridian plane, expanded about the origin
//     so nothing large cancels; longitude λ₀ + atan2 in the origin's meridian
//     frame; both with arithmetic-only sin/cos/atan (WGSL's built-in
//     transcendentals allow 2⁻¹¹ absolute / 4096 ULP error);
//  5. range |P − C|, east/north = the point's frame coordinates, footprint
//     from the implicit derivative of the crossing (as `Camera::locate`:
//     arc_dir_derivative, crossing_derivative, footprint).
//
// A pixel with no crossing or no convergence is NaN in all seven channels.

// ---------------------------------------------------------------------------
// Must be kept in sync with crates/shorefix-gpu/src/uniform.rs (CameraUniform):
// same fields, same order, every one a vec4 (no vec3 across the boundary).
struct Camera {
    // fx, fy (pixels), cx_hi, cy_hi: the principal point split hi + lo.
    intrinsics: vec4<f32>,
    // skew (pixels), cx_lo, cy_lo, undistortion tolerance (pixels).
    intrinsics2: vec4<f32>,
    // OpenCV k1, k2, p1, p2.
    dist_a: vec4<f32>,
    // OpenCV k3, k4, k5, k6.
    dist_b: vec4<f32>,
    // The lens's branch (the core's `Camera::branch`), normalised: x = r_f²,
    // the squared radius of the undistorted disc the lens is inverted on
    // (up to its first fold or pole); y = r_d(r_f)², the squared distorted
    // radius the disc reaches; f32 max when unbounded. zw unused.
    branch: vec4<f32>,
    // Camera → frame rotation, columns: camera x, y, z in frame ENU (w unused).
    rot_x: vec4<f32>,
    rot_y: vec4<f32>,
    rot_z: vec4<f32>,
    // Projection centre C in frame ENU, metres; w: κ = k/R, 1/metres.
    centre: vec4<f32>,
    // Geodetic up at the camera in frame ENU (the refraction plane's
    // reference); w unused.
    up: vec4<f32>,
    // Ellipsoid: xyz = ∇f(C) = ĝ + 2 S C, w = γ = f(C) (metres).
    // Plane: xyz = plane normal n in frame ENU, w = (C − P_H)·n (metres).
    surf: vec4<f32>,
    // S (1/metres), symmetric: diagonal xx, yy, zz (w unused) …
    s_diag: vec4<f32>,
    // … and off-diagonal xy, xz, yz (w unused).
    s_off: vec4<f32>,
    // Frame ENU → the origin's meridian frame (ECEF turned by −λ₀ about Z),
    // rows (w unused): Δx′ toward the axis-normal, Δy′ east, Δz′ along Z.
    mer_x: vec4<f32>,
    mer_y: vec4<f32>,
    mer_z: vec4<f32>,
    // sin φ₀, cos φ₀, N₀ + h₀ (m), M₀ + h₀ (m) at the frame origin.
    geo_a: vec4<f32>,
    // a (m), e², ρ₀ = distance of the origin from the Z axis (m), W₀.
    geo_b: vec4<f32>,
    // Frame origin latitude and longitude in degrees, each split hi + lo.
    origin_deg: vec4<f32>,
    // width, height (pixels), surface model (0 ellipsoid, 1 plane),
    // undistortion Newton step limit.
    dims: vec4<u32>,
    // x: 1 when the lens has distortion, else 0; y: 1 when it has no
    // tangential terms (p1 = p2 = 0), else 0; zw unused.
    flags: vec4<u32>,
}

// Must be kept in sync with crates/shorefix-gpu/src/uniform.rs (TileUniform).
struct Tile {
    // col0, row0 (pixels): the tile's top-left pixel; cols, rows: its size.
    origin: vec4<u32>,
}

@group(0) @binding(0) var<uniform> cam: Camera;
@group(0) @binding(1) var<uniform> tile: Tile;
// Channel-planar: out[ch · cols · rows + r · cols + c], ch in map order
// lat, lon, east, north, range, footprint_along, footprint_cross. Written as
// the f32 bit patterns, so a NaN is exactly the quiet NaN the host expects.
@group(0) @binding(2) var<storage, read_write> out: array<u32>;

const PI: f32 = 3.14159265358979;
const DEG: f32 = 57.2957795130823;
// The refracted crossing: Newton steps on the exact arc after the
// effective-radius quadratic, whose root is already within millimetres (the
// terms it leaves out are O(κ²s³) and O(κ s² · s/R)); Newton is quadratic.
const ARC_NEWTON_STEPS: i32 = 3;
// The latitude: Newton steps with the fixed slope M₀ + h₀ (see lat_lon_deg()):
// each multiplies the error by |1 − (M + h)/(M₀ + h₀)| ≲ 1e-4, so from δ = 0
// three steps leave < 1e-12 of δ.
const LAT_NEWTON_STEPS: i32 = 3;
// |(up·d) d − up| below which a ray is taken as vertical and straight: there
// the bending plane is undefined, and over a camera height the arc's sag
// κ s²/2 is below 0.1 mm anyway.
const VERTICAL_TOL: f32 = 1e-4;

// ---------------------------------------------------------------------------
// Arithmetic-only transcendentals, accurate to a few f32 ULP (relative) for
// the small angles that matter here: WGSL only promises an absolute 2⁻¹¹ for
// sin/cos and 4096 ULP for atan, far too coarse for a 1e-3 rad angle.

// (sin x, 1 − cos x); the versine avoids 1 − cos cancellation for small x.
// Taylor series at |x| ≤ 0.5 (next term < 3e-11 relative), larger arguments
// are halved and rebuilt with sin 2y = 2 sin y cos y, vers 2y = 2 sin² y.
fn sin_vers(x: f32) -> vec2<f32> {
    var y = x;
    var k = 0;
    while (abs(y) > 0.5 && k < 8) {
        y = 0.5 * y;
        k = k + 1;
    }
    let y2 = y * y;
    var s = y * (1.0 - y2 / 6.0 * (1.0 - y2 / 20.0 * (1.0 - y2 / 42.0 * (1.0 - y2 / 72.0))));
    var v = 0.5 * y2 * (1.0 - y2 / 12.0 * (1.0 - y2 / 30.0 * (1.0 - y2 / 56.0 * (1.0 - y2 / 90.0))));
    for (var i = 0; i < k; i = i + 1) {
        let s2 = 2.0 * s * (1.0 - v);
        v = 2.0 * s * s;
        s = s2;
    }
    return vec2<f32>(s, v);
}

// atan z for |z| ≤ 1: two half-angle reductions z → z/(1 + √(1 + z²)) bring
// |z| ≤ tan(π/16) ≈ 0.199, where eight series terms leave < 1e-13.
fn atan_unit(z: f32) -> f32 {
    let z1 = z / (1.0 + sqrt(1.0 + z * z));
    let t = z1 / (1.0 + sqrt(1.0 + z1 * z1));
    let t2 = t * t;
    var p = 1.0 / 15.0;
    p = 1.0 / 13.0 - t2 * p;
    p = 1.0 / 11.0 - t2 * p;
    p = 1.0 / 9.0 - t2 * p;
    p = 1.0 / 7.0 - t2 * p;
    p = 1.0 / 5.0 - t2 * p;
    p = 1.0 / 3.0 - t2 * p;
    p = 1.0 - t2 * p;
    return 4.0 * t * p;
}

// atan2(y, x) in (−π, π] from tan(θ/2) = y/(r + x) = (r − x)/y, r = |(x, y)|,
// choosing the form that does not cancel.
fn atan2_precise(y: f32, x: f32) -> f32 {
    let r = sqrt(x * x + y * y);
    if (r == 0.0) {
        return 0.0;
    }
    if (x >= 0.0) {
        return 2.0 * atan_unit(y / (r + x));
    }
    let sgn = select(1.0, -1.0, y < 0.0);
    return sgn * PI - 2.0 * atan_unit(y / (r - x));
}

// ---------------------------------------------------------------------------
// The lens distortion (OpenCV projectPoints) with its Jacobian, as the core's
// `Distortion::apply`: returns (x_d, y_d, den) and J = ∂(x_d, y_d)/∂(x, y)
// (row-major in a vec4: ∂x_d/∂x, ∂x_d/∂y, ∂y_d/∂x, ∂y_d/∂y).
struct Distorted {
    pd: vec3<f32>,
    j: vec4<f32>,
}

fn distort(x: f32, y: f32) -> Distorted {
    let k1 = cam.dist_a.x;
    let k2 = cam.dist_a.y;
    let p1 = cam.dist_a.z;
    let p2 = cam.dist_a.w;
    let k3 = cam.dist_b.x;
    let k4 = cam.dist_b.y;
    let k5 = cam.dist_b.z;
    let k6 = cam.dist_b.w;
    let r2 = x * x + y * y;
    let num = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
    let den = 1.0 + r2 * (k4 + r2 * (k5 + r2 * k6));
    let q = num / den;
    let dnum = k1 + r2 * (2.0 * k2 + 3.0 * r2 * k3);
    let dden = k4 + r2 * (2.0 * k5 + 3.0 * r2 * k6);
    let dq = (dnum * den - num * dden) / (den * den);
    let xd = x * q + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x);
    let yd = y * q + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y;
    let jxy = 2.0 * x * y * dq + 2.0 * p1 * x + 2.0 * p2 * y;
    let j = vec4<f32>(
        q + 2.0 * x * x * dq + 2.0 * p1 * y + 6.0 * p2 * x,
        jxy,
        jxy,
        q + 2.0 * y * y * dq + 6.0 * p1 * y + 2.0 * p2 * x,
    );
    return Distorted(vec3<f32>(xd, yd, den), j);
}

// Undistorted normalised (x, y) and ∂(x, y)/∂(u, v) (row-major vec4), or
// ok = false (no convergence, the rational model's pole, a fold of the lens,
// no point on the lens's branch).
struct Undistorted {
    xy: vec2<f32>,
    jac: vec4<f32>,
    ok: bool,
}

// True when undistorted (x, y) is on the lens's branch (the core's
// `Branch::contains`).
fn on_branch(x: f32, y: f32) -> bool {
    return x * x + y * y < cam.branch.x;
}

// The forward model at a Newton iterate (x, y) of the distortion inverse
// for distorted (xd, yd): J (row-major), det J, the rational denominator,
// e = distort(x, y) − (xd, yd) and e in pixels, (f_x e_x + skew e_y, f_y e_y).
struct Residual {
    j: vec4<f32>,
    det: f32,
    den: f32,
    e: vec2<f32>,
    e_px: vec2<f32>,
}

fn undistort_residual(x: f32, y: f32, xd: f32, yd: f32) -> Residual {
    let fx = cam.intrinsics.x;
    let fy = cam.intrinsics.y;
    let skew = cam.intrinsics2.x;
    let f = distort(x, y);
    let j = f.j;
    let det = j.x * j.w - j.y * j.z;
    let ex = f.pd.x - xd;
    let ey = f.pd.y - yd;
    let eu = fx * ex + skew * ey;
    let ev = fy * ey;
    return Residual(j, det, f.pd.z, vec2<f32>(ex, ey), vec2<f32>(eu, ev));
}

// The Newton step J⁻¹ e (subtracted from the iterate).
fn undistort_step(r: Residual) -> vec2<f32> {
    let j = r.j;
    let dx = (j.w * r.e.x - j.y * r.e.y) / r.det;
    let dy = (-j.z * r.e.x + j.x * r.e.y) / r.det;
    return vec2<f32>(dx, dy);
}

// ∂(x, y)/∂(u, v) = J⁻¹ · a, a = ∂(x_d, y_d)/∂(u, v) (row-major vec4s).
fn undistorted_jacobian(r: Residual, a: vec4<f32>) -> vec4<f32> {
    let j = r.j;
    let det = r.det;
    let inv = vec4<f32>(j.w / det, -j.y / det, -j.z / det, j.x / det);
    return vec4<f32>(
        inv.x * a.x + inv.y * a.z,
        inv.x * a.y + inv.y * a.w,
        inv.z * a.x + inv.w * a.z,
        inv.z * a.y + inv.w * a.w,
    );
}

// Newton on the forward model from (x0, y0) for distorted (xd, yd), every
// iterate on the branch (a step off it ends the run, as in the core's
// `Lens::newton`); `a` = ∂(x_d, y_d)/∂(u, v).
fn undistort_newton(x0: f32, y0: f32, xd: f32, yd: f32, a: vec4<f32>) -> Undistorted {
    let fail = Undistorted(vec2<f32>(0.0, 0.0), a, false);
    let tol = cam.intrinsics2.w;
    var x = x0;
    var y = y0;
    for (var i = 0u; i < cam.dims.w; i = i + 1u) {
        if (!on_branch(x, y)) {
            return fail;
        }
        let r = undistort_residual(x, y, xd, yd);
        if (r.den <= 0.0 || !(r.det > 0.0)) {
            return fail;
        }
        let step = undistort_step(r);
        if (abs(r.e_px.x) < tol && abs(r.e_px.y) < tol) {
            // Converged to within `tol`: one more Newton step takes the
            // iterate down to f32 rounding (when it stays on the branch);
            // J changes negligibly over it.
            let jac = undistorted_jacobian(r, a);
            var last = vec2<f32>(x - step.x, y - step.y);
            if (!on_branch(last.x, last.y)) {
                last = vec2<f32>(x, y);
            }
            return Undistorted(last, jac, true);
        }
        x = x - step.x;
        y = y - step.y;
    }
    return fail;
}

// The radial part r_d(r) = r N(r²)/D(r²) (the core's `Distortion::radial`).
fn radial(r: f32) -> f32 {
    let s = r * r;
    let num = 1.0 + s * (cam.dist_a.x + s * (cam.dist_a.y + s * cam.dist_b.x));
    let den = 1.0 + s * (cam.dist_b.y + s * (cam.dist_b.z + s * cam.dist_b.w));
    return r * num / den;
}

// The core's `Lens::radial_start`: on a bounded branch, r in [0, r_f] with
// r_d(r) = |(x_d, y_d)| by bisection, and (x, y) = (x_d, y_d) r / r_d;
// z = 1 when found, else 0.
fn radial_start(xd: f32, yd: f32) -> vec3<f32> {
    if (!(cam.branch.x < 3.0e38)) {
        return vec3<f32>(0.0, 0.0, 0.0);
    }
    let rd = sqrt(xd * xd + yd * yd);
    var lo = 0.0;
    var hi = sqrt(cam.branch.x);
    if (!(rd < radial(hi))) {
        return vec3<f32>(0.0, 0.0, 0.0);
    }
    // f32 bisection: 160 steps take any bracket to adjacent floats.
    for (var i = 0; i < 160; i = i + 1) {
        let mid = 0.5 * (lo + hi);
        if (!(mid > lo && mid < hi)) {
            break;
        }
        if (radial(mid) < rd) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    var scale = 0.0;
    if (rd > 0.0) {
        scale = lo / rd;
    }
    return vec3<f32>(xd * scale, yd * scale, 1.0);
}

// Pixel → distorted normalised (x_d, y_d), the inverse of the intrinsics:
// y_d = (v − c_y)/f_y, x_d = (u − c_x − skew y_d)/f_x, the principal point
// in two f32 parts (hi, lo).
fn pixel_to_distorted(u: f32, v: f32) -> vec2<f32> {
    let fx = cam.intrinsics.x;
    let fy = cam.intrinsics.y;
    let skew = cam.intrinsics2.x;
    let yd = ((v - cam.intrinsics.w) - cam.intrinsics2.z) / fy;
    let xd = ((u - cam.intrinsics.z) - cam.intrinsics2.y - skew * yd) / fx;
    return vec2<f32>(xd, yd);
}

// The distortion inverse of pixel (u, v) (the core's `Lens::undistort`).
fn undistort(u: f32, v: f32) -> Undistorted {
    let fx = cam.intrinsics.x;
    let fy = cam.intrinsics.y;
    let skew = cam.intrinsics2.x;
    let pd = pixel_to_distorted(u, v);
    let xd = pd.x;
    let yd = pd.y;
    // ∂(x_d, y_d)/∂(u, v) of the affine part of K⁻¹.
    let a = vec4<f32>(1.0 / fx, -skew / (fx * fy), 0.0, 1.0 / fy);
    if (cam.flags.x == 0u) {
        return Undistorted(vec2<f32>(xd, yd), a, true);
    }
    let rd2 = xd * xd + yd * yd;
    // Past the fold's image circle a radial lens has no point on the branch.
    if (cam.flags.y == 1u && !(rd2 < cam.branch.y)) {
        return Undistorted(vec2<f32>(0.0, 0.0), a, false);
    }
    // The core's start (`Lens::undistort`), so both converge from the same
    // point: one fixed-point step of the radial polynomial,
    // x ≈ x_d / (1 + k1 r_d² + k2 r_d⁴ + k3 r_d⁶), when that factor is tame.
    let q0 = 1.0 + rd2 * (cam.dist_a.x + rd2 * (cam.dist_a.y + rd2 * cam.dist_b.x));
    var x = xd;
    var y = yd;
    if (q0 > 0.5 && q0 < 2.0) {
        x = xd / q0;
        y = yd / q0;
    }
    let first = undistort_newton(x, y, xd, yd, a);
    if (first.ok) {
        return first;
    }
    // Then, as the core does, from the radial solve.
    let start = radial_start(xd, yd);
    if (start.z == 0.0) {
        return first;
    }
    return undistort_newton(start.x, start.y, xd, yd, a);
}

// ---------------------------------------------------------------------------
// The quadric f(p) = q₀ + ĝ·p + pᵀ S p of the ellipsoid model (frame ENU, m).

fn s_mul(p: vec3<f32>) -> vec3<f32> {
    let d = cam.s_diag;
    let o = cam.s_off;
    return vec3<f32>(
        d.x * p.x + o.x * p.y + o.y * p.z,
        o.x * p.x + d.y * p.y + o.z * p.z,
        o.y * p.x + o.z * p.y + d.z * p.z,
    );
}

// ---------------------------------------------------------------------------
// Geodetic latitude/longitude (degrees) of the frame point p.
//
// In the origin's meridian frame (ρ, z) = (ρ₀ + Δρ, z₀ + Δz) with
// Δρ = Δx′ + Δy′²/(r + X) (no cancellation), the point lies on the normal at
// latitude φ = φ₀ + δ when
//   G(δ) = ρ sin φ − z cos φ − e² N sin φ cos φ = 0,
// and with ρ₀ = (N₀ + h₀) cos φ₀, z₀ = (N₀(1 − e²) + h₀) sin φ₀ this expands to
//   G = (N₀ + h₀) sin δ + Δρ sin φ − Δz cos φ − e² cos φ (N sin φ − N₀ sin φ₀),
//   N sin φ − N₀ sin φ₀ = N Δs + sin φ₀ (N − N₀),  Δs = sin φ − sin φ₀,
//   N − N₀ = a (W₀ − W)/(W W₀),  W₀ − W = e² Δs (sin φ + sin φ₀)/(W₀ + W),
// every term small or exactly scaled. G′ = M + h (the normal turns about the
// centre of meridian curvature), so Newton with the origin's M₀ + h₀
// contracts by ~|Δh|/M per step.
fn lat_lon_deg(p: vec3<f32>) -> vec2<f32> {
    let dx = dot(cam.mer_x.xyz, p);
    let dy = dot(cam.mer_y.xyz, p);
    let dz = dot(cam.mer_z.xyz, p);
    let xx = cam.geo_b.z + dx;
    let r = sqrt(xx * xx + dy * dy);
    var drho = dx + dy * dy / (r + xx);
    if (xx < 0.0) {
        // More than 90° of longitude away: the form above cancels.
        drho = r - cam.geo_b.z;
    }
    let s0 = cam.geo_a.x;
    let c0 = cam.geo_a.y;
    let nh0 = cam.geo_a.z;
    let mh0 = cam.geo_a.w;
    let a = cam.geo_b.x;
    let e2 = cam.geo_b.y;
    let w0 = cam.geo_b.w;
    var delta = 0.0;
    for (var i = 0; i < LAT_NEWTON_STEPS; i = i + 1) {
        let sv = sin_vers(delta);
        let ds = c0 * sv.x - s0 * sv.y;
        let sp = s0 + ds;
        let cp = c0 * (1.0 - sv.y) - s0 * sv.x;
        let w = sqrt(1.0 - e2 * sp * sp);
        let n = a / w;
        let dw = e2 * ds * (sp + s0) / (w0 + w);
        let dn = a * dw / (w * w0);
        let dterm = n * ds + s0 * dn;
        let g = nh0 * sv.x + drho * sp - dz * cp - e2 * cp * dterm;
        delta = delta - g / mh0;
    }
    let dlon = atan2_precise(dy, xx);
    let o = cam.origin_deg;
    let lat = o.x + (o.y + delta * DEG);
    var lon_hi = o.z;
    let lon_lo = o.w + dlon * DEG;
    // Longitudes in (−180, 180]: wrap on the hi part first, which
    // is exact, then add the small part.
    let lon0 = lon_hi + lon_lo;
    if (lon0 > 180.0) {
        lon_hi = lon_hi - 360.0;
    } else if (lon0 <= -180.0) {
        lon_hi = lon_hi + 360.0;
    }
    return vec2<f32>(lat, lon_hi + lon_lo);
}

// ---------------------------------------------------------------------------
// The ray (frame ENU, unit direction) and its derivatives.

// d = unit(R (x, y, 1)) and |R (x, y, 1)| (the core's `ray_direction`).
fn ray_direction(xy: vec2<f32>) -> vec4<f32> {
    let w = cam.rot_x.xyz * xy.x + cam.rot_y.xyz * xy.y + cam.rot_z.xyz;
    let len = length(w);
    return vec4<f32>(w / len, len);
}

struct RayDerivatives {
    du: vec3<f32>,
    dv: vec3<f32>,
}

// ∂d/∂u, ∂d/∂v from ∂(x, y)/∂(u, v) = jac: ∂unit(w) = (δw − d (d·δw)) / |w|.
fn ray_derivatives(d: vec3<f32>, len: f32, jac: vec4<f32>) -> RayDerivatives {
    let rx = cam.rot_x.xyz;
    let ry = cam.rot_y.xyz;
    let wu = rx * jac.x + ry * jac.z;
    let wv = rx * jac.y + ry * jac.w;
    return RayDerivatives((wu - d * dot(d, wu)) / len, (wv - d * dot(d, wv)) / len);
}

// The bending vector q = (up·d) d − up and |q|: the ray bends toward
// n = q/|q| (toward the earth).
fn bend_direction(d: vec3<f32>) -> vec4<f32> {
    let up = cam.up.xyz;
    let qv = dot(up, d) * d - up;
    return vec4<f32>(qv, length(qv));
}

// ---------------------------------------------------------------------------
// The crossing.

// Plane (paper eqs. 8–10): H = (C − P_H)·n, s = −H / (d·n); y = 1 when the
// ray descends toward the plane, else 0.
fn cross_plane(d: vec3<f32>) -> vec2<f32> {
    let hd = dot(d, cam.surf.xyz);
    if (!(hd < 0.0)) {
        return vec2<f32>(0.0, 0.0);
    }
    return vec2<f32>(-cam.surf.w / hd, 1.0);
}

// The near root of γ + B s + (A + κ Bₙ/2) s² (straight: κ = 0, exact;
// refracted: the effective-radius quadratic), B = `bd` < 0, A = `sdd`,
// Bₙ = `bn`; y = 1 when found, 0 when the ray misses.
fn effective_crossing(bd: f32, sdd: f32, bn: f32, kappa: f32) -> vec2<f32> {
    let gamma = cam.surf.w;
    let a2 = sdd + 0.5 * kappa * bn;
    let disc = bd * bd - 4.0 * a2 * gamma;
    if (disc < 0.0 || !(a2 > 0.0)) {
        return vec2<f32>(0.0, 0.0);
    }
    // Stable near root of a2 s² + bd s + γ = 0 (bd < 0, γ > 0).
    return vec2<f32>(2.0 * gamma / (-bd + sqrt(disc)), 1.0);
}

// The arc's (α, β, α′, β′) at arc length s: α = sin(κs)/κ,
// β = (1 − cos κs)/κ, α′ = cos κs, β′ = sin κs (κ > 0).
fn arc_coeffs(kappa: f32, s: f32) -> vec4<f32> {
    let sv = sin_vers(kappa * s);
    return vec4<f32>(sv.x / kappa, sv.y / kappa, 1.0 - sv.y, sv.x);
}

// ---------------------------------------------------------------------------
// The footprint: the implicit derivative of the crossing.

// F_d δd = α δd + β δn, δn = (δq − n (n·δq))/|q|, δq = (up·δd) d + (up·d) δd
// (straight: α δd).
fn arc_dir_derivative(
    dd: vec3<f32>,
    d: vec3<f32>,
    bend: vec3<f32>,
    qlen: f32,
    alpha: f32,
    beta: f32,
    kappa: f32,
) -> vec3<f32> {
    var f = alpha * dd;
    if (kappa > 0.0) {
        let up = cam.up.xyz;
        let dq = dot(up, dd) * d + dot(up, d) * dd;
        let dn = (dq - bend * dot(bend, dq)) / qlen;
        f = f + beta * dn;
    }
    return f;
}

// dP = F − P′ (N·F)/(N·P′), n_t = N·P′.
fn crossing_derivative(f: vec3<f32>, tangent: vec3<f32>, normal: vec3<f32>, n_t: f32) -> vec3<f32> {
    return f - tangent * (dot(normal, f) / n_t);
}

// (along, cross) = (|J_u·a| + |J_v·a|, |J_u·c| + |J_v·c|), a the horizontal
// unit vector from the nadir toward the point p (north at the nadir), c
// across it.
fn footprint(pu: vec3<f32>, pv: vec3<f32>, p: vec3<f32>) -> vec2<f32> {
    let dist = length(p.xy);
    var ae = 0.0;
    var an = 1.0;
    if (dist > 0.0) {
        ae = p.x / dist;
        an = p.y / dist;
    }
    let along = abs(pu.x * ae + pu.y * an) + abs(pv.x * ae + pv.y * an);
    let cross = abs(-pu.x * an + pu.y * ae) + abs(-pv.x * an + pv.y * ae);
    return vec2<f32>(along, cross);
}

// ---------------------------------------------------------------------------

// The canonical quiet NaN, f32 bits (WGSL has no NaN literal).
const NAN_BITS: u32 = 0x7fc00000u;

fn write_nan(base: u32, stride: u32) {
    for (var ch = 0u; ch < 7u; ch = ch + 1u) {
        out[base + ch * stride] = NAN_BITS;
    }
}

@compute @workgroup_size(8, 8, 1)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let cols = tile.origin.z;
    let rows = tile.origin.w;
    if (gid.x >= cols || gid.y >= rows) {
        return;
    }
    let stride = cols * rows;
    let base = gid.y * cols + gid.x;
    let u = f32(tile.origin.x + gid.x);
    let v = f32(tile.origin.y + gid.y);

    // 1. distortion inverse.
    let und = undistort(u, v);
    if (!und.ok) {
        write_nan(base, stride);
        return;
    }
    // 2. the ray, and ∂d/∂u, ∂d/∂v of its unit direction:
    //    ∂unit(w) = (δw − d (d·δw)) / |w|.
    let ray = ray_direction(und.xy);
    let d = ray.xyz;
    let len = ray.w;
    let dd = ray_derivatives(d, len, und.jac);
    let du = dd.du;
    let dv = dd.dv;

    let c = cam.centre.xyz;
    var kappa = cam.centre.w;
    // Bending direction n = unit((up·d) d − up), toward the earth.
    let q = bend_direction(d);
    let qv = q.xyz;
    let qlen = q.w;
    if (qlen < VERTICAL_TOL) {
        kappa = 0.0;
    }
    var bend = vec3<f32>(0.0, 0.0, 0.0);
    if (kappa > 0.0) {
        bend = qv / qlen;
    }

    // 3. the crossing: arc length s, α(s), β(s), tangent, surface normal.
    var s = 0.0;
    var alpha = 0.0;
    var beta = 0.0;
    var tangent = d;
    var normal = vec3<f32>(0.0, 0.0, 1.0);
    if (cam.dims.z == 1u) {
        let crossing = cross_plane(d);
        if (crossing.y == 0.0) {
            write_nan(base, stride);
            return;
        }
        s = crossing.x;
        alpha = s;
        normal = cam.surf.xyz;
    } else {
        let gamma = cam.surf.w;
        let bc = cam.surf.xyz;
        let sd = s_mul(d);
        let bd = dot(bc, d);
        let sdd = dot(d, sd);
        if (bd >= 0.0) {
            // Moving away from the surface from the start (the core's qb ≥ 0).
            write_nan(base, stride);
            return;
        }
        let bn = dot(bc, bend);
        // Straight: exact; refracted: the effective-radius quadratic.
        let start = effective_crossing(bd, sdd, bn, kappa);
        if (start.y == 0.0) {
            write_nan(base, stride);
            return;
        }
        s = start.x;
        alpha = s;
        if (kappa > 0.0) {
            let sn = s_mul(bend);
            let sdn = dot(d, sn);
            let snn = dot(bend, sn);
            var f = 0.0;
            for (var i = 0; i < ARC_NEWTON_STEPS; i = i + 1) {
                let ab = arc_coeffs(kappa, s);
                let al = ab.x;
                let be = ab.y;
                let a1 = ab.z;
                let b1 = ab.w;
                f = gamma + al * bd + be * bn + al * al * sdd + 2.0 * al * be * sdn + be * be * snn;
                let fp = a1 * bd + b1 * bn + 2.0 * al * a1 * sdd
                    + 2.0 * (a1 * be + al * b1) * sdn + 2.0 * be * b1 * snn;
                if (!(fp < 0.0)) {
                    break;
                }
                s = s - f / fp;
            }
            let ab = arc_coeffs(kappa, s);
            alpha = ab.x;
            beta = ab.y;
            f = gamma + alpha * bd + beta * bn + alpha * alpha * sdd
                + 2.0 * alpha * beta * sdn + beta * beta * snn;
            // Newton left the root: a ray that grazes the surface.
            if (!(s > 0.0) || !(abs(f) <= 1e-5 * gamma + 1e-4)) {
                write_nan(base, stride);
                return;
            }
            tangent = ab.z * d + ab.w * bend;
        }
        // ∇f at P = ∇f(C) + 2 S (P − C).
        normal = bc + 2.0 * s_mul(alpha * d + beta * bend);
    }
    let rel = alpha * d + beta * bend;
    let p = c + rel;

    // 5. footprint: dP = F_d δd − P′ (N·F_d δd)/(N·P′) (implicit derivative of
    //    the crossing); F_d δd = α δd + β δn, δn = (δq − n (n·δq))/|q|,
    //    δq = (up·δd) d + (up·d) δd.
    let n_t = dot(normal, tangent);
    let fdu = arc_dir_derivative(du, d, bend, qlen, alpha, beta, kappa);
    let fdv = arc_dir_derivative(dv, d, bend, qlen, alpha, beta, kappa);
    let pu = crossing_derivative(fdu, tangent, normal, n_t);
    let pv = crossing_derivative(fdv, tangent, normal, n_t);
    let fp = footprint(pu, pv, p);
    let along = fp.x;
    let cross = fp.y;

    // 4. geodetic result.
    let ll = lat_lon_deg(p);
    var range = s;
    if (kappa > 0.0) {
        range = length(rel);
    }
    var vals = array<f32, 7>(ll.x, ll.y, p.x, p.y, range, along, cross);
    for (var ch = 0u; ch < 7u; ch = ch + 1u) {
        // Not finite (NaN fails every comparison): the core's no_convergence.
        if (!(abs(vals[ch]) <= 3.4e38)) {
            write_nan(base, stride);
            return;
        }
    }
    for (var ch = 0u; ch < 7u; ch = ch + 1u) {
        out[base + ch * stride] = bitcast<u32>(vals[ch]);
    }
}

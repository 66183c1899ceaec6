//! OpenCV's `rvec`/`tvec` to and from CIRN's azimuth/tilt/swing and
//! camera position, in a CRS's frame.
//!
//! The world frame of `rvec`/`tvec` is taken as the CRS's coordinates
//! (x grid east, y grid north, z up) as a Cartesian frame, as OpenCV and
//! CIRN both take them; it is exact at the camera, where the grid axes are
//! tangent to the ellipsoid (the test compares `cv2.projectPoints` on that
//! local frame with shorefix's `project`).
//!
//! - A world point X is X_cam = R X + t in OpenCV's camera frame (x right,
//!   y down, z forward), R = Rodrigues(rvec): R = cos θ I + (1 − cos θ) k kᵀ
//!   + sin θ \[k\]ₓ, θ = |rvec|, k = rvec/θ. The camera centre is C = −Rᵀ t.
//! - CIRN's `CIRNangles2R(a, t, s)` is world → camera too, with its image
//!   axes Xc right to left and Yc bottom to top (its K has −fx, −fy) and
//!   Zc forward: R = diag(−1, −1, 1) R_cirn, whose rows are
//!   (−ca cs − sa ct ss, cs sa − ss ct ca, −ss st),
//!   (−ss ca + cs ct sa, ss sa + cs ct ca, cs st),
//!   (st sa, st ca, −ct).
//! - So from R_cirn: tilt t = acos(−R₃₃), azimuth a = atan2(R₃₁, R₃₂),
//!   swing s = atan2(−R₁₃, R₂₃); at nadir (sin t = 0) only a − s is
//!   defined, R₁₂ = sin(a − s), R₁₁ = −cos(a − s): s = 0 is taken, and at
//!   zenith a + s the same way.

use shorefix_interop::{CirnExtrinsics, OpenCvPose};

type M3 = [[f64; 3]; 3];

/// Rodrigues: the rotation matrix of a rotation vector (radians).
fn rodrigues(r: [f64; 3]) -> M3 {
    let theta = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
    if theta == 0.0 {
        return [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    }
    let k = [r[0] / theta, r[1] / theta, r[2] / theta];
    let (s, c) = theta.sin_cos();
    let v = 1.0 - c;
    [
        [
            c + v * k[0] * k[0],
            v * k[0] * k[1] - s * k[2],
            v * k[0] * k[2] + s * k[1],
        ],
        [
            v * k[1] * k[0] + s * k[2],
            c + v * k[1] * k[1],
            v * k[1] * k[2] - s * k[0],
        ],
        [
            v * k[2] * k[0] - s * k[1],
            v * k[2] * k[1] + s * k[0],
            c + v * k[2] * k[2],
        ],
    ]
}

/// The rotation vector of a rotation matrix, through its unit quaternion
/// (Shepperd's choice of the largest component, stable near θ = π).
fn rotation_vector(m: &M3) -> [f64; 3] {
    let tr = m[0][0] + m[1][1] + m[2][2];
    let (w, x, y, z);
    if tr >= m[0][0].max(m[1][1]).max(m[2][2]) {
        let s = (1.0 + tr).sqrt() * 2.0;
        w = s / 4.0;
        x = (m[2][1] - m[1][2]) / s;
        y = (m[0][2] - m[2][0]) / s;
        z = (m[1][0] - m[0][1]) / s;
    } else if m[0][0] >= m[1][1] && m[0][0] >= m[2][2] {
        let s = (1.0 + m[0][0] - m[1][1] - m[2][2]).sqrt() * 2.0;
        w = (m[2][1] - m[1][2]) / s;
        x = s / 4.0;
        y = (m[0][1] + m[1][0]) / s;
        z = (m[0][2] + m[2][0]) / s;
    } else if m[1][1] >= m[2][2] {
        let s = (1.0 + m[1][1] - m[0][0] - m[2][2]).sqrt() * 2.0;
        w = (m[0][2] - m[2][0]) / s;
        x = (m[0][1] + m[1][0]) / s;
        y = s / 4.0;
        z = (m[1][2] + m[2][1]) / s;
    } else {
        let s = (1.0 + m[2][2] - m[0][0] - m[1][1]).sqrt() * 2.0;
        w = (m[1][0] - m[0][1]) / s;
        x = (m[0][2] + m[2][0]) / s;
        y = (m[1][2] + m[2][1]) / s;
        z = s / 4.0;
    }
    // q and −q are the same rotation: w ≥ 0 gives θ in [0, π].
    let (w, x, y, z) = if w < 0.0 {
        (-w, -x, -y, -z)
    } else {
        (w, x, y, z)
    };
    let n = (x * x + y * y + z * z).sqrt();
    if n == 0.0 {
        return [0.0; 3];
    }
    let theta = 2.0 * n.atan2(w);
    [theta * x / n, theta * y / n, theta * z / n]
}

/// CIRN's R (world → camera, its axes) from azimuth, tilt, swing (radians).
fn cirn_r(a: f64, t: f64, s: f64) -> M3 {
    let (sa, ca) = a.sin_cos();
    let (st, ct) = t.sin_cos();
    let (ss, cs) = s.sin_cos();
    [
        [-ca * cs - sa * ct * ss, cs * sa - ss * ct * ca, -ss * st],
        [-ss * ca + cs * ct * sa, ss * sa + cs * ct * ca, cs * st],
        [st * sa, st * ca, -ct],
    ]
}

/// OpenCV's pose as CIRN extrinsics in the same frame (radians).
#[must_use]
pub fn to_cirn(p: &OpenCvPose) -> CirnExtrinsics {
    let r = rodrigues(p.rvec);
    let t = p.tvec;
    // C = −Rᵀ t.
    let c: Vec<f64> = (0..3)
        .map(|j| -(r[0][j] * t[0] + r[1][j] * t[1] + r[2][j] * t[2]))
        .collect();
    // R_cirn = diag(−1, −1, 1) R.
    let rc = [
        [-r[0][0], -r[0][1], -r[0][2]],
        [-r[1][0], -r[1][1], -r[1][2]],
        r[2],
    ];
    let tilt = (-rc[2][2]).clamp(-1.0, 1.0).acos();
    let st = (rc[2][0] * rc[2][0] + rc[2][1] * rc[2][1]).sqrt();
    let (azimuth, swing) = if st > 1e-12 {
        (rc[2][0].atan2(rc[2][1]), (-rc[0][2]).atan2(rc[1][2]))
    } else {
        // Nadir (R₃₃ = −1): a − s; zenith: a + s; s = 0 either way.
        (rc[0][1].atan2(-rc[0][0]), 0.0)
    };
    CirnExtrinsics {
        x: c[0],
        y: c[1],
        z: c[2],
        azimuth: azimuth.rem_euclid(std::f64::consts::TAU),
        tilt,
        swing,
    }
}

/// CIRN extrinsics as OpenCV's pose in the same frame.
#[must_use]
pub fn from_cirn(e: &CirnExtrinsics) -> OpenCvPose {
    let rc = cirn_r(e.azimuth, e.tilt, e.swing);
    let r = [
        [-rc[0][0], -rc[0][1], -rc[0][2]],
        [-rc[1][0], -rc[1][1], -rc[1][2]],
        rc[2],
    ];
    let c = [e.x, e.y, e.z];
    let t = [0, 1, 2].map(|i| -(r[i][0] * c[0] + r[i][1] * c[1] + r[i][2] * c[2]));
    OpenCvPose {
        rvec: rotation_vector(&r),
        tvec: t,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// CIRN → OpenCV → CIRN returns the angles and the position, across
    /// azimuths, tilts (nadir to zenith) and swings.
    #[test]
    fn cirn_opencv_cirn_returns() {
        for a in [0.0_f64, 0.3, 1.3, 3.0, 4.7, 6.2] {
            for t in [0.2_f64, 1.0, 1.2566, 1.57, 2.0, 3.0] {
                for s in [-2.0_f64, -0.0125, 0.0, 0.5, 3.0] {
                    let e = CirnExtrinsics {
                        x: 901_951.25,
                        y: 274_020.5,
                        z: 6.35,
                        azimuth: a,
                        tilt: t,
                        swing: s,
                    };
                    let back = to_cirn(&from_cirn(&e));
                    for (name, got, want, tol) in [
                        ("azimuth", back.azimuth, a, 1e-12),
                        ("tilt", back.tilt, t, 1e-12),
                        ("swing", back.swing, s, 1e-12),
                        ("x", back.x, e.x, 1e-8),
                        ("y", back.y, e.y, 1e-8),
                        ("z", back.z, e.z, 1e-8),
                    ] {
                        // Angles modulo a turn; x, y, z as they are.
                        let tau = std::f64::consts::TAU;
                        let d = if name.len() > 1 {
                            (got - want + tau / 2.0).rem_euclid(tau) - tau / 2.0
                        } else {
                            got - want
                        };
                        assert!(d.abs() <= tol, "{a} {t} {s}: {name} {got} vs {want}");
                    }
                }
            }
        }
    }

    /// Rodrigues and its inverse agree, also near θ = π.
    #[test]
    fn rotation_vectors_return() {
        for r in [
            [0.1, -0.2, 0.3],
            [3.1, 0.05, -0.1],
            [0.0, 0.0, 3.1],
            [-1.0, 2.0, 0.5],
        ] {
            let back = rotation_vector(&rodrigues(r));
            for i in 0..3 {
                assert!((back[i] - r[i]).abs() < 1e-12, "{r:?} -> {back:?}");
            }
        }
    }
}

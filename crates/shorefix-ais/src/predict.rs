//! A ship's waterline point in the image, with its covariance.
//!
//! ## Model
//!
//! The ship's point P (the [`ShipState`], at the water's height h_w) is
//! projected with [`Camera::project`] to p = (u, v). Its pixel covariance is
//!
//! P_p = J_g Σ_g J_gᵀ + Σ_k ∂p/∂q_k ∂p/∂q_kᵀ σ_k² + σ_px² I,
//!
//! - J_g = ∂p/∂(east, north) = J_P [ê n̂], with J_P = ∂p/∂P the 2 × 3
//!   Jacobian of the projection at P (ECEF) and ê, n̂ P's east and north;
//! - Σ_g = (σ_ais² + σ_m²) I: the AIS position σ (metres, each axis) and the
//!   motion model's σ_m = ½ a_σ τ (metres) with τ = [`ShipState::growth_s2`]
//!   (τ₀τ₁ between reports, Δt² when dead-reckoned) and a_σ
//!   [`ACCEL_SIGMA_M_S2`], an unmodelled acceleration (a turn of 1°/s at
//!   6 m/s is 0.1 m/s²): 45 m after 30 s of dead reckoning, up to 11 m
//!   midway between reports 30 s apart;
//! - q_k the camera file's `[uncertainty]` inputs, independent: for yaw,
//!   pitch and roll (degrees) ∂p/∂q = J_P M (P − C), M = (R R_qᵀ − I)/δ,
//!   R_q the camera's rotation rebuilt once with the angle moved by the
//!   core's step δ ([`shorefix_core::uncertainty::STEP_DEG`]): turning the
//!   camera is turning the point the other way about its centre C; for the
//!   camera's height −J_P û_C (the camera up by 1 m is the point down by
//!   1 m along the camera's up); for the water level J_P û_P (P's up);
//! - σ_px the detection's pixel σ, in u and v independently.
//!
//! J_P is analytic: with x_c = Rᵀ(P − C) (R camera → ECEF), x = x_c/z_c,
//! y = y_c/z_c, the lens's ∂(x_d, y_d)/∂(x, y) ([`shorefix_core::Distortion::apply`])
//! and K = [[f_x, s], [0, f_y]]: J_P = K J_d (1/z_c)[[1, 0, −x], [0, 1, −y]] Rᵀ.
//! It leaves out how refraction's tilt of the ray (κ|P − C|/2, 2e-5 rad at
//! 2 km) changes with P: a relative error of that size. The Monte Carlo of
//! `tests/covariance.rs` checks the whole against projections of perturbed
//! points through perturbed cameras.
//!
//! A detection d is then at the Mahalanobis distance
//! m = √((d − p)ᵀ P_p⁻¹ (d − p)).

use shorefix_core::uncertainty::STEP_DEG;
use shorefix_core::{calibrate::explicit_angles, Attitude, Camera, DMat3, DVec3, Geodetic, Sigmas};

use crate::track::ShipState;

/// σ of the unmodelled acceleration of a ship, m/s².
pub const ACCEL_SIGMA_M_S2: f64 = 0.1;

/// What the projection of ships needs: the camera, the point moves that
/// stand for each moved camera input, and the σ.
#[derive(Clone, Debug)]
pub struct Predictor {
    camera: Camera,
    /// Rᵀ: ECEF → camera.
    rot_t: DMat3,
    /// (M, σ) of yaw, pitch, roll with σ > 0 (see the module's model).
    angles: Vec<(DMat3, f64)>,
    sigma_camera_h: f64,
    sigma_water: f64,
    ais_sigma_m: f64,
    px_sigma: f64,
}

/// A ship in the image.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Predicted {
    /// The ship's state it came from.
    pub ship: ShipState,
    /// Column, pixels.
    pub u: f64,
    /// Row, pixels.
    pub v: f64,
    /// The inverse of P_p (see the module's model), 1/pixel²:
    /// `[s_uu, s_uv, s_vv]`.
    pub inv_cov: [f64; 3],
}

impl Predicted {
    /// The squared Mahalanobis distance of pixel (u, v) from the ship.
    #[must_use]
    pub fn distance2(&self, u: f64, v: f64) -> f64 {
        let (du, dv) = (u - self.u, v - self.v);
        let [a, b, c] = self.inv_cov;
        du * (a * du + b * dv) + dv * (b * du + c * dv)
    }
}

impl Predictor {
    /// A predictor for `camera` with its `[uncertainty]` σ (`sigmas.px` is
    /// not used: the detections' σ is `px_sigma`), the AIS position σ
    /// `ais_sigma_m` (metres) and the detections' pixel σ `px_sigma`. The σ
    /// must be finite and ≥ 0 (`px_sigma` > 0); `Err` names the one that is
    /// not.
    pub fn new(
        camera: &Camera,
        sigmas: &Sigmas,
        ais_sigma_m: f64,
        px_sigma: f64,
    ) -> Result<Self, String> {
        sigmas.validate().map_err(|e| e.to_string())?;
        if !(ais_sigma_m.is_finite() && ais_sigma_m >= 0.0) {
            return Err(format!(
                "--ais-sigma must be finite and >= 0, got {ais_sigma_m}"
            ));
        }
        if !(px_sigma.is_finite() && px_sigma > 0.0) {
            return Err(format!("--px-sigma must be finite and > 0, got {px_sigma}"));
        }
        let a = explicit_angles(camera);
        let mut base = *camera.config();
        base.surface.height_m = Some(camera.surface_height());
        let r = camera.rotation();
        let mut angles = Vec::new();
        for (sigma, d) in [
            (sigmas.yaw_deg, [STEP_DEG, 0.0, 0.0]),
            (sigmas.pitch_deg, [0.0, STEP_DEG, 0.0]),
            (sigmas.roll_deg, [0.0, 0.0, STEP_DEG]),
        ] {
            if sigma > 0.0 {
                let mut c = base;
                c.pose.attitude = Attitude::Explicit {
                    yaw_deg: (a.yaw_deg + d[0]).rem_euclid(360.0),
                    pitch_deg: a.pitch_deg + d[1],
                    roll_deg: a.roll_deg + d[2],
                };
                let moved = Camera::new(&c).map_err(|e| e.to_string())?;
                let m = (r * moved.rotation().transpose() - DMat3::IDENTITY) * (1.0 / STEP_DEG);
                angles.push((m, sigma));
            }
        }
        Ok(Self {
            camera: *camera,
            rot_t: r.transpose(),
            angles,
            sigma_camera_h: sigmas.camera_h_m,
            sigma_water: sigmas.water_m,
            ais_sigma_m,
            px_sigma,
        })
    }

    /// The camera.
    #[must_use]
    pub fn camera(&self) -> &Camera {
        &self.camera
    }

    /// The ship in the image with its covariance; `None` when its point
    /// does not project into the image (outside it, behind the camera).
    #[must_use]
    pub fn predict(&self, ship: &ShipState) -> Option<Predicted> {
        let cam = &self.camera;
        let h = cam.surface_height();
        let p = cam.project(ship.lat_deg, ship.lon_deg, h).ok()?;
        let (sp, cp) = ship.lat_deg.to_radians().sin_cos();
        let (sl, cl) = ship.lon_deg.to_radians().sin_cos();
        let east = DVec3::new(-sl, cl, 0.0);
        let north = DVec3::new(-sp * cl, -sp * sl, cp);
        let up = DVec3::new(cp * cl, cp * sl, sp);
        let rel = cam
            .ellipsoid()
            .to_ecef(Geodetic::new(ship.lat_deg, ship.lon_deg, h))
            - cam.centre();
        let xc = self.rot_t * rel;
        if !(xc.z > 0.0) {
            return None;
        }
        let (x, y) = (xc.x / xc.z, xc.y / xc.z);
        let lens = cam.lens();
        let (_, jd, _) = lens.distortion.apply(x, y);
        // K J_d, then the perspective division: rows of ∂p/∂x_c.
        let k = [
            [
                lens.fx * jd[0][0] + lens.skew * jd[1][0],
                lens.fx * jd[0][1] + lens.skew * jd[1][1],
            ],
            [lens.fy * jd[1][0], lens.fy * jd[1][1]],
        ];
        let iz = 1.0 / xc.z;
        let row = |r: [f64; 2]| {
            self.rot_t.transpose() * DVec3::new(r[0] * iz, r[1] * iz, -(r[0] * x + r[1] * y) * iz)
        };
        // J_P's rows as ECEF vectors: ∂u/∂P, ∂v/∂P.
        let (ju, jv) = (row(k[0]), row(k[1]));
        let d = |w: DVec3| [ju.dot(w), jv.dot(w)];
        let motion = 0.5 * ACCEL_SIGMA_M_S2 * ship.growth_s2;
        let sg2 = self.ais_sigma_m * self.ais_sigma_m + motion * motion;
        let mut cov = [0.0; 3];
        let mut add = |j: [f64; 2], s2: f64| {
            cov[0] += j[0] * j[0] * s2;
            cov[1] += j[0] * j[1] * s2;
            cov[2] += j[1] * j[1] * s2;
        };
        add(d(east), sg2);
        add(d(north), sg2);
        for (m, sigma) in &self.angles {
            add(d(*m * rel), sigma * sigma);
        }
        if self.sigma_camera_h > 0.0 {
            add(d(-cam.up()), self.sigma_camera_h * self.sigma_camera_h);
        }
        if self.sigma_water > 0.0 {
            add(d(up), self.sigma_water * self.sigma_water);
        }
        let s2 = self.px_sigma * self.px_sigma;
        let (a, b, c) = (cov[0] + s2, cov[1], cov[2] + s2);
        let det = a * c - b * b;
        if !(det > 0.0 && det.is_finite()) {
            return None;
        }
        Some(Predicted {
            ship: *ship,
            u: p.u,
            v: p.v,
            inv_cov: [c / det, -b / det, a / det],
        })
    }
}

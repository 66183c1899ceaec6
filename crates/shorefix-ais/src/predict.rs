//! A ship's waterline point in the image, with its covariance.
//!
//! ## Model
//!
//! The ship's point P (the [`ShipState`], at the water's height h_w) is
//! projected with [`Camera::project`] to p = (u, v). Its pixel covariance is
//!
//! P_p = J_g Σ_g J_gᵀ + Σ_k ∂p/∂q_k ∂p/∂q_kᵀ σ_k² + σ_px² I,
//!
//! - J_g = ∂p/∂(east, north), the 2 × 2 Jacobian of the projection in the
//!   point's local ENU frame, by forward differences of [`STEP_GROUND_M`];
//! - Σ_g = (σ_ais² + σ_m²) I: the AIS position σ (metres, each axis) and the
//!   motion model's σ_m = ½ a_σ τ (metres) with τ = [`ShipState::growth_s2`]
//!   (τ₀τ₁ between reports, Δt² when dead-reckoned) and a_σ
//!   [`ACCEL_SIGMA_M_S2`], an unmodelled acceleration (a turn of 1°/s at
//!   6 m/s is 0.1 m/s²): 45 m after 30 s of dead reckoning, up to 11 m
//!   midway between reports 30 s apart;
//! - q_k the camera file's `[uncertainty]` inputs — yaw, pitch, roll
//!   (degrees), the camera's height and the water level (metres) —,
//!   independent, by forward differences of the core's steps
//!   ([`shorefix_core::uncertainty::STEP_DEG`], `STEP_M`) through cameras
//!   rebuilt once with the input moved (the water level moves P);
//! - σ_px the detection's pixel σ, in u and v independently.
//!
//! A detection d is then at the Mahalanobis distance
//! m = √((d − p)ᵀ P_p⁻¹ (d − p)).

use shorefix_core::uncertainty::{STEP_DEG, STEP_M};
use shorefix_core::{calibrate::explicit_angles, Attitude, Camera, ConfigError, Sigmas};

use crate::track::{move_en, ShipState};

/// The forward-difference step of J_g, metres.
pub const STEP_GROUND_M: f64 = 0.5;
/// σ of the unmodelled acceleration of a ship, m/s².
pub const ACCEL_SIGMA_M_S2: f64 = 0.1;

/// What the projection of ships needs: the camera, cameras with each input
/// moved by its step, and the σ.
#[derive(Clone, Debug)]
pub struct Predictor {
    camera: Camera,
    /// (camera with one input moved, σ / step).
    moved: Vec<(Camera, f64)>,
    /// σ_water / STEP_M, 0 when σ_water = 0.
    water_scale: f64,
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
        let build = |dy: f64, dp: f64, dr: f64, dh: f64| -> Result<Camera, ConfigError> {
            let mut c = base;
            c.pose.attitude = Attitude::Explicit {
                yaw_deg: (a.yaw_deg + dy).rem_euclid(360.0),
                pitch_deg: a.pitch_deg + dp,
                roll_deg: a.roll_deg + dr,
            };
            c.pose.camera.h_m += dh;
            Camera::new(&c)
        };
        let mut moved = Vec::new();
        for (sigma, step, d) in [
            (sigmas.yaw_deg, STEP_DEG, [STEP_DEG, 0.0, 0.0, 0.0]),
            (sigmas.pitch_deg, STEP_DEG, [0.0, STEP_DEG, 0.0, 0.0]),
            (sigmas.roll_deg, STEP_DEG, [0.0, 0.0, STEP_DEG, 0.0]),
            (sigmas.camera_h_m, STEP_M, [0.0, 0.0, 0.0, STEP_M]),
        ] {
            if sigma > 0.0 {
                let [dy, dp, dr, dh] = d;
                let cam = build(dy, dp, dr, dh).map_err(|e| e.to_string())?;
                moved.push((cam, sigma / step));
            }
        }
        Ok(Self {
            camera: *camera,
            moved,
            water_scale: sigmas.water_m / STEP_M,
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
        // J_g by forward differences through the point's ENU frame.
        let ell = cam.ellipsoid();
        let col = |de: f64, dn: f64| -> Option<[f64; 2]> {
            let g = move_en(ell, ship.lat_deg, ship.lon_deg, de, dn);
            let q = match cam.project(g.lat_deg, g.lon_deg, h) {
                Ok(q) => (q.u, q.v),
                Err(shorefix_core::ProjectError::OutsideImage { u, v }) => (u, v),
                Err(_) => return None,
            };
            Some([(q.0 - p.u) / STEP_GROUND_M, (q.1 - p.v) / STEP_GROUND_M])
        };
        let je = col(STEP_GROUND_M, 0.0)?;
        let jn = col(0.0, STEP_GROUND_M)?;
        let motion = 0.5 * ACCEL_SIGMA_M_S2 * ship.growth_s2;
        let sg2 = self.ais_sigma_m * self.ais_sigma_m + motion * motion;
        let mut cov = [0.0; 3];
        let mut add = |d: [f64; 2], s2: f64| {
            cov[0] += d[0] * d[0] * s2;
            cov[1] += d[0] * d[1] * s2;
            cov[2] += d[1] * d[1] * s2;
        };
        add(je, sg2);
        add(jn, sg2);
        let diff = |q: Result<shorefix_core::Pixel, shorefix_core::ProjectError>, scale: f64| {
            let (u, v) = match q {
                Ok(q) => (q.u, q.v),
                Err(shorefix_core::ProjectError::OutsideImage { u, v }) => (u, v),
                Err(_) => return None,
            };
            Some([(u - p.u) * scale, (v - p.v) * scale])
        };
        for (c, scale) in &self.moved {
            add(diff(c.project(ship.lat_deg, ship.lon_deg, h), *scale)?, 1.0);
        }
        if self.water_scale > 0.0 {
            let q = cam.project(ship.lat_deg, ship.lon_deg, h + STEP_M);
            add(diff(q, self.water_scale)?, 1.0);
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

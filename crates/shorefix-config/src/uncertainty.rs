//! The camera file's optional `[uncertainty]` table: the 1σ of the inputs of
//! a fix, which `shorefix locate` propagates into `sigma_along`/`sigma_cross`
//! ([`shorefix_core::uncertainty`]).
//!
//! ```toml
//! [uncertainty]          # optional; every key optional, default 0 (exact)
//! sigma_px = 0.5         # the pixel, in u and in v (pixels)
//! sigma_yaw = 0.02       # attitude, degrees
//! sigma_pitch = 0.01
//! sigma_roll = 0.02
//! sigma_camera_h = 0.3   # camera height, metres
//! sigma_water = 0.1      # water level, metres
//! ```
//!
//! Unknown keys are errors, like everywhere in the file.

use serde::Deserialize;
use shorefix_core::Sigmas;

use crate::{toml_error, FileError};

/// The `[uncertainty]` table as written.
#[derive(Deserialize, Debug, Clone, Copy, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub(crate) struct UncertaintyT {
    sigma_px: Option<f64>,
    sigma_yaw: Option<f64>,
    sigma_pitch: Option<f64>,
    sigma_roll: Option<f64>,
    sigma_camera_h: Option<f64>,
    sigma_water: Option<f64>,
}

impl UncertaintyT {
    fn sigmas(&self) -> Sigmas {
        Sigmas {
            px: self.sigma_px.unwrap_or(0.0),
            yaw_deg: self.sigma_yaw.unwrap_or(0.0),
            pitch_deg: self.sigma_pitch.unwrap_or(0.0),
            roll_deg: self.sigma_roll.unwrap_or(0.0),
            camera_h_m: self.sigma_camera_h.unwrap_or(0.0),
            water_m: self.sigma_water.unwrap_or(0.0),
        }
    }
}

/// Only the `[uncertainty]` table; the rest of the file is checked by [`crate::parse`].
#[derive(Deserialize)]
struct Only {
    uncertainty: Option<UncertaintyT>,
}

/// The `[uncertainty]` table of camera-file text, validated (finite, ≥ 0;
/// errors name the key, `uncertainty.sigma_px: …`); `None` when the file has
/// none. Keys left out are 0.
pub fn uncertainty(text: &str) -> Result<Option<Sigmas>, FileError> {
    let only: Only = toml::from_str(text).map_err(|e| toml_error(text, &e, ""))?;
    let Some(t) = only.uncertainty else {
        return Ok(None);
    };
    let s = t.sigmas();
    s.validate().map_err(|e| FileError(e.to_string()))?;
    Ok(Some(s))
}

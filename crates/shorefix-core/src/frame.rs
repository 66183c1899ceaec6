//! Topocentric east-north-up frames (paper eqs. 3–5, 7).

use glam::{DMat3, DVec3};

use crate::ellipsoid::{Ellipsoid, Geodetic};
use crate::math::{rad, sin_cos};

/// Which "up" a topocentric frame uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Normal {
    /// The ellipsoid normal at the point (geodetic latitude φ). The default.
    #[default]
    Geodetic,
    /// The paper's radial normal, from the geocentric latitude ψ of the point's
    /// ECEF position, height included (paper eqs. 3–5 with ψ from eq. 7).
    Geocentric,
}

/// A topocentric frame: an ECEF origin and the unit east, north, up axes in
/// ECEF. `rotation` maps ENU components to ECEF: v_ecef = rotation · v_enu,
/// its columns are east (eq. 3), north (eq. 4) and up (eq. 5).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Enu {
    /// Origin, ECEF metres.
    pub origin: DVec3,
    /// Columns: east, north, up (ECEF unit vectors).
    pub rotation: DMat3,
}

impl Enu {
    /// The frame at geodetic position `at` with the chosen normal.
    ///
    /// With latitude θ (= φ for [`Normal::Geodetic`], ψ for [`Normal::Geocentric`]):
    /// e₁ = (−sin λ, cos λ, 0) (eq. 3), e₂ = (−sin θ cos λ, −sin θ sin λ, cos θ) (eq. 4),
    /// e₃ = (cos θ cos λ, cos θ sin λ, sin θ) (eq. 5).
    #[must_use]
    pub fn new(ellipsoid: &Ellipsoid, at: Geodetic, normal: Normal) -> Self {
        let origin = ellipsoid.to_ecef(at);
        let theta = match normal {
            Normal::Geodetic => rad(at.lat_deg),
            Normal::Geocentric => Ellipsoid::geocentric_latitude(origin),
        };
        Self {
            origin,
            rotation: enu_rotation(theta, rad(at.lon_deg)),
        }
    }

    /// Unit east axis, ECEF.
    #[must_use]
    pub fn east(&self) -> DVec3 {
        self.rotation.x_axis
    }
    /// Unit north axis, ECEF.
    #[must_use]
    pub fn north(&self) -> DVec3 {
        self.rotation.y_axis
    }
    /// Unit up axis, ECEF.
    #[must_use]
    pub fn up(&self) -> DVec3 {
        self.rotation.z_axis
    }

    /// ECEF point → (east, north, up) metres in this frame.
    #[must_use]
    pub fn to_local(&self, p: DVec3) -> DVec3 {
        crate::pipeline::to_frame(self, p.into()).into()
    }

    /// (east, north, up) metres in this frame → ECEF point.
    #[must_use]
    pub fn to_ecef(&self, enu: DVec3) -> DVec3 {
        self.origin + self.rotation * enu
    }
}

/// The ENU → ECEF rotation at latitude `theta`, longitude `lon` (radians),
/// paper eqs. 3–5 as columns.
#[must_use]
pub fn enu_rotation(theta: f64, lon: f64) -> DMat3 {
    let (st, ct) = sin_cos(theta);
    let (sl, cl) = sin_cos(lon);
    DMat3::from_cols(
        DVec3::new(-sl, cl, 0.0),
        DVec3::new(-st * cl, -st * sl, ct),
        DVec3::new(ct * cl, ct * sl, st),
    )
}

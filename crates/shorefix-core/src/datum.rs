//! Height datums: ellipsoidal, orthometric and chart-datum heights.
//!
//! Every height the core computes with is **ellipsoidal** (h, metres above the
//! reference ellipsoid along its normal). Surveyors give heights above the
//! geoid, tide gauges above a chart datum; this module turns them into h:
//!
//! | given | meaning | ellipsoidal height |
//! |---|---|---|
//! | h | above the ellipsoid | h |
//! | H (orthometric) | above the geoid | h = H + N |
//! | L above datum D | above the datum's zero, which lies Z_D above the geoid | h = L + Z_D + N |
//!
//! N is the geoid undulation at the site: the geoid's height above the
//! ellipsoid, metres, positive where the geoid is above it (about +31 m at
//! Gdynia for EGM96 on WGS84). One N serves a whole harbour: the geoid changes
//! by centimetres over a few kilometres. Z_D is the datum's offset to the geoid,
//! metres, positive when the datum's zero is above the geoid (a chart datum
//! such as LAT is below mean sea level, so its Z is negative).

/// How a height value is referenced.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum HeightRef {
    /// Above the ellipsoid: the value is h.
    Ellipsoidal,
    /// Above the geoid: the value is H, h = H + N.
    Orthometric,
    /// Above a vertical datum whose zero lies `offset_m` above the geoid:
    /// h = L + offset + N.
    AboveDatum {
        /// Z_D: the datum zero's height above the geoid, metres.
        offset_m: f64,
    },
}

impl HeightRef {
    /// The ellipsoidal height (metres) of `value_m` given in this reference,
    /// with geoid undulation `undulation_m` (N, metres; unused for
    /// [`HeightRef::Ellipsoidal`]).
    #[must_use]
    pub fn to_ellipsoidal(self, value_m: f64, undulation_m: f64) -> f64 {
        match self {
            HeightRef::Ellipsoidal => value_m,
            HeightRef::Orthometric => value_m + undulation_m,
            HeightRef::AboveDatum { offset_m } => value_m + offset_m + undulation_m,
        }
    }

    /// The value in this reference of ellipsoidal height `h_m` (the inverse of
    /// [`HeightRef::to_ellipsoidal`]).
    #[must_use]
    pub fn from_ellipsoidal(self, h_m: f64, undulation_m: f64) -> f64 {
        match self {
            HeightRef::Ellipsoidal => h_m,
            HeightRef::Orthometric => h_m - undulation_m,
            HeightRef::AboveDatum { offset_m } => h_m - offset_m - undulation_m,
        }
    }

    /// True when converting needs the geoid undulation N.
    #[must_use]
    pub fn needs_undulation(self) -> bool {
        !matches!(self, HeightRef::Ellipsoidal)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn signs() {
        // 41.6 m above a geoid that is 31.4 m above the ellipsoid: 73 m ellipsoidal.
        assert_eq!(
            HeightRef::Orthometric.to_ellipsoidal(41.6, 31.4),
            41.6 + 31.4
        );
        // 0.8 m above LAT, LAT 0.5 m below the geoid, N = 31.4.
        let lat = HeightRef::AboveDatum { offset_m: -0.5 };
        assert_eq!(lat.to_ellipsoidal(0.8, 31.4), 0.8 - 0.5 + 31.4);
        for r in [HeightRef::Ellipsoidal, HeightRef::Orthometric, lat] {
            let h = r.to_ellipsoidal(1.25, -17.0);
            assert!((r.from_ellipsoidal(h, -17.0) - 1.25).abs() < 1e-12);
        }
    }
}

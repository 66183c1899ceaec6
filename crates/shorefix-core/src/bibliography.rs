//! The works the code cites.
//!
//! - **[Naus & Szulc 2014]** K. Naus, D. Szulc, *Optical fixing the positions of
//!   the off-shore objects applying the method of two reference points*,
//!   Reports on Geodesy and Geoinformatics (2014). "Paper eq. N" in the docs.
//!   Errata used here: its text calls e1 "up" and e2 "left", which
//!   eqs. 15–17 contradict (the equations win: e1 = −x, e2 = −y); eq. 18
//!   subtracts P_C from a direction (directions are only rotated); eq. 12's
//!   atan(y/x) is taken as atan2.
//! - **[Bowring 1976]** B. R. Bowring, *Transformation from spatial to
//!   geographical coordinates*, Survey Review 23(181), 323–327. Paper eq. 11.
//! - **\[OpenCV\]** OpenCV camera calibration and 3D reconstruction module:
//!   the pinhole + Brown–Conrady + rational distortion model, coefficient order
//!   k1 k2 p1 p2 k3 k4 k5 k6.
//! - **[Karney 2011]** C. F. F. Karney, GeographicLib `Geocentric` — the
//!   authority the ECEF ⇄ geodetic tests are checked against (`CartConvert`).

//! `SfStatus`: what every export returns, its text (`sf_status_str`) and
//! the camera-description field it names (`sf_status_field`).

use core::ffi::{c_char, CStr};

use shorefix_core::{ConfigError, ConfigErrorKind, LocateError, ProjectError};

/// The result of every fallible call. In C it is a `uint32_t`; the constants
/// are `SF_STATUS_<NAME>`.
///
/// Ranges: 4000 success; 4001–4099 the result of one pixel or point (the
/// command line's statuses); 4100–4199 a bad call (pointers, lengths, an uninitialized
/// camera); 4200–4299 an invalid camera description or uncertainty σ, one
/// code per field and fault, the field's dotted camera-file key from
/// `sf_status_field`; 4300–4399 a lookup map that cannot be opened
/// (`sf_lut_open`, one code per kind of fault; the message naming the file
/// and what is wrong comes back through `sf_lut_open`'s `message`);
/// 4400–4499 a camera file's text that does not load (`sf_camera_from_toml`;
/// the message naming the key comes back through its `message`).
#[repr(u32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SfStatus {
    /// Success.
    Ok = 4000,
    /// `sf_locate`: the pixel's ray does not reach the water (at or above the
    /// horizon). Text: `above_horizon`.
    AboveHorizon = 4001,
    /// `sf_project`: the point is behind the camera (z_cam ≤ 0) or at its
    /// projection centre. Text: `behind_camera`.
    BehindCamera = 4002,
    /// `sf_project`: the point projects outside [−0.5, width − 0.5] ×
    /// [−0.5, height − 0.5]; the pixel **is** still written. Text: `outside_image`.
    OutsideImage = 4003,
    /// The distortion inverse, the surface crossing or the refracted ray did
    /// not converge (never a silent wrong answer). Text: `no_convergence`.
    NoConvergence = 4004,
    /// An input number is NaN or infinite, a latitude is outside
    /// [−90, 90], or an ECEF coordinate is beyond ±1e12 m
    /// (`sf_ecef_to_geodetic`). Text: `invalid_input`.
    InvalidInput = 4005,
    /// `sf_lut_sample`: a map pixel that carries weight in the bilinear
    /// interpolation has no intersection (NaN): the sub-pixel is at or above
    /// the horizon, or within one pixel of it. Text: `no_intersection`.
    NoIntersection = 4006,
    /// `sf_lut_sample_at_level`: the water level is outside the layered map's
    /// levels [lowest, highest] (`sf_lut_levels`); a map is never
    /// extrapolated nor clamped. Text: `level_out_of_range`.
    LevelOutOfRange = 4007,
    /// A required pointer argument is NULL.
    NullPointer = 4100,
    /// A slice length is 0, an output slice is shorter than the input, or a
    /// slice's byte size exceeds `PTRDIFF_MAX`.
    BadLength = 4101,
    /// A pointer is not aligned for its type (e.g. an `SfCamera *` not on an
    /// `SF_CAMERA_ALIGN` boundary, a `double *` not on 8 bytes).
    Misaligned = 4102,
    /// The `SfCamera` was never successfully initialized by `sf_camera_init`
    /// (detected for zero-filled memory and anything else that lacks the
    /// object's tag).
    CameraNotInitialized = 4103,
    /// `ellipsoid.a`: not a finite number.
    EllipsoidANotFinite = 4200,
    /// `ellipsoid.a`: not greater than 0.
    EllipsoidANotPositive = 4201,
    /// `ellipsoid.inv_f`: not a finite number.
    EllipsoidInvFNotFinite = 4202,
    /// `ellipsoid.inv_f`: not greater than 1.
    EllipsoidInvFOutOfRange = 4203,
    /// `ellipsoid.a`: outside [1e5, 1e8] metres.
    EllipsoidAOutOfRange = 4204,
    /// `camera.width`: 0.
    CameraWidthNotPositive = 4210,
    /// `camera.height`: 0.
    CameraHeightNotPositive = 4211,
    /// `camera.fx`: not a finite number.
    CameraFxNotFinite = 4212,
    /// `camera.fx`: not greater than 0.
    CameraFxNotPositive = 4213,
    /// `camera.fy`: not a finite number.
    CameraFyNotFinite = 4214,
    /// `camera.fy`: not greater than 0.
    CameraFyNotPositive = 4215,
    /// `camera.cx`: not a finite number (the default is NaN: it must be set).
    CameraCxNotFinite = 4216,
    /// `camera.cy`: not a finite number (the default is NaN: it must be set).
    CameraCyNotFinite = 4217,
    /// `camera.skew`: not a finite number.
    CameraSkewNotFinite = 4218,
    /// `camera.distortion`: a coefficient is not a finite number.
    CameraDistortionNotFinite = 4219,
    /// `camera.width`: more than 65 536 pixels.
    CameraWidthOutOfRange = 4220,
    /// `camera.height`: more than 65 536 pixels.
    CameraHeightOutOfRange = 4221,
    /// `pose.kind`: not one of `SF_POSE_KIND_*`.
    PoseKindInvalid = 4230,
    /// `pose.camera.lat`: not a finite number (the default is NaN: it must be set).
    PoseCameraLatNotFinite = 4231,
    /// `pose.camera.lat`: outside [−90, 90].
    PoseCameraLatOutOfRange = 4232,
    /// `pose.camera.lon`: not a finite number.
    PoseCameraLonNotFinite = 4233,
    /// `pose.camera.h`: not a finite number.
    PoseCameraHNotFinite = 4234,
    /// `pose.camera.h`: the camera is at or below the water surface.
    PoseCameraHNotAboveSurface = 4235,
    /// `pose.yaw`: not a finite number (explicit pose).
    PoseYawNotFinite = 4236,
    /// `pose.pitch`: not a finite number (explicit pose).
    PosePitchNotFinite = 4237,
    /// `pose.pitch`: outside [−90, 90] (explicit pose).
    PosePitchOutOfRange = 4238,
    /// `pose.roll`: not a finite number.
    PoseRollNotFinite = 4239,
    /// `pose.target.lat`: not a finite number (two-point pose).
    PoseTargetLatNotFinite = 4240,
    /// `pose.target.lat`: outside [−90, 90].
    PoseTargetLatOutOfRange = 4241,
    /// `pose.target.lon`: not a finite number.
    PoseTargetLonNotFinite = 4242,
    /// `pose.target.h`: not a finite number.
    PoseTargetHNotFinite = 4243,
    /// `pose.target.h`: the target is not below the camera (target.h ≥ camera.h).
    PoseTargetHNotBelowCamera = 4244,
    /// `pose.target`: the target coincides with the camera.
    PoseTargetAtCamera = 4245,
    /// `pose.target`: the optical axis is along the up normal
    /// (|z × k| < 1e-8): no roll reference; use an explicit pose.
    PoseTargetLooksStraightDown = 4246,
    /// `pose.camera.lon`: outside [−360, 360] degrees.
    PoseCameraLonOutOfRange = 4247,
    /// `pose.camera.h`: outside [−10 000, 100 000] metres.
    PoseCameraHOutOfRange = 4248,
    /// `pose.yaw`: outside [−360, 360] degrees (explicit pose).
    PoseYawOutOfRange = 4249,
    /// `pose.roll`: outside [−360, 360] degrees.
    PoseRollOutOfRange = 4250,
    /// `pose.target.lon`: outside [−360, 360] degrees.
    PoseTargetLonOutOfRange = 4251,
    /// `pose.target.h`: outside [−10 000, 100 000] metres.
    PoseTargetHOutOfRange = 4252,
    /// `surface.model`: not one of `SF_SURFACE_MODEL_*`.
    SurfaceModelInvalid = 4260,
    /// `surface.normal`: not one of `SF_NORMAL_*`.
    SurfaceNormalInvalid = 4261,
    /// `surface.height_given`: neither 0 nor 1.
    SurfaceHeightGivenInvalid = 4262,
    /// `surface.height`: not a finite number (with `height_given` = 1).
    SurfaceHeightNotFinite = 4263,
    /// `surface.refraction`: not a finite number.
    SurfaceRefractionNotFinite = 4264,
    /// `surface.refraction`: outside [0, 0.9] (beyond, rays bend nearly as
    /// much as the sea and the crossing is not exact).
    SurfaceRefractionOutOfRange = 4265,
    /// `surface.refraction`: non-zero with the `plane` model (refraction is
    /// modelled on the `ellipsoid` surface only).
    SurfaceRefractionNeedsEllipsoid = 4266,
    /// `surface.height`: outside [−10 000, 100 000] metres.
    SurfaceHeightOutOfRange = 4267,
    /// `surface.refraction`: above 0.95 − f for the ellipsoid's flattening f
    /// (a custom ellipsoid flatter than 1/20).
    SurfaceRefractionAboveFlatteningBound = 4268,
    /// `uncertainty.sigma_px`: not a finite number.
    UncertaintySigmaPxNotFinite = 4270,
    /// `uncertainty.sigma_px`: negative.
    UncertaintySigmaPxNegative = 4271,
    /// `uncertainty.sigma_yaw`: not a finite number.
    UncertaintySigmaYawNotFinite = 4272,
    /// `uncertainty.sigma_yaw`: negative.
    UncertaintySigmaYawNegative = 4273,
    /// `uncertainty.sigma_pitch`: not a finite number.
    UncertaintySigmaPitchNotFinite = 4274,
    /// `uncertainty.sigma_pitch`: negative.
    UncertaintySigmaPitchNegative = 4275,
    /// `uncertainty.sigma_roll`: not a finite number.
    UncertaintySigmaRollNotFinite = 4276,
    /// `uncertainty.sigma_roll`: negative.
    UncertaintySigmaRollNegative = 4277,
    /// `uncertainty.sigma_camera_h`: not a finite number.
    UncertaintySigmaCameraHNotFinite = 4278,
    /// `uncertainty.sigma_camera_h`: negative.
    UncertaintySigmaCameraHNegative = 4279,
    /// `uncertainty.sigma_water`: not a finite number.
    UncertaintySigmaWaterNotFinite = 4280,
    /// `uncertainty.sigma_water`: negative.
    UncertaintySigmaWaterNegative = 4281,
    /// `surface.height`: not given (`height_given` = 0) with an explicit pose:
    /// the sea's height has no default there (0 m ellipsoidal is the geoid's
    /// undulation, tens of metres, away from the sea).
    SurfaceHeightMissing = 4282,
    /// A configuration error this version of the ABI has no code for (a newer
    /// core). Not returned with the core this library is built from: every one
    /// of its errors has its own code above (checked by the crate's tests).
    InvalidConfig = 4299,
    /// `sf_lut_open`: the file could not be read (missing, a folder, not
    /// permitted).
    LutIo = 4300,
    /// `sf_lut_open`: not a readable OpenEXR lookup map: not EXR, corrupt or
    /// truncated, deep or tiled.
    LutFormat = 4301,
    /// `sf_lut_open`: the channel set is not a lookup map's (a channel missing or
    /// unexpected, not FLOAT, or subsampled).
    LutChannels = 4302,
    /// `sf_lut_open`: the map's size is not its camera's image size, or its
    /// data window does not start at (0, 0).
    LutSize = 4303,
    /// `sf_lut_open`: a `shorefix.*` header attribute is missing, mistyped, or
    /// (`shorefix.origin`) not the embedded camera's frame origin.
    LutAttribute = 4304,
    /// `sf_lut_open`: the map's compression is lossy or unknown.
    LutCompression = 4305,
    /// `sf_lut_open`: the camera file embedded in `shorefix.camera` does not
    /// load.
    LutCamera = 4306,
    /// `sf_lut_open`: the path is not UTF-8.
    LutPathNotUtf8 = 4307,
    /// `sf_camera_from_toml`: the camera file's text does not parse (not
    /// TOML, not UTF-8, an unknown or missing key, a value of the wrong type,
    /// a `[datum]` that does not resolve, a bad `[uncertainty]` table); the
    /// one-line message naming the key (`camera.fx: invalid type: …`) comes
    /// back through `message`. A value that parses but is out of range is
    /// the field's own status (4200–4299) instead.
    CameraFile = 4400,
}

/// Every status, in code order.
static ALL_STATUSES: [SfStatus; 84] = [
    SfStatus::Ok,
    SfStatus::AboveHorizon,
    SfStatus::BehindCamera,
    SfStatus::OutsideImage,
    SfStatus::NoConvergence,
    SfStatus::InvalidInput,
    SfStatus::NoIntersection,
    SfStatus::LevelOutOfRange,
    SfStatus::NullPointer,
    SfStatus::BadLength,
    SfStatus::Misaligned,
    SfStatus::CameraNotInitialized,
    SfStatus::EllipsoidANotFinite,
    SfStatus::EllipsoidANotPositive,
    SfStatus::EllipsoidInvFNotFinite,
    SfStatus::EllipsoidInvFOutOfRange,
    SfStatus::CameraWidthNotPositive,
    SfStatus::CameraHeightNotPositive,
    SfStatus::CameraFxNotFinite,
    SfStatus::CameraFxNotPositive,
    SfStatus::CameraFyNotFinite,
    SfStatus::CameraFyNotPositive,
    SfStatus::CameraCxNotFinite,
    SfStatus::CameraCyNotFinite,
    SfStatus::CameraSkewNotFinite,
    SfStatus::CameraDistortionNotFinite,
    SfStatus::PoseKindInvalid,
    SfStatus::PoseCameraLatNotFinite,
    SfStatus::PoseCameraLatOutOfRange,
    SfStatus::PoseCameraLonNotFinite,
    SfStatus::PoseCameraHNotFinite,
    SfStatus::PoseCameraHNotAboveSurface,
    SfStatus::PoseYawNotFinite,
    SfStatus::PosePitchNotFinite,
    SfStatus::PosePitchOutOfRange,
    SfStatus::PoseRollNotFinite,
    SfStatus::PoseTargetLatNotFinite,
    SfStatus::PoseTargetLatOutOfRange,
    SfStatus::PoseTargetLonNotFinite,
    SfStatus::PoseTargetHNotFinite,
    SfStatus::PoseTargetHNotBelowCamera,
    SfStatus::PoseTargetAtCamera,
    SfStatus::PoseTargetLooksStraightDown,
    SfStatus::PoseCameraLonOutOfRange,
    SfStatus::PoseCameraHOutOfRange,
    SfStatus::PoseYawOutOfRange,
    SfStatus::PoseRollOutOfRange,
    SfStatus::PoseTargetLonOutOfRange,
    SfStatus::PoseTargetHOutOfRange,
    SfStatus::CameraWidthOutOfRange,
    SfStatus::CameraHeightOutOfRange,
    SfStatus::EllipsoidAOutOfRange,
    SfStatus::SurfaceModelInvalid,
    SfStatus::SurfaceNormalInvalid,
    SfStatus::SurfaceHeightGivenInvalid,
    SfStatus::SurfaceHeightNotFinite,
    SfStatus::SurfaceRefractionNotFinite,
    SfStatus::SurfaceRefractionOutOfRange,
    SfStatus::SurfaceRefractionNeedsEllipsoid,
    SfStatus::SurfaceHeightOutOfRange,
    SfStatus::SurfaceRefractionAboveFlatteningBound,
    SfStatus::UncertaintySigmaPxNotFinite,
    SfStatus::UncertaintySigmaPxNegative,
    SfStatus::UncertaintySigmaYawNotFinite,
    SfStatus::UncertaintySigmaYawNegative,
    SfStatus::UncertaintySigmaPitchNotFinite,
    SfStatus::UncertaintySigmaPitchNegative,
    SfStatus::UncertaintySigmaRollNotFinite,
    SfStatus::UncertaintySigmaRollNegative,
    SfStatus::UncertaintySigmaCameraHNotFinite,
    SfStatus::UncertaintySigmaCameraHNegative,
    SfStatus::UncertaintySigmaWaterNotFinite,
    SfStatus::UncertaintySigmaWaterNegative,
    SfStatus::SurfaceHeightMissing,
    SfStatus::InvalidConfig,
    SfStatus::LutIo,
    SfStatus::LutFormat,
    SfStatus::LutChannels,
    SfStatus::LutSize,
    SfStatus::LutAttribute,
    SfStatus::LutCompression,
    SfStatus::LutCamera,
    SfStatus::LutPathNotUtf8,
    SfStatus::CameraFile,
];

impl SfStatus {
    /// Every status, in code order (for tests and tables).
    #[must_use]
    pub fn all() -> &'static [SfStatus] {
        &ALL_STATUSES
    }

    /// The status with this code, `None` for a code that is none.
    #[must_use]
    pub fn from_code(code: u32) -> Option<SfStatus> {
        ALL_STATUSES.iter().copied().find(|s| *s as u32 == code)
    }

    /// The text of `sf_status_str`.
    ///
    /// For a pixel or point status it is the command line's status word (`ok`,
    /// `above_horizon`, …, as `shorefix_core`'s `LocateError::status`); for a
    /// configuration error it is exactly the core's `ConfigError` message
    /// (`camera.fx: must be greater than 0`).
    #[must_use]
    pub const fn text(self) -> &'static CStr {
        use SfStatus as S;
        match self {
            S::Ok => c"ok",
            S::AboveHorizon => c"above_horizon",
            S::BehindCamera => c"behind_camera",
            S::OutsideImage => c"outside_image",
            S::NoConvergence => c"no_convergence",
            S::InvalidInput => c"invalid_input",
            S::NoIntersection => c"no_intersection",
            S::LevelOutOfRange => c"level_out_of_range",
            S::NullPointer => c"null_pointer: a required pointer argument is NULL",
            S::BadLength => c"bad_length: a slice length is 0, an output slice is shorter than its input, or a slice is larger than PTRDIFF_MAX bytes",
            S::Misaligned => c"misaligned: a pointer is not aligned for its type",
            S::CameraNotInitialized => c"camera_not_initialized: the SfCamera was not initialized by a successful sf_camera_init",
            S::EllipsoidANotFinite => c"ellipsoid.a: must be a finite number",
            S::EllipsoidANotPositive => c"ellipsoid.a: must be greater than 0",
            S::EllipsoidInvFNotFinite => c"ellipsoid.inv_f: must be a finite number",
            S::EllipsoidInvFOutOfRange => c"ellipsoid.inv_f: must be greater than 1",
            S::CameraWidthNotPositive => c"camera.width: must be greater than 0",
            S::CameraHeightNotPositive => c"camera.height: must be greater than 0",
            S::CameraFxNotFinite => c"camera.fx: must be a finite number",
            S::CameraFxNotPositive => c"camera.fx: must be greater than 0",
            S::CameraFyNotFinite => c"camera.fy: must be a finite number",
            S::CameraFyNotPositive => c"camera.fy: must be greater than 0",
            S::CameraCxNotFinite => c"camera.cx: must be a finite number",
            S::CameraCyNotFinite => c"camera.cy: must be a finite number",
            S::CameraSkewNotFinite => c"camera.skew: must be a finite number",
            S::CameraDistortionNotFinite => c"camera.distortion: must be a finite number",
            S::PoseKindInvalid => c"pose.kind: must be SF_POSE_KIND_TWO_POINT or SF_POSE_KIND_EXPLICIT",
            S::PoseCameraLatNotFinite => c"pose.camera.lat: must be a finite number",
            S::PoseCameraLatOutOfRange => c"pose.camera.lat: must be in [-90, 90]",
            S::PoseCameraLonNotFinite => c"pose.camera.lon: must be a finite number",
            S::PoseCameraHNotFinite => c"pose.camera.h: must be a finite number",
            S::PoseCameraHNotAboveSurface => c"pose.camera.h: the camera must be above the water surface",
            S::PoseYawNotFinite => c"pose.yaw: must be a finite number",
            S::PosePitchNotFinite => c"pose.pitch: must be a finite number",
            S::PosePitchOutOfRange => c"pose.pitch: must be in [-90, 90]",
            S::PoseRollNotFinite => c"pose.roll: must be a finite number",
            S::PoseTargetLatNotFinite => c"pose.target.lat: must be a finite number",
            S::PoseTargetLatOutOfRange => c"pose.target.lat: must be in [-90, 90]",
            S::PoseTargetLonNotFinite => c"pose.target.lon: must be a finite number",
            S::PoseTargetHNotFinite => c"pose.target.h: must be a finite number",
            S::PoseTargetHNotBelowCamera => c"pose.target.h: the target must be below the camera (target.h < camera.h)",
            S::PoseTargetAtCamera => c"pose.target: the target coincides with the camera",
            S::PoseTargetLooksStraightDown => c"pose.target: the optical axis is along the up normal (|z x k| < 1e-8): no roll reference; use an explicit pose",
            S::PoseCameraLonOutOfRange => c"pose.camera.lon: must be in [-360, 360]",
            S::PoseCameraHOutOfRange => c"pose.camera.h: must be in [-10000, 100000] metres",
            S::PoseYawOutOfRange => c"pose.yaw: must be in [-360, 360]",
            S::PoseRollOutOfRange => c"pose.roll: must be in [-360, 360]",
            S::PoseTargetLonOutOfRange => c"pose.target.lon: must be in [-360, 360]",
            S::PoseTargetHOutOfRange => c"pose.target.h: must be in [-10000, 100000] metres",
            S::CameraWidthOutOfRange => c"camera.width: must be at most 65536 pixels",
            S::CameraHeightOutOfRange => c"camera.height: must be at most 65536 pixels",
            S::EllipsoidAOutOfRange => c"ellipsoid.a: must be in [100000, 100000000] metres",
            S::SurfaceModelInvalid => c"surface.model: must be SF_SURFACE_MODEL_ELLIPSOID or SF_SURFACE_MODEL_PLANE",
            S::SurfaceNormalInvalid => c"surface.normal: must be SF_NORMAL_GEODETIC or SF_NORMAL_GEOCENTRIC",
            S::SurfaceHeightGivenInvalid => c"surface.height_given: must be 0 or 1",
            S::SurfaceHeightNotFinite => c"surface.height: must be a finite number",
            S::SurfaceRefractionNotFinite => c"surface.refraction: must be a finite number",
            S::SurfaceRefractionOutOfRange => c"surface.refraction: must be in [0, 0.9]",
            S::SurfaceRefractionNeedsEllipsoid => c"surface.refraction: refraction is modelled on the \"ellipsoid\" surface only; set it to 0 for \"plane\"",
            S::SurfaceHeightOutOfRange => c"surface.height: must be in [-10000, 100000] metres",
            S::SurfaceRefractionAboveFlatteningBound => c"surface.refraction: must be at most 0.95 - f for the ellipsoid's flattening f",
            S::UncertaintySigmaPxNotFinite => c"uncertainty.sigma_px: must be a finite number",
            S::UncertaintySigmaPxNegative => c"uncertainty.sigma_px: must be >= 0",
            S::UncertaintySigmaYawNotFinite => c"uncertainty.sigma_yaw: must be a finite number",
            S::UncertaintySigmaYawNegative => c"uncertainty.sigma_yaw: must be >= 0",
            S::UncertaintySigmaPitchNotFinite => c"uncertainty.sigma_pitch: must be a finite number",
            S::UncertaintySigmaPitchNegative => c"uncertainty.sigma_pitch: must be >= 0",
            S::UncertaintySigmaRollNotFinite => c"uncertainty.sigma_roll: must be a finite number",
            S::UncertaintySigmaRollNegative => c"uncertainty.sigma_roll: must be >= 0",
            S::UncertaintySigmaCameraHNotFinite => c"uncertainty.sigma_camera_h: must be a finite number",
            S::UncertaintySigmaCameraHNegative => c"uncertainty.sigma_camera_h: must be >= 0",
            S::UncertaintySigmaWaterNotFinite => c"uncertainty.sigma_water: must be a finite number",
            S::UncertaintySigmaWaterNegative => c"uncertainty.sigma_water: must be >= 0",
            S::SurfaceHeightMissing => c"surface.height: missing: an explicit pose (yaw/pitch) needs the sea's height: give surface.height (ellipsoidal) or surface.level (above a datum)",
            S::InvalidConfig => c"invalid camera description",
            S::LutIo => c"lut_io: the lookup map file could not be read",
            S::LutFormat => c"lut_format: not a readable OpenEXR lookup map (not EXR, corrupt, truncated, deep or tiled)",
            S::LutChannels => c"lut_channels: the lookup map's channels are not lat, lon, east, north, range, footprint_along, footprint_cross as FLOAT",
            S::LutSize => c"lut_size: the lookup map's size is not its camera's image size",
            S::LutAttribute => c"lut_attribute: a shorefix.* header attribute of the lookup map is missing, mistyped or inconsistent",
            S::LutCompression => c"lut_compression: the lookup map's compression is not lossless for f32",
            S::LutCamera => c"lut_camera: the camera embedded in the lookup map does not load",
            S::LutPathNotUtf8 => c"lut_path_not_utf8: the lookup map's path is not UTF-8",
            S::CameraFile => c"camera_file: the camera file's text does not load (the message of sf_camera_from_toml names the key)",
        }
    }

    /// The dotted camera-file key of the field an invalid-description status
    /// names (`camera.fx`), `None` for every other status.
    #[must_use]
    pub const fn field(self) -> Option<&'static CStr> {
        use SfStatus as S;
        Some(match self {
            S::EllipsoidANotFinite | S::EllipsoidANotPositive | S::EllipsoidAOutOfRange => {
                c"ellipsoid.a"
            }
            S::EllipsoidInvFNotFinite | S::EllipsoidInvFOutOfRange => c"ellipsoid.inv_f",
            S::CameraWidthNotPositive | S::CameraWidthOutOfRange => c"camera.width",
            S::CameraHeightNotPositive | S::CameraHeightOutOfRange => c"camera.height",
            S::CameraFxNotFinite | S::CameraFxNotPositive => c"camera.fx",
            S::CameraFyNotFinite | S::CameraFyNotPositive => c"camera.fy",
            S::CameraCxNotFinite => c"camera.cx",
            S::CameraCyNotFinite => c"camera.cy",
            S::CameraSkewNotFinite => c"camera.skew",
            S::CameraDistortionNotFinite => c"camera.distortion",
            S::PoseKindInvalid => c"pose.kind",
            S::PoseCameraLatNotFinite | S::PoseCameraLatOutOfRange => c"pose.camera.lat",
            S::PoseCameraLonNotFinite | S::PoseCameraLonOutOfRange => c"pose.camera.lon",
            S::PoseCameraHNotFinite | S::PoseCameraHNotAboveSurface | S::PoseCameraHOutOfRange => {
                c"pose.camera.h"
            }
            S::PoseYawNotFinite | S::PoseYawOutOfRange => c"pose.yaw",
            S::PosePitchNotFinite | S::PosePitchOutOfRange => c"pose.pitch",
            S::PoseRollNotFinite | S::PoseRollOutOfRange => c"pose.roll",
            S::PoseTargetLatNotFinite | S::PoseTargetLatOutOfRange => c"pose.target.lat",
            S::PoseTargetLonNotFinite | S::PoseTargetLonOutOfRange => c"pose.target.lon",
            S::PoseTargetHNotFinite | S::PoseTargetHNotBelowCamera | S::PoseTargetHOutOfRange => {
                c"pose.target.h"
            }
            S::PoseTargetAtCamera | S::PoseTargetLooksStraightDown => c"pose.target",
            S::SurfaceModelInvalid => c"surface.model",
            S::SurfaceNormalInvalid => c"surface.normal",
            S::SurfaceHeightGivenInvalid => c"surface.height_given",
            S::SurfaceHeightNotFinite | S::SurfaceHeightOutOfRange | S::SurfaceHeightMissing => {
                c"surface.height"
            }
            S::SurfaceRefractionNotFinite
            | S::SurfaceRefractionOutOfRange
            | S::SurfaceRefractionNeedsEllipsoid
            | S::SurfaceRefractionAboveFlatteningBound => c"surface.refraction",
            S::UncertaintySigmaPxNotFinite | S::UncertaintySigmaPxNegative => {
                c"uncertainty.sigma_px"
            }
            S::UncertaintySigmaYawNotFinite | S::UncertaintySigmaYawNegative => {
                c"uncertainty.sigma_yaw"
            }
            S::UncertaintySigmaPitchNotFinite | S::UncertaintySigmaPitchNegative => {
                c"uncertainty.sigma_pitch"
            }
            S::UncertaintySigmaRollNotFinite | S::UncertaintySigmaRollNegative => {
                c"uncertainty.sigma_roll"
            }
            S::UncertaintySigmaCameraHNotFinite | S::UncertaintySigmaCameraHNegative => {
                c"uncertainty.sigma_camera_h"
            }
            S::UncertaintySigmaWaterNotFinite | S::UncertaintySigmaWaterNegative => {
                c"uncertainty.sigma_water"
            }
            S::Ok
            | S::AboveHorizon
            | S::BehindCamera
            | S::OutsideImage
            | S::NoConvergence
            | S::InvalidInput
            | S::NoIntersection
            | S::LevelOutOfRange
            | S::NullPointer
            | S::BadLength
            | S::Misaligned
            | S::CameraNotInitialized
            | S::InvalidConfig
            | S::LutIo
            | S::LutFormat
            | S::LutChannels
            | S::LutSize
            | S::LutAttribute
            | S::LutCompression
            | S::LutCamera
            | S::LutPathNotUtf8
            | S::CameraFile => return None,
        })
    }
}

/// The code of a core configuration error: one per (field, fault).
#[must_use]
pub fn config_status(e: &ConfigError) -> SfStatus {
    use ConfigErrorKind as K;
    use SfStatus as S;
    match (e.field, e.kind) {
        ("ellipsoid.a", K::NotFinite) => S::EllipsoidANotFinite,
        ("ellipsoid.a", K::NotPositive) => S::EllipsoidANotPositive,
        ("ellipsoid.a", K::OutOfRange(_)) => S::EllipsoidAOutOfRange,
        ("ellipsoid.inv_f", K::NotFinite) => S::EllipsoidInvFNotFinite,
        ("ellipsoid.inv_f", K::OutOfRange(_)) => S::EllipsoidInvFOutOfRange,
        ("camera.width", K::NotPositive) => S::CameraWidthNotPositive,
        ("camera.height", K::NotPositive) => S::CameraHeightNotPositive,
        ("camera.width", K::OutOfRange(_)) => S::CameraWidthOutOfRange,
        ("camera.height", K::OutOfRange(_)) => S::CameraHeightOutOfRange,
        ("camera.fx", K::NotFinite) => S::CameraFxNotFinite,
        ("camera.fx", K::NotPositive) => S::CameraFxNotPositive,
        ("camera.fy", K::NotFinite) => S::CameraFyNotFinite,
        ("camera.fy", K::NotPositive) => S::CameraFyNotPositive,
        ("camera.cx", K::NotFinite) => S::CameraCxNotFinite,
        ("camera.cy", K::NotFinite) => S::CameraCyNotFinite,
        ("camera.skew", K::NotFinite) => S::CameraSkewNotFinite,
        ("camera.distortion", K::NotFinite) => S::CameraDistortionNotFinite,
        ("pose.camera.lat", K::NotFinite) => S::PoseCameraLatNotFinite,
        ("pose.camera.lat", K::OutOfRange(_)) => S::PoseCameraLatOutOfRange,
        ("pose.camera.lon", K::NotFinite) => S::PoseCameraLonNotFinite,
        ("pose.camera.lon", K::OutOfRange(_)) => S::PoseCameraLonOutOfRange,
        ("pose.camera.h", K::NotFinite) => S::PoseCameraHNotFinite,
        ("pose.camera.h", K::OutOfRange(_)) => S::PoseCameraHOutOfRange,
        ("pose.camera.h", K::CameraNotAboveSurface) => S::PoseCameraHNotAboveSurface,
        ("pose.yaw", K::NotFinite) => S::PoseYawNotFinite,
        ("pose.yaw", K::OutOfRange(_)) => S::PoseYawOutOfRange,
        ("pose.pitch", K::NotFinite) => S::PosePitchNotFinite,
        ("pose.pitch", K::OutOfRange(_)) => S::PosePitchOutOfRange,
        ("pose.roll", K::NotFinite) => S::PoseRollNotFinite,
        ("pose.roll", K::OutOfRange(_)) => S::PoseRollOutOfRange,
        ("pose.target.lat", K::NotFinite) => S::PoseTargetLatNotFinite,
        ("pose.target.lat", K::OutOfRange(_)) => S::PoseTargetLatOutOfRange,
        ("pose.target.lon", K::NotFinite) => S::PoseTargetLonNotFinite,
        ("pose.target.lon", K::OutOfRange(_)) => S::PoseTargetLonOutOfRange,
        ("pose.target.h", K::NotFinite) => S::PoseTargetHNotFinite,
        ("pose.target.h", K::OutOfRange(_)) => S::PoseTargetHOutOfRange,
        ("pose.target.h", K::TargetNotBelowCamera) => S::PoseTargetHNotBelowCamera,
        ("pose.target", K::TargetAtCamera) => S::PoseTargetAtCamera,
        ("pose.target", K::LooksStraightDown) => S::PoseTargetLooksStraightDown,
        ("surface.height", K::NotFinite) => S::SurfaceHeightNotFinite,
        ("surface.height", K::OutOfRange(_)) => S::SurfaceHeightOutOfRange,
        ("surface.height", K::ExplicitPoseNeedsSurfaceHeight) => S::SurfaceHeightMissing,
        ("surface.refraction", K::NotFinite) => S::SurfaceRefractionNotFinite,
        ("surface.refraction", K::OutOfRange(_)) => S::SurfaceRefractionOutOfRange,
        ("surface.refraction", K::RefractionNeedsEllipsoid) => S::SurfaceRefractionNeedsEllipsoid,
        ("surface.refraction", K::RefractionAboveFlatteningBound) => {
            S::SurfaceRefractionAboveFlatteningBound
        }
        ("uncertainty.sigma_px", K::NotFinite) => S::UncertaintySigmaPxNotFinite,
        ("uncertainty.sigma_px", K::OutOfRange(_)) => S::UncertaintySigmaPxNegative,
        ("uncertainty.sigma_yaw", K::NotFinite) => S::UncertaintySigmaYawNotFinite,
        ("uncertainty.sigma_yaw", K::OutOfRange(_)) => S::UncertaintySigmaYawNegative,
        ("uncertainty.sigma_pitch", K::NotFinite) => S::UncertaintySigmaPitchNotFinite,
        ("uncertainty.sigma_pitch", K::OutOfRange(_)) => S::UncertaintySigmaPitchNegative,
        ("uncertainty.sigma_roll", K::NotFinite) => S::UncertaintySigmaRollNotFinite,
        ("uncertainty.sigma_roll", K::OutOfRange(_)) => S::UncertaintySigmaRollNegative,
        ("uncertainty.sigma_camera_h", K::NotFinite) => S::UncertaintySigmaCameraHNotFinite,
        ("uncertainty.sigma_camera_h", K::OutOfRange(_)) => S::UncertaintySigmaCameraHNegative,
        ("uncertainty.sigma_water", K::NotFinite) => S::UncertaintySigmaWaterNotFinite,
        ("uncertainty.sigma_water", K::OutOfRange(_)) => S::UncertaintySigmaWaterNegative,
        _ => S::InvalidConfig,
    }
}

/// The status of a failed `locate`.
#[must_use]
pub const fn locate_status(e: LocateError) -> SfStatus {
    match e {
        LocateError::NotFinite => SfStatus::InvalidInput,
        LocateError::AboveHorizon => SfStatus::AboveHorizon,
        LocateError::NoConvergence => SfStatus::NoConvergence,
    }
}

/// The status of a failed `project` (the pixel of `OutsideImage` is handled
/// by the caller).
#[must_use]
pub const fn project_status(e: ProjectError) -> SfStatus {
    match e {
        ProjectError::NotFinite => SfStatus::InvalidInput,
        ProjectError::BehindCamera => SfStatus::BehindCamera,
        ProjectError::OutsideImage { .. } => SfStatus::OutsideImage,
        ProjectError::NoConvergence => SfStatus::NoConvergence,
    }
}

/// The text of a status: a static NUL-terminated string, never NULL, that the
/// caller must not free.
///
/// For a pixel or point status it is the command line's status word (`"ok"`,
/// `"above_horizon"`, `"behind_camera"`, `"outside_image"`,
/// `"no_convergence"`, `"invalid_input"`, and the lookup map's
/// `"no_intersection"` and `"level_out_of_range"`); for an invalid camera description or σ it is
/// `"<field>: <what is wrong>"`, e.g. `"camera.fx: must be greater than 0"`;
/// for a lookup-map open error `"lut_<kind>: <what it means>"` (the message of
/// the particular failure comes from `sf_lut_open`); for a code that is no
/// status, `"unknown status"`.
///
/// Takes the code as a plain `uint32_t`, so any value is safe to pass.
///
/// Threads: safe from any thread at any time (static strings).
#[no_mangle]
pub extern "C" fn sf_status_str(status: u32) -> *const c_char {
    match SfStatus::from_code(status) {
        Some(s) => s.text().as_ptr(),
        None => c"unknown status".as_ptr(),
    }
}

/// The camera-description field an invalid-description status names, as its
/// dotted camera-file key (`"camera.fx"`, `"pose.target.h"`,
/// `"surface.refraction"`, `"uncertainty.sigma_px"`): a static NUL-terminated
/// string the caller must not free. NULL for every status that names no field
/// (`SF_STATUS_OK`, the pixel statuses, the call errors, the lookup-map open
/// errors) and for a code that is no status.
///
/// Threads: safe from any thread at any time (static strings).
#[no_mangle]
pub extern "C" fn sf_status_field(status: u32) -> *const c_char {
    match SfStatus::from_code(status).and_then(SfStatus::field) {
        Some(f) => f.as_ptr(),
        None => core::ptr::null(),
    }
}

//! The map file's schema: the `shorefix.*` header attributes, the parsed
//! header ([`MapHeader`]), and the OpenEXR headers a writer declares.

use exr::meta::attribute::{AttributeValue, Text};
use exr::prelude::{
    Blocks, Encoding, Image, Layer, LayerAttributes, LineOrder, SmallVec, SpecificChannels,
    WritableImage,
};
use shorefix_core::{Camera, Geodetic};

use crate::integrity::{ATTR_CHECKSUM, PLACEHOLDER};
use crate::{Channel, Channels, LutError, MapCompression, SigmaChannel};

/// Header attribute: the shorefix version that wrote the map (`string`).
pub const ATTR_VERSION: &str = "shorefix.version";
/// Header attribute: the camera file's TOML text (`string`, UTF-8 bytes).
pub const ATTR_CAMERA: &str = "shorefix.camera";
/// Header attribute: the ENU frame origin (`v3d`: lat degrees, lon degrees,
/// h metres, three little-endian f64).
pub const ATTR_ORIGIN: &str = "shorefix.origin";

/// OpenEXR's type name of `Imath::V3d`, three doubles.
pub(crate) const V3D: &[u8] = b"v3d";

/// Largest disagreement, in degrees, tolerated between `shorefix.origin` and
/// the embedded camera's frame origin (1e-9° ≈ 0.1 mm): both are the same f64
/// numbers when shorefix wrote the file, so any larger difference means the
/// attributes were edited apart.
pub(crate) const ORIGIN_TOL_DEG: f64 = 1e-9;
/// The same for the origin's height, metres.
pub(crate) const ORIGIN_TOL_M: f64 = 1e-6;

/// A map file's header, validated.
#[derive(Clone, Debug, PartialEq)]
pub struct MapHeader {
    /// `shorefix.version`: the version that wrote the map.
    pub version: String,
    /// `shorefix.camera`: the camera file's TOML text.
    pub camera_toml: String,
    /// `shorefix.origin`: the ENU frame origin (degrees, degrees, metres).
    pub origin: Geodetic,
    /// The file's (lossless) compression.
    pub compression: MapCompression,
    /// `shorefix.format`: the map file's format version, 1 for a map
    /// written before the attribute existed.
    pub format: i32,
    /// `shorefix.resolved`, read: the numbers the camera is built from
    /// (`None` in a map of format 1).
    pub resolved: Option<crate::ResolvedCamera>,
    /// The map's camera (validated; its image size is the map's and its
    /// frame origin is `origin`): built from `resolved`, or in a map of
    /// format 1 rebuilt from `camera_toml`.
    pub camera: Camera,
}

/// Header attribute of each part of a layered map: the part's water level
/// (`double`, metres) in the height convention the levels were given in —
/// above the camera file's `[surface] datum` when the file gives the surface
/// as `level` + `datum`, ellipsoidal otherwise.
pub const ATTR_LEVEL: &str = "shorefix.level";
/// Header attribute of each part of a layered map: the same water level as
/// an ellipsoidal height (`double`, metres): the surface height the part was
/// made with.
pub const ATTR_LEVEL_H: &str = "shorefix.level_h";

/// The water level of one part of a layered map.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MapLevel {
    /// `shorefix.level`: metres, in the convention the levels were given in.
    pub level: f64,
    /// `shorefix.level_h`: the ellipsoidal height of the surface, metres.
    pub level_h: f64,
}

/// One part of a map file, read and validated ([`crate::read_exr_layers`]).
#[derive(Clone, Debug, PartialEq)]
pub struct MapLayer {
    /// The part's seven channels.
    pub channels: Channels,
    /// The part's header; its camera has the surface at the part's level.
    pub header: MapHeader,
    /// The part's level; `None` for a single-part map without level
    /// attributes (the camera file's own surface height).
    pub level: Option<MapLevel>,
}

/// `camera` with its water surface at ellipsoidal height `h_m` (everything
/// else — lens, pose, surface model, refraction — unchanged): the camera of
/// one layer of a layered map.
pub fn camera_at_height(camera: &Camera, h_m: f64) -> Result<Camera, LutError> {
    let mut config = *camera.config();
    config.surface.height_m = Some(h_m);
    Camera::new(&config).map_err(|e| LutError::Camera(format!("surface height {h_m} m: {e}")))
}

/// The headers of a layered map: one part per level, each with the base
/// attributes of its camera plus the level's.
pub(crate) fn level_headers(
    camera_toml: &str,
    resolved: &str,
    levels: &[MapLevel],
    cameras: &[Camera],
    width: u32,
    height: u32,
    compression: MapCompression,
) -> exr::meta::Headers {
    let parts = levels
        .iter()
        .zip(cameras)
        .map(|(l, cam)| {
            let mut attributes = base_attributes(camera_toml, resolved, cam.frame_origin());
            attributes.layer_name = Some(Text::from(format!("level {}", l.level).as_str()));
            attributes
                .other
                .insert(Text::from(ATTR_LEVEL), AttributeValue::F64(l.level));
            attributes
                .other
                .insert(Text::from(ATTR_LEVEL_H), AttributeValue::F64(l.level_h));
            attributes
        })
        .collect();
    map_headers(width, height, compression, false, parts)
}

/// The headers of a map of the seven channels (and the two σ channels when
/// `sigma`) with one part per entry of `parts` (its attributes), as exr
/// infers them from an image whose pixel functions are never called: the
/// blocks are written by hand.
pub(crate) fn map_headers(
    width: u32,
    height: u32,
    compression: MapCompression,
    sigma: bool,
    parts: Vec<LayerAttributes>,
) -> exr::meta::Headers {
    let size = (width as usize, height as usize);
    let encoding = Encoding {
        compression: compression.to_exr(),
        blocks: Blocks::ScanLines,
        line_order: LineOrder::Increasing,
    };
    let seven = || {
        SpecificChannels::build()
            .with_channel(Channel::Lat.name())
            .with_channel(Channel::Lon.name())
            .with_channel(Channel::East.name())
            .with_channel(Channel::North.name())
            .with_channel(Channel::Range.name())
            .with_channel(Channel::FootprintAlong.name())
            .with_channel(Channel::FootprintCross.name())
    };
    let attributes = exr::prelude::ImageAttributes::new(
        exr::meta::attribute::IntegerBounds::from_dimensions(size),
    );
    const NAN: f32 = f32::NAN;
    if sigma {
        type Px = (f32, f32, f32, f32, f32, f32, f32, f32, f32);
        let nan: fn(exr::math::Vec2<usize>) -> Px =
            |_| (NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN);
        let layers: Vec<_> = parts
            .into_iter()
            .map(|a| {
                let pixels = seven()
                    .with_channel(SigmaChannel::Along.name())
                    .with_channel(SigmaChannel::Cross.name())
                    .with_pixel_fn(nan);
                Layer::new(size, a, encoding, pixels)
            })
            .collect();
        Image::from_layers(attributes, layers)
            .write()
            .infer_meta_data()
    } else {
        type Px = (f32, f32, f32, f32, f32, f32, f32);
        let nan: fn(exr::math::Vec2<usize>) -> Px = |_| (NAN, NAN, NAN, NAN, NAN, NAN, NAN);
        let layers: Vec<_> = parts
            .into_iter()
            .map(|a| Layer::new(size, a, encoding, seven().with_pixel_fn(nan)))
            .collect();
        Image::from_layers(attributes, layers)
            .write()
            .infer_meta_data()
    }
}

/// `shorefix.format`, `shorefix.version`, `shorefix.camera`,
/// `shorefix.resolved` (`resolved`, [`crate::ResolvedCamera::to_text`]),
/// `shorefix.origin` and `shorefix.checksum` (a placeholder until the blocks
/// are written).
pub(crate) fn base_attributes(
    camera_toml: &str,
    resolved: &str,
    origin: Geodetic,
) -> LayerAttributes {
    let mut attributes = LayerAttributes::default();
    attributes.other.insert(
        Text::from(crate::ATTR_FORMAT),
        AttributeValue::I32(crate::MAP_FORMAT),
    );
    attributes.other.insert(
        Text::from(crate::ATTR_RESOLVED),
        AttributeValue::Text(Text::from_slice_unchecked(resolved.as_bytes())),
    );
    attributes.other.insert(
        Text::from(ATTR_CHECKSUM),
        AttributeValue::Text(Text::from(PLACEHOLDER)),
    );
    attributes.other.insert(
        Text::from(ATTR_VERSION),
        AttributeValue::Text(Text::from_slice_unchecked(
            shorefix_core::VERSION.as_bytes(),
        )),
    );
    // OpenEXR strings are byte strings; the camera text goes in as UTF-8.
    attributes.other.insert(
        Text::from(ATTR_CAMERA),
        AttributeValue::Text(Text::from_slice_unchecked(camera_toml.as_bytes())),
    );
    let mut v3d = SmallVec::<[u8; 16]>::new();
    for x in [origin.lat_deg, origin.lon_deg, origin.h_m] {
        v3d.extend_from_slice(&x.to_le_bytes());
    }
    attributes.other.insert(
        Text::from(ATTR_ORIGIN),
        AttributeValue::Custom {
            kind: Text::from_slice_unchecked(V3D),
            bytes: v3d,
        },
    );
    attributes
}

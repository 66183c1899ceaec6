//! The map file (`docs/map.md`): its schema ([`schema`]), the writers
//! ([`write`], [`levels`], each through [`atomic`]), the block pipeline every writer uses ([`blocks`]) and the
//! ZIP block encoder ([`zip`]). The reader is `crate::read`.

mod atomic;
mod blocks;
mod levels;
mod schema;
mod write;
mod zip;

pub(crate) use blocks::exr_message;
pub use levels::write_exr_levels;
pub use schema::{
    camera_at_height, MapHeader, MapLayer, MapLevel, ATTR_CAMERA, ATTR_LEVEL, ATTR_LEVEL_H,
    ATTR_ORIGIN, ATTR_VERSION,
};
pub(crate) use schema::{ORIGIN_TOL_DEG, ORIGIN_TOL_M, V3D};
pub use write::{
    write_cpu_exr, write_exr, write_exr_camera, write_exr_codec, write_exr_with_progress,
};
pub use zip::ZipCodec;

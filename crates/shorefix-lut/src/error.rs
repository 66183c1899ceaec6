//! The error of every fallible map operation.

use std::fmt;

/// Why a map could not be generated, written or read. Each message is one
/// line naming what is wrong (the file, channel, attribute or size); the
/// variant says which kind of problem it is.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum LutError {
    /// Reading or writing the file failed (the message names the path).
    Io(String),
    /// The file is not a readable OpenEXR map: not EXR, corrupt or truncated.
    Format(String),
    /// The channel set or a channel's sample type is not a lookup map's
    /// (`docs/map.md`).
    Channels(String),
    /// The map's or a buffer's size does not match.
    Size(String),
    /// A `shorefix.*` header attribute is missing, of the wrong type or
    /// inconsistent.
    Attribute(String),
    /// A compression that is not lossless for f32, or unknown.
    Compression(String),
    /// The embedded camera could not be loaded.
    Camera(String),
}

impl fmt::Display for LutError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (LutError::Io(m)
        | LutError::Format(m)
        | LutError::Channels(m)
        | LutError::Size(m)
        | LutError::Attribute(m)
        | LutError::Compression(m)
        | LutError::Camera(m)) = self;
        f.write_str(m)
    }
}

impl std::error::Error for LutError {}

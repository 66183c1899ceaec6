//! Lossless compressions only (a map must read back bit for bit).

use std::fmt;
use std::str::FromStr;

use exr::prelude::Compression;

use crate::LutError;

/// The compressions a map may use: every one is lossless for f32 (the
/// round-trip tests check each bit). PXR24 rounds f32 to 24 bits (15 bits of
/// mantissa: 110 m of latitude) and B44/DWA are lossy, so they are refused.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum MapCompression {
    /// Uncompressed.
    None,
    /// Run-length encoding.
    Rle,
    /// zlib, one scanline per block (OpenEXR `ZIPS`).
    Zips,
    /// zlib, 16 scanlines per block (OpenEXR `ZIP`): the default.
    #[default]
    Zip,
    /// Wavelet + Huffman, 32 scanlines per block (lossless).
    Piz,
}

impl MapCompression {
    /// Every accepted compression.
    pub const ALL: [MapCompression; 5] = [
        MapCompression::None,
        MapCompression::Rle,
        MapCompression::Zips,
        MapCompression::Zip,
        MapCompression::Piz,
    ];

    /// Lower-case name, as the CLI takes it.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            MapCompression::None => "none",
            MapCompression::Rle => "rle",
            MapCompression::Zips => "zips",
            MapCompression::Zip => "zip",
            MapCompression::Piz => "piz",
        }
    }

    /// The exr crate's value.
    #[must_use]
    pub fn to_exr(self) -> Compression {
        match self {
            MapCompression::None => Compression::Uncompressed,
            MapCompression::Rle => Compression::RLE,
            MapCompression::Zips => Compression::ZIP1,
            MapCompression::Zip => Compression::ZIP16,
            MapCompression::Piz => Compression::PIZ,
        }
    }

    /// The map compression of a file's compression; lossy ones are an error.
    pub fn from_exr(c: Compression) -> Result<Self, LutError> {
        Ok(match c {
            Compression::Uncompressed => MapCompression::None,
            Compression::RLE => MapCompression::Rle,
            Compression::ZIP1 => MapCompression::Zips,
            Compression::ZIP16 => MapCompression::Zip,
            Compression::PIZ => MapCompression::Piz,
            other => {
                let name = match other {
                    Compression::PXR24 => "pxr24",
                    Compression::B44 => "b44",
                    Compression::B44A => "b44a",
                    Compression::DWAA(_) => "dwaa",
                    Compression::DWAB(_) => "dwab",
                    Compression::HTJ2K32 => "htj2k32",
                    Compression::HTJ2K256 => "htj2k256",
                    _ => "unknown",
                };
                return Err(refused(name));
            }
        })
    }
}

fn refused(name: &str) -> LutError {
    let upper = name.to_ascii_uppercase();
    let why = if upper.starts_with("PXR24") {
        "PXR24 rounds f32 to 24 bits (110 m of latitude)"
    } else if upper.starts_with("B44") || upper.starts_with("DWA") {
        "it is lossy"
    } else {
        "not one of the compressions lookup maps use"
    };
    LutError::Compression(format!(
        "compression {upper} refused: {why}; lookup maps use lossless zip (default), none, rle, zips or piz"
    ))
}

impl fmt::Display for MapCompression {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for MapCompression {
    type Err = LutError;

    /// Case-insensitive name; PXR24, B44, B44A, DWAA and DWAB are refused
    /// with the reason, anything else is unknown.
    fn from_str(s: &str) -> Result<Self, LutError> {
        let lower = s.to_ascii_lowercase();
        if let Some(c) = MapCompression::ALL.into_iter().find(|c| c.name() == lower) {
            return Ok(c);
        }
        match lower.as_str() {
            "pxr24" | "b44" | "b44a" | "dwaa" | "dwab" | "dwa" => Err(refused(s)),
            _ => Err(LutError::Compression(format!(
                "unknown compression {s:?} (zip, none, rle, zips or piz)"
            ))),
        }
    }
}

#[cfg(test)]
#[allow(clippy::expect_used, clippy::unwrap_used, clippy::panic)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_lossy_ones_are_refused() {
        for c in MapCompression::ALL {
            assert_eq!(c.name().parse::<MapCompression>(), Ok(c));
            assert_eq!(MapCompression::from_exr(c.to_exr()), Ok(c));
        }
        assert_eq!("ZIP".parse::<MapCompression>(), Ok(MapCompression::Zip));
        for lossy in ["pxr24", "B44", "b44a", "dwaa", "DWAB"] {
            let e = lossy.parse::<MapCompression>().err().map(|e| e.to_string());
            let e = e.unwrap_or_default();
            assert!(e.contains("refused"), "{lossy}: {e}");
        }
        let e = "lzw".parse::<MapCompression>().err().map(|e| e.to_string());
        assert!(e.unwrap_or_default().contains("unknown compression"));
        assert!(MapCompression::from_exr(Compression::PXR24).is_err());
        assert!(MapCompression::from_exr(Compression::B44).is_err());
    }
}

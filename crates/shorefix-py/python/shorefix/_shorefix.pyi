"""Type stubs of the extension module (see the docstrings at run time and
docs/python.md). Units: degrees, metres, pixels; heights ellipsoidal."""

import os
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

ArrayLike = npt.ArrayLike
F64 = npt.NDArray[np.float64]
I8 = npt.NDArray[np.int8]
PathLike = Union[str, os.PathLike[str]]

__version__: str

STATUS_OK: int
STATUS_ABOVE_HORIZON: int
STATUS_BEHIND_CAMERA: int
STATUS_OUTSIDE_IMAGE: int
STATUS_NO_CONVERGENCE: int
STATUS_INVALID_INPUT: int
STATUS_NO_INTERSECTION: int
STATUS_LEVEL_OUT_OF_RANGE: int

def status_name(code: int) -> str:
    """The status word of a code (0 -> "ok"); ValueError for no such code."""

class Located:
    """Camera.locate's arrays, all of the inputs' broadcast shape; NaN where
    status is not OK. Also items: res["lat"], dict(res)."""

    status: I8
    lat: F64
    """Geodetic latitude, degrees."""
    lon: F64
    """Longitude, degrees in (-180, 180]."""
    h: F64
    """Ellipsoidal height of the water point, metres."""
    east: F64
    """East of Camera.frame_origin, metres."""
    north: F64
    """North of Camera.frame_origin, metres."""
    range: F64
    """Straight-line distance from the camera, metres."""
    footprint_along: F64
    """The pixel's ground extent along the line of sight, metres."""
    footprint_cross: F64
    """The pixel's ground extent across the line of sight, metres."""
    d_east_d_level: F64
    """How far the fix moves east per metre the water rises, m/m."""
    d_north_d_level: F64
    """How far the fix moves north per metre the water rises, m/m."""
    sigma_along: Optional[F64]
    """1-sigma along the line of sight, metres (None without [uncertainty])."""
    sigma_cross: Optional[F64]
    """1-sigma across the line of sight, metres (None without [uncertainty])."""
    @property
    def shape(self) -> List[int]: ...
    def keys(self) -> List[str]: ...
    def __getitem__(self, name: str) -> npt.NDArray[Any]: ...
    def __contains__(self, name: str) -> bool: ...

class Sampled:
    """Lut.sample's arrays, all of the inputs' broadcast shape; NaN where
    status is not OK."""

    status: I8
    lat: F64
    lon: F64
    h: F64
    east: F64
    north: F64
    range: F64
    footprint_along: F64
    footprint_cross: F64
    @property
    def shape(self) -> List[int]: ...
    def keys(self) -> List[str]: ...
    def __getitem__(self, name: str) -> npt.NDArray[Any]: ...
    def __contains__(self, name: str) -> bool: ...

class Camera:
    """A validated camera file (docs/camera-file.md). Immutable."""

    @staticmethod
    def from_file(path: PathLike) -> "Camera":
        """Load a camera file; OSError if unreadable, ValueError naming the key."""
    @staticmethod
    def from_toml(text: str) -> "Camera":
        """A camera from camera-file text; ValueError naming the key."""
    @property
    def toml(self) -> str: ...
    @property
    def width(self) -> int: ...
    @property
    def height(self) -> int: ...
    @property
    def fx(self) -> float: ...
    @property
    def fy(self) -> float: ...
    @property
    def cx(self) -> float: ...
    @property
    def cy(self) -> float: ...
    @property
    def skew(self) -> float: ...
    @property
    def distortion(self) -> List[float]:
        """OpenCV order k1 k2 p1 p2 k3 k4 k5 k6."""
    @property
    def position(self) -> Tuple[float, float, float]:
        """The projection centre (lat, lon degrees, ellipsoidal h metres)."""
    @property
    def surface_height(self) -> float:
        """The water's ellipsoidal height, metres."""
    @property
    def frame_origin(self) -> Tuple[float, float, float]:
        """Origin of east/north: (lat, lon, h), the camera's nadir on the water."""
    @property
    def uncertainty(self) -> Optional[List[Tuple[str, float]]]:
        """The [uncertainty] table's sigma, or None."""
    def locate(self, u: ArrayLike, v: ArrayLike) -> Located:
        """Pixels (u right, v down) -> positions on the water, broadcast."""
    def project(
        self, lat: ArrayLike, lon: ArrayLike, h: Optional[ArrayLike] = None
    ) -> Tuple[F64, F64, I8]:
        """Positions (degrees; h ellipsoidal metres, default the water) -> (u, v, status)."""
    def calibrate(
        self,
        points: Union[PathLike, Dict[str, ArrayLike], np.ndarray],
        free: Sequence[str] = (),
        horizon: Optional[Union[Dict[str, ArrayLike], np.ndarray]] = None,
    ) -> Tuple["Camera", Dict[str, Any]]:
        """Calibrate from control (and horizon) points: (camera, report)."""

class Lut:
    """A lookup map (OpenEXR, docs/map.md), validated when opened."""

    @staticmethod
    def open(path: PathLike) -> "Lut":
        """Open a map; OSError if unreadable, ValueError if not a valid map."""
    @property
    def width(self) -> int: ...
    @property
    def height(self) -> int: ...
    @property
    def levels(self) -> List[Tuple[float, float]]:
        """(level, ellipsoidal height) of each layer, metres; one for a single layer."""
    def sample(self, u: ArrayLike, v: ArrayLike) -> Sampled:
        """Bilinear samples at sub-pixels (u, v), broadcast."""
    def sample_at_level(self, u: ArrayLike, v: ArrayLike, level: ArrayLike) -> Sampled:
        """Samples of a layered map at a water level (metres), broadcast."""

def write_lut(
    camera: Camera, path: PathLike, backend: str = "auto", compression: str = "zip"
) -> Dict[str, Any]:
    """Write the camera's lookup map (backend auto|gpu|cpu; compression
    zip|none|rle|zips|piz); returns a summary dict."""

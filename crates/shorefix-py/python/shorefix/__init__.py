"""shorefix: a fixed shore camera's pixel <-> latitude/longitude on the sea.

The Rust core on numpy arrays (docs/python.md). Conventions
(docs/conventions.md): pixels (u right, v down, the top-left pixel's centre
is (0, 0)); latitude and longitude in degrees (geodetic, south and west
negative); heights ellipsoidal, in metres; east/north in metres in the ENU
frame at the camera's nadir on the water (``Camera.frame_origin``).

    >>> import numpy as np, shorefix
    >>> cam = shorefix.Camera.from_file("examples/cameras/gdynia.toml")
    >>> fix = cam.locate(np.array([960.0, 960.0]), np.array([700.0, 10.0]))
    >>> [shorefix.status_name(s) for s in fix.status]
    ['ok', 'above_horizon']

Every batch call iterates in Rust with the GIL released. Errors carry the
command line's one-line messages: ValueError for a bad value (the message
names the camera-file key or the argument), OSError for a file that cannot
be read or written.
"""

import enum as _enum

from ._shorefix import (
    STATUS_ABOVE_HORIZON,
    STATUS_BEHIND_CAMERA,
    STATUS_INVALID_INPUT,
    STATUS_LEVEL_OUT_OF_RANGE,
    STATUS_NO_CONVERGENCE,
    STATUS_NO_INTERSECTION,
    STATUS_OK,
    STATUS_OUTSIDE_IMAGE,
    Camera,
    Located,
    Lut,
    Sampled,
    __version__,
    status_name,
    write_lut,
)


class Status(_enum.IntEnum):
    """The int8 status codes of the ``status`` arrays; ``str(Status(c))`` is
    the command line's status word (``status_name``)."""

    OK = STATUS_OK
    ABOVE_HORIZON = STATUS_ABOVE_HORIZON
    BEHIND_CAMERA = STATUS_BEHIND_CAMERA
    OUTSIDE_IMAGE = STATUS_OUTSIDE_IMAGE
    NO_CONVERGENCE = STATUS_NO_CONVERGENCE
    INVALID_INPUT = STATUS_INVALID_INPUT
    NO_INTERSECTION = STATUS_NO_INTERSECTION
    LEVEL_OUT_OF_RANGE = STATUS_LEVEL_OUT_OF_RANGE

    def __str__(self) -> str:
        return status_name(int(self))


__all__ = [
    "Camera",
    "Located",
    "Lut",
    "Sampled",
    "Status",
    "status_name",
    "write_lut",
    "STATUS_OK",
    "STATUS_ABOVE_HORIZON",
    "STATUS_BEHIND_CAMERA",
    "STATUS_OUTSIDE_IMAGE",
    "STATUS_NO_CONVERGENCE",
    "STATUS_INVALID_INPUT",
    "STATUS_NO_INTERSECTION",
    "STATUS_LEVEL_OUT_OF_RANGE",
    "__version__",
]

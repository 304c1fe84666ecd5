"""numpy arrays as iseam_image views; image files; the sampler.

An image is an H x W x C (or H x W, one channel) numpy array of uint8, uint16,
float16 or float32 in native byte order, row 0 the top row as in image files
(iseam.h §2). Rows may be strided (a view of a larger image: row_pitch is the
row stride); the pixels of one row must be packed, since iseam_image has no
pixel stride. Nothing is copied to pass an array to the library.
"""

import ctypes
import enum

import numpy as np

from .errors import InvalidArgumentError
from .ffi import Image, Resource, as_uint, borrowed_array, fsencode, lib
from .filters import as_filter


class Format(enum.IntEnum):
    UINT8 = 0
    UINT16 = 1
    HALF = 2
    FLOAT32 = 3


# Native byte order only: np.dtype(">u2") is a different key and is refused.
FORMAT_OF_DTYPE = {
    np.dtype(np.uint8): Format.UINT8,
    np.dtype(np.uint16): Format.UINT16,
    np.dtype(np.float16): Format.HALF,
    np.dtype(np.float32): Format.FLOAT32,
}
DTYPE_OF_FORMAT = {f: d for d, f in FORMAT_OF_DTYPE.items()}


def format_size(fmt):
    """Bytes of one channel of a Format (iseam_format_size); 0 if out of range."""
    return lib.iseam_format_size(int(fmt))


def image_format(array, name="image"):
    """(height, width, channels, Format) of an array the library can take, or a
    TypeError / ValueError that says what is wrong. Layout is not checked."""
    if not isinstance(array, np.ndarray):
        raise TypeError(f"{name} must be a numpy.ndarray, not {type(array).__name__}")
    fmt = FORMAT_OF_DTYPE.get(array.dtype)
    if fmt is None:
        raise TypeError(f"{name} has dtype {array.dtype.str if array.dtype.byteorder in '<>' else array.dtype}; "
                        f"iseam images are uint8, uint16, float16 or float32 in native byte order")
    if array.ndim == 3:
        h, w, c = array.shape
        if not 1 <= c <= 4:
            raise ValueError(f"{name} has {c} channels (shape {array.shape}); iseam images have 1 to 4")
    elif array.ndim == 2:
        (h, w), c = array.shape, 1
    else:
        raise ValueError(f"{name} must be H x W x C or H x W, got shape {array.shape}")
    if h == 0 or w == 0:
        raise ValueError(f"{name} is empty (shape {array.shape})")
    if h > 0xFFFFFFFF or w > 0xFFFFFFFF:
        raise ValueError(f"{name} is too large (shape {array.shape})")
    return h, w, c, fmt


def image_view(array, name="image", writable=False):
    """An iseam_image over `array`'s memory (no copy). The caller keeps `array`
    alive while the view is in use."""
    h, w, c, fmt = image_format(array, name)
    item = array.itemsize
    strides = array.strides
    row = w * c * item
    # A stride along an axis of length 1 is never used: numpy leaves it arbitrary.
    if c > 1 and strides[2] != item:
        raise ValueError(f"{name}: the channels of a pixel are not contiguous (strides {strides}); "
                         f"pass numpy.ascontiguousarray({name})")
    if w > 1 and strides[1] != c * item:
        raise ValueError(f"{name}: the pixels of a row are not contiguous (strides {strides}); iseam takes a row "
                         f"stride but no pixel stride: pass numpy.ascontiguousarray({name})")
    pitch = strides[0] if h > 1 else row
    if pitch < row:
        raise ValueError(f"{name}: row stride {strides[0]} is {'negative' if pitch < 0 else 'smaller than a row'} "
                         f"({row} bytes); pass numpy.ascontiguousarray({name})")
    if not array.flags.aligned:
        raise ValueError(f"{name} is not aligned to its {item}-byte items; pass a copy")
    if writable and not array.flags.writeable:
        raise ValueError(f"{name} is read-only")
    return Image(array.ctypes.data, w, h, c, fmt, pitch)


def read_image(path, level=0):
    """Reads an image file (PNG, TIFF, EXR, ... through OpenImageIO) as an
    H x W x C array of the file's format, C in 1..4 (extra channels dropped);
    level: a MIP level of a MIP-mapped file (iseam_image_read_level).
    The array owns the library's buffer: nothing is copied."""
    img = Image()
    lib.iseam_image_read_level(fsencode(path), as_uint(level, "level"), ctypes.byref(img))
    keep = Resource(img.data, lib.iseam_free)
    fmt = Format(img.format)
    dtype = DTYPE_OF_FORMAT[fmt]
    return borrowed_array(img.data, dtype, (img.height, img.width, img.channels), keep, writable=True)


def write_image(path, image):
    """Writes an H x W x C or H x W array; the file format follows the
    extension (temporary file + rename)."""
    view = image_view(image, "image")
    lib.iseam_image_write(fsencode(path), ctypes.byref(view))


def write_mip_chain(path, levels):
    """Writes a MIP chain (a list of arrays, level 0 first, each the next
    level's size) as one tiled, MIP-mapped .tx / .tif / .exr file
    (iseam_image_write_mip_chain)."""
    levels = list(levels)
    if not levels:
        raise InvalidArgumentError("write_mip_chain: no levels")
    views = (Image * len(levels))(*[image_view(im, f"levels[{k}]") for k, im in enumerate(levels)])
    lib.iseam_image_write_mip_chain(fsencode(path), views, len(levels))


def sample(image, filter, x, y):
    """The library's sampler at texel-space point (x, y) (iseam.h: texel (i, j)
    at (i, j) for bilinear / bicubic, at (i+½, j+½) for nearest / biquadratic,
    j counting from the bottom row). Returns C float32 values (uint8 and uint16
    normalised to [0, 1])."""
    view = image_view(image, "image")
    out = np.empty(view.channels, np.float32)
    lib.iseam_sample(ctypes.byref(view), as_filter(filter), float(x), float(y),
                     out.ctypes.data_as(ctypes.POINTER(ctypes.c_float)))
    return out

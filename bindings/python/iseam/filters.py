"""iseam_filter: the four magnification filters (DESIGN.md §2)."""

import ctypes
import enum

from .ffi import c_enum, lib


class Filter(enum.IntEnum):
    NEAREST = 0
    BILINEAR = 1
    BIQUADRATIC = 2
    BICUBIC = 3
    INVALID = -1  # what the library's accessors answer for a NULL handle; never accepted

    def __str__(self):
        return filter_name(self) or "invalid"


def filter_name(value):
    """The library's name of a filter ("bicubic"), or None if out of range."""
    raw = lib.iseam_filter_name(int(value))
    return raw.decode() if raw else None


def as_filter(value):
    """A Filter from a Filter, an int or a name ("bilinear"): names are parsed by
    the library, so they are defined in one place."""
    if isinstance(value, str):
        out = c_enum()
        lib.iseam_filter_parse(value.encode(), ctypes.byref(out))
        return Filter(out.value)
    if isinstance(value, int) and not isinstance(value, bool):
        if Filter.NEAREST <= value <= Filter.BICUBIC:
            return Filter(value)
        raise ValueError(f"unknown filter {value} (expected 0..3)")
    raise TypeError(f"filter must be a name, an int or iseam.Filter, not {type(value).__name__}")

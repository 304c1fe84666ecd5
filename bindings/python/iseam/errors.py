"""iseam_status as exceptions.

Every failed C call raises a subclass of iseam.Error carrying `.status` (an
iseam.Status) and `.message` (iseam_last_error() of that call, which names the
file, line, facet or edge). Where a builtin exception means the same thing the
class derives from it too, so `except ValueError` and `except OSError` work.
"""

import enum


class Status(enum.IntEnum):
    OK = 0
    INVALID_ARGUMENT = 1
    IO_ERROR = 2
    INVALID_MESH = 3
    NOT_GRID_PRESERVING = 4
    LIMIT_EXCEEDED = 5
    INVALID_STITCH_MAP = 6
    SIZE_MISMATCH = 7
    CANCELLED = 8
    OUT_OF_MEMORY = 9
    NO_DEVICE = 10
    DEVICE_ERROR = 11
    INTERNAL_ERROR = 12
    UNSUPPORTED = 13


class Error(Exception):
    """A failed iseam call: `.status` and the library's `.message`."""

    status = None

    def __init__(self, message, status=None):
        if status is not None:
            self.status = status
        self.message = message
        name = f"ISEAM_STATUS_{self.status.name}" if isinstance(self.status, Status) else f"status {self.status}"
        super().__init__(f"{message} ({name})" if message else name)


class LibraryError(ImportError):
    """The shared library cannot be found, or is not the version the bindings were written for."""


class InvalidArgumentError(Error, ValueError):
    status = Status.INVALID_ARGUMENT


class IoError(Error, OSError):
    status = Status.IO_ERROR


class InvalidMeshError(Error, ValueError):
    status = Status.INVALID_MESH


class NotGridPreservingError(InvalidMeshError):
    status = Status.NOT_GRID_PRESERVING


class LimitExceededError(Error):
    status = Status.LIMIT_EXCEEDED


class InvalidStitchMapError(Error, ValueError):
    status = Status.INVALID_STITCH_MAP


class SizeMismatchError(Error, ValueError):
    status = Status.SIZE_MISMATCH


class CancelledError(Error):
    status = Status.CANCELLED


class OutOfMemoryError(Error, MemoryError):
    status = Status.OUT_OF_MEMORY


class NoDeviceError(Error):
    status = Status.NO_DEVICE


class DeviceError(Error):
    status = Status.DEVICE_ERROR


class InternalError(Error):
    status = Status.INTERNAL_ERROR


class UnsupportedError(Error):
    """A feature this build of the library lacks (file formats: built with ISEAM_WITH_IO=OFF)."""

    status = Status.UNSUPPORTED


_BY_STATUS = {cls.status: cls for cls in (InvalidArgumentError, IoError, InvalidMeshError, NotGridPreservingError,
                                           LimitExceededError, InvalidStitchMapError, SizeMismatchError,
                                           CancelledError, OutOfMemoryError, NoDeviceError, DeviceError,
                                           InternalError, UnsupportedError)}


def error_for_status(status, message):
    """The exception for a nonzero iseam_status (unknown codes give a plain Error)."""
    try:
        status = Status(status)
    except ValueError:
        return Error(message, status)
    return _BY_STATUS[status](message)

"""The OpenCL runtime (iseam.h "Runtime (OpenCL)"): devices, a runtime on one
device, stitch maps uploaded to it, stitching host images or cl_mem buffers.

    rt = iseam.Runtime()                      # GPU if any, else CPU
    rt.apply(atlas.stitch_map, image, out=image)

No OpenCL platform, or a library built without the runtime: NoDeviceError;
StitchMap.apply() without a runtime gives the same bits on the CPU.
"""

import ctypes
import enum
import weakref
from dataclasses import dataclass

from .ffi import (ClImage, DeviceInfo, DeviceMapRef, ObjectRef, RuntimeInfo, RuntimeRef, init_struct, lib)
from .images import DTYPE_OF_FORMAT, FORMAT_OF_DTYPE, Format
from .stitch import StitchMap, _u32, as_rects, mip_chain_into, stitch_into, stitch_options


class DeviceType(enum.IntEnum):
    DEFAULT = 0      # the first GPU, else the first CPU, else the first device
    GPU = 1
    CPU = 2
    ACCELERATOR = 3
    ANY = 4


def as_device_type(value):
    if isinstance(value, str):
        try:
            return DeviceType[value.upper()]
        except KeyError:
            raise ValueError(f"unknown device type {value!r} (expected one of "
                             f"{', '.join(t.name.lower() for t in DeviceType)})") from None
    return DeviceType(value)


@dataclass(frozen=True)
class Device:
    index: int            # position in the device list (platform order, then device order)
    type: DeviceType
    name: str
    platform: str
    version: str
    compute_units: int
    global_memory: int    # bytes


@dataclass(frozen=True)
class RuntimeInformation:
    device: Device
    owns_context: bool    # False for a runtime on the application's own context
    program_reused: bool  # the OpenCL program was already built for this context and device
    program_builds: int   # programs this process has built so far
    context: int          # cl_context, borrowed
    command_queue: int    # cl_command_queue, borrowed


def _device(info):
    text = lambda b: b.decode("utf-8", "replace")  # noqa: E731
    return Device(info.index, DeviceType(info.type), text(info.name), text(info.platform), text(info.version),
                  info.compute_units, info.global_memory)


def devices():
    """Every OpenCL device on every platform ([] when there is no platform)."""
    count = ctypes.c_size_t()
    lib.iseam_device_count(ctypes.byref(count))
    out = []
    for i in range(count.value):
        info = DeviceInfo()
        info.struct_size = ctypes.sizeof(DeviceInfo)
        lib.iseam_device_get_info(i, ctypes.byref(info))
        out.append(_device(info))
    return out


def _cl_handle(value, what):
    """A cl_* handle from an int or an object with .int_ptr (pyopencl)."""
    value = getattr(value, "int_ptr", value)
    if not isinstance(value, int) or value <= 0:
        raise TypeError(f"{what} must be a non-NULL OpenCL handle (an int or an object with .int_ptr)")
    return value


class DeviceMap(ObjectRef):
    """A stitch map in a runtime's device buffers (iseam_device_map). Usable by
    runtimes on the same cl_context; may outlive the runtime."""

    _destroy = "iseam_device_map_destroy"

    def __init__(self, ptr, info):
        super().__init__(ptr)
        self._info = info

    @property
    def info(self):
        """The StitchMapInfo of the map it was uploaded from."""
        return self._info

    def level_size(self, level):
        return max(1, self._info.height >> level), max(1, self._info.width >> level)


class Runtime(ObjectRef):
    """An OpenCL context and in-order queue on one device, with the program
    built (or reused). Use from one thread at a time."""

    _destroy = "iseam_runtime_destroy"

    def __init__(self, device_type=None, device_index=None, device_name=None, _ptr=None):
        if _ptr is None:
            options = init_struct("iseam_runtime_options_init")
            if device_type is not None:
                options.device_type = as_device_type(device_type)
            if device_index is not None:
                if isinstance(device_index, bool) or not isinstance(device_index, int) or \
                        not 0 <= device_index < 2 ** 31:
                    raise ValueError(f"device_index must be an int in [0, 2**31), not {device_index!r}")
                options.device_index = device_index
            if device_name is not None:
                name = device_name.encode()  # kept alive until the call returns
                options.device_name = name
            _ptr = RuntimeRef()
            lib.iseam_runtime_create(ctypes.byref(options), ctypes.byref(_ptr))
        super().__init__(_ptr)
        self._uploads = weakref.WeakKeyDictionary()

    @classmethod
    def from_cl(cls, context, command_queue):
        """A runtime on the application's own cl_context and in-order
        cl_command_queue (ints, or pyopencl objects); both are retained."""
        ptr = RuntimeRef()
        lib.iseam_runtime_create_from_cl(_cl_handle(context, "context"), _cl_handle(command_queue, "command_queue"),
                                         ctypes.byref(ptr))
        return cls(_ptr=ptr)

    @property
    def info(self):
        s = RuntimeInfo()
        s.struct_size = ctypes.sizeof(RuntimeInfo)
        lib.iseam_runtime_get_info(self._ptr, ctypes.byref(s))
        return RuntimeInformation(_device(s.device), bool(s.owns_context), bool(s.program_reused), s.program_builds,
                                  s.context or 0, s.command_queue or 0)

    @property
    def device(self):
        return self.info.device

    def upload(self, stitch_map):
        """Copies every level and wave of a StitchMap into device buffers."""
        if not isinstance(stitch_map, StitchMap):
            raise TypeError(f"upload() takes an iseam.StitchMap, not {type(stitch_map).__name__}")
        ptr = DeviceMapRef()
        lib.iseam_runtime_upload(self._ptr, stitch_map._ptr, ctypes.byref(ptr))
        return DeviceMap(ptr, stitch_map.info)

    def _device_map(self, stitch_map):
        if isinstance(stitch_map, DeviceMap):
            return stitch_map
        dmap = self._uploads.get(stitch_map)
        if dmap is None or dmap.closed:
            dmap = self._uploads[stitch_map] = self.upload(stitch_map)
        return dmap

    def apply(self, stitch_map, image, level=0, out=None, srgb=False, region=None, regions=None):
        """Like StitchMap.apply(), on the device: returns when the result is in
        host memory. stitch_map: a DeviceMap, or a StitchMap (uploaded on first
        use and kept for as long as the StitchMap lives). region / regions:
        partial re-stitch, as in StitchMap.apply()."""
        dmap = self._device_map(stitch_map)
        rt, dptr = self._ptr, dmap._ptr
        rects = as_rects(region, regions)
        if rects is None:
            return stitch_into(image, out, level, srgb, dmap.level_size,
                               lambda lvl, view, opts: lib.iseam_runtime_apply(rt, dptr, lvl, view, opts))
        return stitch_into(image, out, level, srgb, dmap.level_size,
                           lambda lvl, view, opts: lib.iseam_runtime_apply_region(rt, dptr, lvl, view, rects[0],
                                                                                  rects[1], opts))

    def apply_mip_chain(self, stitch_map, image, count=None, srgb=False):
        """Like StitchMap.apply_mip_chain(), on the device, bit for bit the
        same: level 0 is uploaded once, every level downsampled and stitched
        there and read back into the returned arrays. stitch_map: a DeviceMap
        or a StitchMap (uploaded on first use, as in apply())."""
        dmap = self._device_map(stitch_map)
        rt, dptr = self._ptr, dmap._ptr
        return mip_chain_into(image, count, srgb,
                              lambda views, n, opts: lib.iseam_runtime_apply_mip_chain(rt, dptr, views, n, opts))

    def apply_cl_buffer(self, stitch_map, buffer, width, height, channels, format, *, offset=0, row_pitch=0,
                        level=0, srgb=False, region=None, regions=None):
        """Enqueues a stitch of an image in a cl_mem buffer of this runtime's
        context and returns without waiting (see finish()). format: an
        iseam.Format or a numpy dtype. region / regions: partial re-stitch,
        as in StitchMap.apply()."""
        dmap = self._device_map(stitch_map)
        if not isinstance(format, Format):
            import numpy as np

            fmt = FORMAT_OF_DTYPE.get(np.dtype(format)) if not isinstance(format, int) else Format(format)
            if fmt is None:
                raise TypeError(f"format {format!r}: expected an iseam.Format or one of "
                                f"{', '.join(str(d) for d in DTYPE_OF_FORMAT.values())}")
            format = fmt
        img = ClImage(_cl_handle(buffer, "buffer"), offset, _u32(width, "width"), _u32(height, "height"),
                      _u32(channels, "channels"), format, row_pitch)
        rects = as_rects(region, regions)
        if rects is None:
            lib.iseam_runtime_apply_cl_buffer(self._ptr, dmap._ptr, _u32(level, "level"), ctypes.byref(img),
                                              stitch_options(bool(srgb)))
        else:
            lib.iseam_runtime_apply_cl_buffer_region(self._ptr, dmap._ptr, _u32(level, "level"), ctypes.byref(img),
                                                     rects[0], rects[1], stitch_options(bool(srgb)))

    def finish(self):
        """Waits until everything enqueued on the runtime's queue has completed."""
        lib.iseam_runtime_finish(self._ptr)

    def __repr__(self):
        if self.closed:
            return "<iseam.Runtime closed>"
        d = self.device
        return f"<iseam.Runtime {d.name!r} ({d.type.name.lower()}, {d.platform})>"

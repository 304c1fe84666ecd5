"""The OpenCL runtime through the bindings: device list and choice, runtimes
on their own or the application's context, uploads, and stitches that match
the CPU reference bit for bit. Skipped only where no OpenCL device exists."""

import ctypes
import ctypes.util

import numpy as np
import pytest

import iseam
from iseam import ffi, models


@pytest.fixture(scope="module")
def runtime(library):
    try:
        if not iseam.devices():
            pytest.skip("no OpenCL device on this machine")
        rt = iseam.Runtime()
    except iseam.NoDeviceError as e:
        pytest.skip(f"no OpenCL runtime: {e}")
    yield rt
    rt.close()


@pytest.fixture(scope="module")
def bicubic_atlas(library):
    V, F, UV = models.cube_sphere(3)
    return iseam.build(positions=V, facets=F, uvs=models.randomize_gpp(F, UV, seed=2), filter="bicubic", scale=4)


def test_without_runtime_functions_raise_no_device():
    f = ffi._without_runtime("iseam_runtime_create", "/x/libiseam.so")
    with pytest.raises(iseam.NoDeviceError, match="built without the OpenCL runtime"):
        f(None, None)


def test_devices_describe_themselves(runtime):
    devs = iseam.devices()
    assert [d.index for d in devs] == list(range(len(devs)))
    for d in devs:
        assert isinstance(d.type, iseam.DeviceType) and d.type != iseam.DeviceType.DEFAULT
        assert d.name and d.platform and d.version.startswith("OpenCL")
        assert d.compute_units >= 1 and d.global_memory > 0


def test_runtime_info(runtime):
    info = runtime.info
    assert info.owns_context and info.program_builds >= 1
    assert info.context and info.command_queue
    assert info.device in iseam.devices()
    assert runtime.device == info.device and info.device.name in repr(runtime)


def test_device_choice(runtime):
    first = iseam.devices()[0]
    with iseam.Runtime(device_index=0) as rt:
        assert rt.device == first
    with iseam.Runtime(device_type=first.type) as rt:
        assert rt.device.type == first.type
    with iseam.Runtime(device_name=first.name[:6].lower()) as rt:  # case-insensitive substring
        assert rt.device.name == first.name
    with pytest.raises(iseam.NoDeviceError):
        iseam.Runtime(device_name="no device is called this")
    with pytest.raises(iseam.NoDeviceError, match="index"):
        iseam.Runtime(device_index=len(iseam.devices()))
    with pytest.raises(ValueError, match="unknown device type"):
        iseam.Runtime(device_type="quantum")


def test_runtime_on_the_applications_context_reuses_the_program(runtime):
    info = runtime.info
    with iseam.Runtime.from_cl(info.context, info.command_queue) as shared:
        si = shared.info
        assert not si.owns_context and si.program_reused
        assert si.context == info.context and si.program_builds == info.program_builds
    with pytest.raises(TypeError):
        iseam.Runtime.from_cl(0, info.command_queue)


@pytest.mark.parametrize("dtype", [np.uint8, np.uint16, np.float16, np.float32])
@pytest.mark.parametrize("channels", [1, 3, 4])
def test_device_stitch_matches_the_reference_bit_for_bit(runtime, bicubic_atlas, dtype, channels):
    rng = np.random.default_rng(channels)
    shape = bicubic_atlas.shape + (channels,)
    if np.dtype(dtype).kind == "u":
        img = rng.integers(0, np.iinfo(dtype).max, shape, dtype=dtype, endpoint=True)
    else:
        img = rng.random(shape).astype(dtype)
    sm = bicubic_atlas.stitch_map
    cpu = sm.apply(img)
    gpu = sm.apply(img, runtime=runtime)
    assert not np.array_equal(cpu, img)
    assert cpu.view(np.uint8).tobytes() == gpu.view(np.uint8).tobytes()
    # In place, on strided rows, through an explicit upload.
    big = np.zeros((shape[0] * 2,) + shape[1:], dtype)
    view = big[::2]
    view[...] = img
    dmap = runtime.upload(sm)
    assert runtime.apply(dmap, view, out=view) is view
    assert np.array_equal(view, cpu) and not big[1::2].any()


def test_uploads_are_cached_per_stitch_map(runtime, bicubic_atlas):
    sm = bicubic_atlas.stitch_map
    img = np.zeros(bicubic_atlas.shape, np.float32)
    runtime.apply(sm, img, out=img)
    first = runtime._uploads[sm]
    runtime.apply(sm, img, out=img)
    assert runtime._uploads[sm] is first


def test_device_map_outlives_its_stitch_map_and_checks_sizes(runtime):
    W, H = 8, 4
    sm = iseam.StitchMap.create("nearest", W, H, [[([0], [0, 1], [W + 1], [1.0])]])
    dmap = runtime.upload(sm)
    sm.close()
    img = np.arange(W * H, dtype=np.float32).reshape(H, W)
    out = runtime.apply(dmap, img)
    assert out[0, 0] == img[1, 1] and np.array_equal(out[1:], img[1:])
    wrong = np.zeros((H, W + 1), np.float32)
    with pytest.raises(iseam.SizeMismatchError):
        runtime.apply(dmap, wrong, out=wrong)
    with pytest.raises(TypeError):
        runtime.upload("map.ism")


def opencl():
    name = ctypes.util.find_library("OpenCL")
    if not name:
        pytest.skip("no libOpenCL to make a cl_mem with")
    cl = ctypes.CDLL(name)
    cl.clCreateBuffer.restype = ctypes.c_void_p
    cl.clCreateBuffer.argtypes = [ctypes.c_void_p, ctypes.c_uint64, ctypes.c_size_t, ctypes.c_void_p,
                                  ctypes.POINTER(ctypes.c_int32)]
    cl.clEnqueueReadBuffer.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_uint32, ctypes.c_size_t,
                                       ctypes.c_size_t, ctypes.c_void_p, ctypes.c_uint32, ctypes.c_void_p,
                                       ctypes.c_void_p]
    cl.clReleaseMemObject.argtypes = [ctypes.c_void_p]
    return cl


def test_stitch_in_a_cl_buffer(runtime, bicubic_atlas):
    cl = opencl()
    info = runtime.info
    sm = bicubic_atlas.stitch_map
    h, w = bicubic_atlas.shape
    pitch = w * 4 + 16  # padded rows, after a 64-byte offset
    host = np.random.default_rng(9).integers(0, 256, 64 + h * pitch, dtype=np.uint8)
    err = ctypes.c_int32()
    CL_MEM_READ_WRITE, CL_MEM_COPY_HOST_PTR = 1 << 0, 1 << 5
    buf = cl.clCreateBuffer(info.context, CL_MEM_READ_WRITE | CL_MEM_COPY_HOST_PTR, host.nbytes, host.ctypes.data,
                            ctypes.byref(err))
    assert err.value == 0 and buf
    try:
        runtime.apply_cl_buffer(sm, buf, w, h, 1, np.uint8, offset=64, row_pitch=pitch)
        runtime.finish()
        back = np.empty_like(host)
        assert cl.clEnqueueReadBuffer(info.command_queue, buf, 1, 0, back.nbytes, back.ctypes.data, 0, None,
                                      None) == 0
    finally:
        cl.clReleaseMemObject(buf)
    image = host[64:].reshape(h, pitch)[:, :w]
    expected = sm.apply(image)
    assert np.array_equal(back[64:].reshape(h, pitch)[:, :w], expected)
    assert np.array_equal(back[:64], host[:64])  # nothing before the offset is touched
    with pytest.raises(TypeError, match="OpenCL handle"):
        runtime.apply_cl_buffer(sm, None, w, h, 1, np.uint8)
    with pytest.raises(TypeError, match="format"):
        runtime.apply_cl_buffer(sm, buf, w, h, 1, np.float64)


def test_region_restitch_in_a_cl_buffer(runtime, bicubic_atlas):
    """Partial re-stitch on the device: a stitched image changed in two
    rectangles, re-stitched by region in a cl_mem, equals a full stitch."""
    cl = opencl()
    info = runtime.info
    sm = bicubic_atlas.stitch_map
    h, w = bicubic_atlas.shape
    rng = np.random.default_rng(4)
    image = sm.apply(rng.integers(0, 256, (h, w), dtype=np.uint8))
    rects = [(3, 5, w // 3, h // 4), (w // 2, h // 2, w // 4, 7)]
    for x, y, rw, rh in rects:
        image[y:y + rh, x:x + rw] = rng.integers(0, 256, (rh, rw), dtype=np.uint8)
    expected = sm.apply(image)
    assert not np.array_equal(expected, image)  # the change reached constrained texels
    host = np.ascontiguousarray(image)
    err = ctypes.c_int32()
    buf = cl.clCreateBuffer(info.context, (1 << 0) | (1 << 5), host.nbytes, host.ctypes.data, ctypes.byref(err))
    assert err.value == 0 and buf
    try:
        runtime.apply_cl_buffer(sm, buf, w, h, 1, np.uint8, regions=rects)
        runtime.finish()
        back = np.empty_like(host)
        assert cl.clEnqueueReadBuffer(info.command_queue, buf, 1, 0, back.nbytes, back.ctypes.data, 0, None,
                                      None) == 0
    finally:
        cl.clReleaseMemObject(buf)
    assert np.array_equal(back, expected)

"""Stitch maps through the bindings: crafted with StitchMap.create, inspected,
serialised, applied to every pixel format and layout."""

import gc

import numpy as np
import pytest

import iseam

W, H = 8, 6


def crafted_map(levels=1):
    """Level 0: wave 0 copies texel 1 -> 0 and averages 2, 3 -> 4 (a weighted
    row); wave 1 copies 0 -> W (reading what wave 0 wrote). Level 1 (4 x 3):
    one copy 5 -> 6. Indices are memory order, row * W + column."""
    wave0 = iseam.Wave(dst=np.array([0, 4], np.uint32), offsets=np.array([0, 1, 3], np.uint32),
                       src=np.array([1, 2, 3], np.uint32), weights=np.array([1, 0.5, 0.5], np.float32))
    wave1 = ([W], [0, 1], [0], [1.0])
    per_level = [[wave0, wave1], [([6], [0, 1], [5], [1.0])]][:levels]
    return iseam.StitchMap.create("bilinear", W, H, per_level)


def expected_stitch(img):
    out = img.astype(np.float64).copy()
    flat = out.reshape(H * W, -1)
    flat[0] = flat[1]
    flat[4] = 0.5 * flat[2] + 0.5 * flat[3]
    flat[W] = flat[0]
    return flat.reshape(img.shape)


def test_create_and_info(library):
    m = crafted_map(levels=2)
    info = m.info
    assert (info.filter, info.width, info.height, info.levels) == (iseam.Filter.BILINEAR, W, H, 2)
    assert (info.waves, info.rows, info.terms) == (3, 4, 5)
    assert m.level_waves(0) == 2 and m.level_waves(1) == 1 and m.level_waves(2) == 0
    assert m.level_size(1) == (3, 4)


def test_waves_are_borrowed_views_of_the_map(library):
    m = crafted_map()
    w = m.wave(0, 0)
    assert list(w.dst) == [0, 4] and list(w.offsets) == [0, 1, 3] and list(w.src) == [1, 2, 3]
    assert list(w.weights) == [1.0, 0.5, 0.5]
    assert not w.dst.flags.writeable
    with pytest.raises(iseam.InvalidArgumentError, match="no wave 5 at level 0"):
        m.wave(0, 5)
    assert len(m.waves(0)) == 2
    m.close()
    gc.collect()
    assert list(w.src) == [1, 2, 3]  # the view keeps the map's memory alive after close()


def test_create_validates_like_a_loaded_map(library):
    with pytest.raises(iseam.InvalidStitchMapError):  # index past W * H
        iseam.StitchMap.create("nearest", W, H, [[([W * H], [0, 1], [0], [1.0])]])
    with pytest.raises(iseam.InvalidStitchMapError):  # reads what its own wave writes
        iseam.StitchMap.create("nearest", W, H, [[([1, 2], [0, 1, 2], [2, 0], [1.0, 1.0])]])
    with pytest.raises(ValueError, match="offsets has 3 entries"):
        iseam.StitchMap.create("nearest", W, H, [[([1], [0, 1, 1], [2], [1.0])]])
    with pytest.raises(TypeError):
        iseam.StitchMap.create("nearest", 8.0, H, [[]])
    with pytest.raises(ValueError):
        iseam.StitchMap.create("nearest", -1, H, [[]])


def test_bytes_round_trip(library):
    m = crafted_map(levels=2)
    data = m.to_bytes()
    assert data[:7] == b"ISEAMSM"
    m2 = iseam.StitchMap.from_bytes(data)
    assert m2.to_bytes() == data and m2.info == m.info
    assert iseam.StitchMap.from_bytes(bytearray(data)).info == m.info
    assert iseam.StitchMap.from_bytes(memoryview(data)).info == m.info


def test_save_and_load_round_trip(library, tmp_path):
    m = crafted_map(levels=2)
    m.save(tmp_path / "m.ism")
    assert (tmp_path / "m.ism").read_bytes() == m.to_bytes()
    loaded = iseam.StitchMap.load(str(tmp_path / "m.ism"))
    assert loaded.to_bytes() == m.to_bytes()


def test_corrupted_bytes_raise_invalid_stitch_map(library):
    data = bytearray(crafted_map().to_bytes())
    data[40] ^= 0xFF
    with pytest.raises(iseam.InvalidStitchMapError):
        iseam.StitchMap.from_bytes(bytes(data))
    for cut in (0, 5, len(data) - 1):
        with pytest.raises(iseam.InvalidStitchMapError):
            iseam.StitchMap.from_bytes(bytes(data[:cut]))


@pytest.mark.parametrize("dtype", [np.uint8, np.uint16, np.float16, np.float32])
@pytest.mark.parametrize("channels", [None, 1, 2, 3, 4])
def test_apply_returns_a_stitched_copy(library, rng, dtype, channels):
    shape = (H, W) if channels is None else (H, W, channels)
    if np.dtype(dtype).kind == "u":
        img = rng.integers(0, 200, shape, dtype=dtype)
    else:
        img = rng.random(shape).astype(dtype)
    before = img.copy()
    out = crafted_map().apply(img)
    assert np.array_equal(img, before)  # the input is left alone
    assert out.dtype == img.dtype and out.shape == img.shape
    flat_in, flat_out = img.reshape(H * W, -1), out.reshape(H * W, -1)
    assert np.array_equal(flat_out[0], flat_in[1]) and np.array_equal(flat_out[W], flat_in[1])  # copies: exact
    # The weighted row sums in float and rounds: within one step of the exact mean.
    step = 1.0 if np.dtype(dtype).kind == "u" else 1e-3
    assert np.allclose(out.astype(np.float64), expected_stitch(img), rtol=0, atol=step)
    untouched = np.ones(H * W, bool)
    untouched[[0, 4, W]] = False
    assert np.array_equal(out.reshape(H * W, -1)[untouched], img.reshape(H * W, -1)[untouched])


def test_apply_in_place_writes_into_the_array(library, rng):
    img = rng.random((H, W, 4)).astype(np.float32)
    expected = crafted_map().apply(img)
    address = img.ctypes.data
    out = crafted_map().apply(img, out=img)
    assert out is img and img.ctypes.data == address
    assert np.array_equal(img, expected)


def test_apply_in_place_on_strided_rows_touches_only_the_view(library, rng):
    # An atlas stored inside a larger image, one row in two: no copy is made.
    big = rng.integers(0, 255, (2 * H, W + 5, 3), dtype=np.uint8)
    view = big[::2, 2:2 + W]
    expected_view = crafted_map().apply(np.ascontiguousarray(view))
    outside = big.copy()
    crafted_map().apply(view, out=view)
    assert np.array_equal(view, expected_view)
    mask = np.ones(big.shape[:2], bool)
    mask[::2, 2:2 + W] = False
    assert np.array_equal(big[mask], outside[mask])


def test_apply_into_another_out_array(library, rng):
    img = rng.random((H, W)).astype(np.float32)
    out = np.empty_like(img)
    r = crafted_map().apply(img, out=out)
    assert r is out and np.array_equal(out, crafted_map().apply(img))


def test_apply_level_one(library, rng):
    img = rng.random((3, 4, 1)).astype(np.float32)
    out = crafted_map(levels=2).apply(img, level=1)
    assert out[1, 2, 0] == img[1, 1, 0]  # 5 -> 6 in a 4-wide level


def test_apply_size_mismatch_raises_and_leaves_image_untouched(library):
    img = np.arange(H * (W + 1), dtype=np.float32).reshape(H, W + 1)
    before = img.copy()
    with pytest.raises(iseam.SizeMismatchError, match="stitch map is 8x6"):
        crafted_map().apply(img, out=img)
    assert np.array_equal(img, before)
    out = np.zeros_like(img)
    with pytest.raises(iseam.SizeMismatchError):
        crafted_map().apply(before, out=out)
    assert not out.any()  # checked before the copy into out


def test_apply_layout_errors(library):
    m = crafted_map()
    with pytest.raises(TypeError, match="dtype"):
        m.apply(np.zeros((H, W), np.float64))
    with pytest.raises(ValueError, match="channels"):
        m.apply(np.zeros((H, W, 5), np.uint8))
    img = np.zeros((H, 2 * W, 4), np.uint8)
    with pytest.raises(ValueError, match="not contiguous"):
        m.apply(img[:, ::2], out=img[:, ::2])
    ro = np.zeros((H, W), np.uint8)
    ro.flags.writeable = False
    with pytest.raises(ValueError, match="read-only"):
        m.apply(ro, out=ro)
    assert m.apply(ro).flags.writeable  # a copy is fine
    assert np.array_equal(m.apply(img[:, ::2]), m.apply(np.ascontiguousarray(img[:, ::2])))
    with pytest.raises(TypeError, match="dtype"):
        m.apply(np.zeros((H, W), np.uint8), out=np.zeros((H, W), np.uint16))
    with pytest.raises(ValueError, match="shape"):
        m.apply(np.zeros((H, W), np.uint8), out=np.zeros((H, W, 1), np.uint8))
    with pytest.raises(ValueError):
        m.apply(np.zeros((H, W), np.uint8), level=-1)


def test_srgb_changes_only_weighted_rows(library, rng):
    img = rng.integers(0, 255, (H, W, 3), dtype=np.uint8)
    img.reshape(-1, 3)[2] = 0
    img.reshape(-1, 3)[3] = 255
    linear = crafted_map().apply(img)
    srgb = crafted_map().apply(img, srgb=True)
    assert np.array_equal(linear.reshape(-1, 3)[[0, W]], srgb.reshape(-1, 3)[[0, W]])  # copies: same bits
    assert linear.reshape(-1, 3)[4, 0] == 128
    assert srgb.reshape(-1, 3)[4, 0] > 180  # mid-grey in linear light is brighter in sRGB


def test_closed_map_refuses_use(library):
    m = crafted_map()
    with m:
        assert m.info.width == W
    assert m.closed
    with pytest.raises(ValueError, match="StitchMap is closed"):
        m.info
    m.close()  # idempotent

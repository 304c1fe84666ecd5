"""MIP chains through the bindings: iseam.downsample() against numpy written
from the header's words, StitchMap.apply_mip_chain() against downsample +
apply level by level on a crafted map of several levels, Runtime.apply_mip_chain()
bit for bit the same (where a device exists), and bad arguments raising."""

import numpy as np
import pytest

import iseam

DTYPES = [np.uint8, np.uint16, np.float16, np.float32]


def random_image(rng, shape, dtype):
    if np.dtype(dtype).kind == "u":
        return rng.integers(0, np.iinfo(dtype).max, size=shape, endpoint=True).astype(dtype)
    return (rng.random(shape) * 4 - 1).astype(dtype)


def srgb_tables():
    def to_linear(c):
        return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)

    decode = to_linear(np.arange(256) / 255.0).astype(np.float32)
    thresholds = to_linear((np.arange(1, 256) - 0.5) / 255.0).astype(np.float32)
    return decode, thresholds


def numpy_downsample(image, srgb=False):
    """The header's box filter: texels (2i, 2j) .. (2i+1, 2j+1), a side of 1
    repeated, an odd side's last row / column dropped."""
    h, w = image.shape[:2]
    ys0 = np.minimum(2 * np.arange(max(1, h // 2)), h - 1)
    xs0 = np.minimum(2 * np.arange(max(1, w // 2)), w - 1)
    ys1, xs1 = np.minimum(ys0 + 1, h - 1), np.minimum(xs0 + 1, w - 1)
    a, b = image[ys0][:, xs0], image[ys0][:, xs1]
    c, d = image[ys1][:, xs0], image[ys1][:, xs1]
    if image.dtype.kind == "u":
        out = ((a.astype(np.uint32) + b + c + d + 2) >> 2).astype(image.dtype)
        if srgb and image.dtype == np.uint8:
            decode, thresholds = srgb_tables()
            f = [decode[x] for x in (a, b, c, d)]
            linear = ((f[0] + f[1]) + (f[2] + f[3])) * np.float32(0.25)
            encoded = np.searchsorted(thresholds, linear, side="right").astype(np.uint8)
            colour = np.ones(image.shape[2:] or (1,), bool)
            if image.ndim == 3 and image.shape[2] == 4:
                colour[3] = False  # alpha stays linear
            out = np.where(colour if image.ndim == 3 else True, encoded, out)
        return out
    f = [x.astype(np.float32) for x in (a, b, c, d)]
    return (((f[0] + f[1]) + (f[2] + f[3])) * np.float32(0.25)).astype(image.dtype)


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("shape", [(1, 1), (1, 7, 3), (7, 1, 1), (5, 3, 4), (16, 9, 2), (33, 17), (12, 20, 4)])
def test_downsample_matches_numpy(library, rng, dtype, shape):
    image = random_image(rng, shape, dtype)
    before = image.copy()
    for srgb in (False, True):
        got = iseam.downsample(image, srgb=srgb)
        want = numpy_downsample(image, srgb=srgb)
        assert got.dtype == image.dtype and got.shape == want.shape
        assert got.tobytes() == want.tobytes(), f"srgb {srgb}"
    assert image.tobytes() == before.tobytes()


def test_downsample_of_views(library, rng):
    big = random_image(rng, (20, 30, 4), np.uint8)
    rows = big[2:17, 3:24]  # strided rows: passed as they are
    assert iseam.downsample(rows).tobytes() == numpy_downsample(rows).tobytes()
    pixels = big[:, ::2]  # a pixel stride: a packed copy is made
    assert iseam.downsample(pixels).tobytes() == numpy_downsample(pixels).tobytes()


def test_mip_level_count(library):
    assert iseam.mip_level_count(1, 1) == 1
    assert iseam.mip_level_count(37, 21) == 6
    assert iseam.mip_level_count(1024, 1) == 11
    assert iseam.mip_level_count(0, 4) == 0


def crafted_map(rng, width, height, levels):
    """Per level two waves: weighted rows reading free texels, then copies
    reading free texels or wave 0's results."""
    per_level = []
    for level in range(levels):
        w, h = max(1, width >> level), max(1, height >> level)
        n = w * h
        order = rng.permutation(n).astype(np.uint32)
        rows0, rows1 = order[: n // 5], order[n // 5: n // 5 + n // 10]
        free = order[n // 5 + n // 10:]
        counts = rng.integers(1, 5, size=rows0.size)
        offsets = np.concatenate([[0], np.cumsum(counts)]).astype(np.uint32)
        src = rng.choice(free, size=int(offsets[-1])).astype(np.uint32)
        weights = (rng.random(src.size) / np.repeat(counts, counts)).astype(np.float32)
        wave0 = (rows0, offsets, src, weights)
        readable = np.concatenate([free, rows0])
        wave1 = (rows1, np.arange(rows1.size + 1, dtype=np.uint32), rng.choice(readable, size=rows1.size),
                 np.ones(rows1.size, np.float32))
        per_level.append([wave0, wave1])
    return iseam.StitchMap.create("bilinear", width, height, per_level)


@pytest.fixture(scope="module")
def chain_map(library):
    return crafted_map(np.random.default_rng(7), 37, 21, 3)


def manual_chain(smap, image, count, srgb):
    levels = [smap.apply(image, srgb=srgb)]
    for level in range(1, count):
        nxt = iseam.downsample(levels[-1], srgb=srgb)
        if level < smap.levels:
            nxt = smap.apply(nxt, level=level, srgb=srgb)
        levels.append(nxt)
    return levels


def runtimes():
    out = [None]
    try:
        if iseam.devices():
            out.append(iseam.Runtime())
    except iseam.NoDeviceError:
        pass
    return out


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("channels", [1, 3, 4])
def test_apply_mip_chain_equals_downsample_and_apply(chain_map, rng, dtype, channels):
    shape = (21, 37) if channels == 1 else (21, 37, channels)
    image = random_image(rng, shape, dtype)
    before = image.copy()
    for rt in runtimes():
        for srgb in (False, True):
            for count in (None, 2, 1):
                got = chain_map.apply_mip_chain(image, count=count, srgb=srgb, runtime=rt)
                n = iseam.mip_level_count(37, 21) if count is None else count
                want = manual_chain(chain_map, image, n, srgb)
                assert len(got) == n
                for level, (g, w) in enumerate(zip(got, want)):
                    assert g.shape == w.shape and g.dtype == w.dtype
                    assert g.tobytes() == w.tobytes(), f"level {level}, srgb {srgb}, runtime {rt}"
    assert image.tobytes() == before.tobytes()
    # level 1 is stitched, not only downsampled
    chain = chain_map.apply_mip_chain(image, count=2)
    assert chain[1].tobytes() != iseam.downsample(chain[0]).tobytes()


def test_runtime_apply_mip_chain_with_a_device_map(chain_map, rng):
    rts = runtimes()[1:]
    if not rts:
        pytest.skip("no OpenCL device on this machine")
    rt = rts[0]
    image = random_image(rng, (21, 37, 4), np.uint8)
    dmap = rt.upload(chain_map)
    got = rt.apply_mip_chain(dmap, image, srgb=True)
    want = chain_map.apply_mip_chain(image, srgb=True)
    assert [g.tobytes() for g in got] == [w.tobytes() for w in want]
    assert got[-1].shape == (1, 1, 4)


def test_bad_chains_raise(chain_map):
    image = np.zeros((21, 37, 3), np.uint8)
    for rt in runtimes():
        with pytest.raises(iseam.InvalidArgumentError, match="count is 0"):
            chain_map.apply_mip_chain(image, count=0, runtime=rt)
        with pytest.raises(iseam.InvalidArgumentError, match="chain of 6 levels"):
            chain_map.apply_mip_chain(image, count=7, runtime=rt)
        with pytest.raises(iseam.SizeMismatchError, match="level 0 of the stitch map is 37x21"):
            chain_map.apply_mip_chain(np.zeros((21, 36, 3), np.uint8), runtime=rt)
        with pytest.raises(ValueError, match="out of range"):
            chain_map.apply_mip_chain(image, count=-1, runtime=rt)
        with pytest.raises(TypeError, match="dtype"):
            chain_map.apply_mip_chain(image.astype(np.int32), runtime=rt)
    with pytest.raises(TypeError, match="dtype"):
        iseam.downsample(np.zeros((4, 4), np.float64))
    assert not image.any()

"""numpy arrays as iseam images: accepted layouts, clear errors for the others,
image files and the sampler."""

import numpy as np
import pytest

import iseam
from iseam.images import image_view

DTYPES = [np.uint8, np.uint16, np.float16, np.float32]


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("shape", [(5, 7), (5, 7, 1), (5, 7, 3), (5, 7, 4)])
def test_supported_arrays_are_viewed_without_copy(library, dtype, shape):
    a = np.zeros(shape, dtype)
    v = image_view(a)
    assert v.data == a.ctypes.data
    assert (v.height, v.width) == (5, 7)
    assert v.channels == (shape[2] if len(shape) == 3 else 1)
    assert v.format == iseam.images.FORMAT_OF_DTYPE[np.dtype(dtype)]
    assert v.row_pitch == 7 * v.channels * a.itemsize


def test_strided_rows_become_row_pitch(library):
    big = np.zeros((10, 16, 4), np.uint8)
    crop = big[2:8:2, 3:11]  # every other row of a crop: rows strided, pixels packed
    v = image_view(crop)
    assert v.data == crop.ctypes.data and v.row_pitch == 2 * 16 * 4
    assert (v.width, v.height) == (8, 3)


@pytest.mark.parametrize("dtype", [np.float64, np.int32, np.int8, np.bool_, np.complex64, object])
def test_other_dtypes_raise_type_error(dtype):
    with pytest.raises(TypeError, match="uint8, uint16, float16 or float32"):
        image_view(np.zeros((4, 4, 3), dtype))


def test_byte_swapped_dtype_raises_type_error():
    with pytest.raises(TypeError, match="native byte order"):
        image_view(np.zeros((4, 4), np.dtype(np.uint16).newbyteorder()))


def test_non_arrays_raise_type_error():
    with pytest.raises(TypeError, match="numpy.ndarray"):
        image_view([[0, 1], [2, 3]])


@pytest.mark.parametrize("shape", [(4,), (2, 3, 4, 1), (4, 4, 5), (4, 4, 0), (0, 4, 3), (4, 0)])
def test_bad_shapes_raise_value_error(shape):
    with pytest.raises(ValueError):
        image_view(np.zeros(shape, np.uint8))


def test_non_contiguous_pixels_raise_value_error():
    a = np.zeros((8, 8, 4), np.float32)
    with pytest.raises(ValueError, match="pixels of a row are not contiguous"):
        image_view(a[:, ::2])
    with pytest.raises(ValueError, match="channels of a pixel are not contiguous"):
        image_view(a[:, :, ::2])
    with pytest.raises(ValueError, match="not contiguous"):
        image_view(np.asfortranarray(a))
    with pytest.raises(ValueError, match="negative"):
        image_view(a[::-1])


def test_unaligned_arrays_raise_value_error():
    raw = np.zeros(4 * 4 * 2 + 1, np.uint8)
    unaligned = raw[1:].view(np.uint16).reshape(4, 4)
    assert not unaligned.flags.aligned
    with pytest.raises(ValueError, match="not aligned"):
        image_view(unaligned)


def test_read_only_arrays_are_refused_for_writing():
    a = np.zeros((4, 4), np.uint8)
    a.flags.writeable = False
    image_view(a)  # reading is fine
    with pytest.raises(ValueError, match="read-only"):
        image_view(a, writable=True)


@pytest.mark.parametrize("dtype,ext", [(np.uint8, "png"), (np.uint16, "png"), (np.uint8, "tif"),
                                       (np.float16, "exr"), (np.float32, "exr"), (np.float32, "tif")])
@pytest.mark.parametrize("channels", [1, 3, 4])
def test_image_files_round_trip(library, tmp_path, rng, dtype, ext, channels):
    if np.dtype(dtype).kind == "u":
        a = rng.integers(0, np.iinfo(dtype).max, (6, 9, channels), dtype=dtype, endpoint=True)
    else:
        a = rng.random((6, 9, channels)).astype(dtype)
    path = tmp_path / f"img.{ext}"
    iseam.write_image(path, a)
    b = iseam.read_image(path)
    assert b.dtype == a.dtype and b.shape == a.shape
    assert np.array_equal(a, b)
    assert b.flags.writeable and b.flags.c_contiguous


def test_write_image_takes_strided_rows_and_2d_arrays(library, tmp_path, rng):
    big = rng.integers(0, 256, (12, 10), dtype=np.uint8)
    view = big[::3, 2:7]
    iseam.write_image(tmp_path / "crop.png", view)
    back = iseam.read_image(tmp_path / "crop.png")
    assert back.shape == (4, 5, 1) and np.array_equal(back[:, :, 0], view)


def test_read_image_errors_name_the_file(library, tmp_path):
    with pytest.raises(iseam.IoError, match="nope.png"):
        iseam.read_image(tmp_path / "nope.png")
    bad = tmp_path / "bad.png"
    bad.write_bytes(b"not a png at all")
    with pytest.raises(iseam.Error, match="bad.png"):
        iseam.read_image(bad)


def test_write_image_to_a_missing_folder_leaves_nothing(library, tmp_path):
    with pytest.raises(iseam.IoError):
        iseam.write_image(tmp_path / "no" / "such" / "dir.png", np.zeros((2, 2), np.uint8))
    assert not (tmp_path / "no").exists()


def test_read_image_array_outlives_nothing_it_needs(library, tmp_path):
    # The array owns the library's buffer: dropping every other reference keeps it valid.
    iseam.write_image(tmp_path / "a.png", np.full((3, 3, 3), 77, np.uint8))
    a = iseam.read_image(tmp_path / "a.png")[1:, 1:]
    import gc

    gc.collect()
    assert np.all(a == 77)


def test_sample_matches_nearest_and_bilinear_definitions(library):
    # 2 x 2 float image; row 0 in memory is the top row (j = 1).
    img = np.array([[[0.0], [1.0]],
                    [[2.0], [4.0]]], np.float32)
    # nearest: texel (i, j) covers [i, i+1) x [j, j+1); j = 0 is the bottom row (memory row 1).
    assert iseam.sample(img, "nearest", 0.5, 0.5)[0] == 2.0
    assert iseam.sample(img, iseam.Filter.NEAREST, 1.5, 1.5)[0] == 1.0
    # bilinear: texels on integer points; the centre averages all four.
    assert iseam.sample(img, "bilinear", 0.5, 0.5)[0] == pytest.approx(7.0 / 4)
    assert iseam.sample(img, "bilinear", 0.0, 0.0)[0] == 2.0


def test_sample_normalises_integer_formats(library):
    img = np.full((3, 3, 2), 255, np.uint8)
    img[..., 1] = 51
    out = iseam.sample(img, "bicubic", 1.0, 1.0)
    assert out.dtype == np.float32 and out.shape == (2,)
    assert out[0] == pytest.approx(1.0) and out[1] == pytest.approx(0.2)


def test_sample_rejects_bad_filters(library):
    with pytest.raises(iseam.InvalidArgumentError):
        iseam.sample(np.zeros((2, 2), np.float32), "cubic", 0, 0)


def test_mip_chain_file_round_trips_every_level(library, tmp_path):
    rng = np.random.default_rng(3)
    levels = [rng.integers(0, 256, (40 >> l or 1, 96 >> l, 4), dtype=np.uint8) for l in range(7)]
    levels[6] = rng.integers(0, 256, (1, 1, 4), dtype=np.uint8)
    for name in ("chain.tx", "chain.exr"):
        path = tmp_path / name
        chain = levels if name.endswith(".tx") else [im.astype(np.float32) / 255 for im in levels]
        iseam.write_mip_chain(path, chain)
        for l, expected in enumerate(chain):
            np.testing.assert_array_equal(iseam.read_image(path, level=l), expected)
        with pytest.raises(iseam.InvalidArgumentError):
            iseam.read_image(path, level=len(chain))
    with pytest.raises(iseam.Error):
        iseam.write_mip_chain(tmp_path / "bad.tx", [levels[0], levels[0]])
    assert not (tmp_path / "bad.tx").exists()

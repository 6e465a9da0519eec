# NumPy arrays in and out: dtypes, shapes and layouts accepted, the ValueErrors for the rest, no
# copy of packed inputs or of results, and lossless round trips for every sample type.
import numpy as np
import pytest

import imgtool


@pytest.mark.parametrize("dtype", [np.uint8, np.uint16, np.float32])
@pytest.mark.parametrize("channels", [1, 2, 3, 4])
def test_container_round_trip_is_bit_exact_for_every_dtype_and_layout(dtype, channels):
    rng = np.random.default_rng(channels)
    if dtype == np.float32:
        a = rng.random((37, 53, channels), dtype=np.float32)
    else:
        a = rng.integers(0, np.iinfo(dtype).max, (37, 53, channels), endpoint=True).astype(dtype)
    chain = "deflate" if dtype == np.float32 else "lossless"
    b = imgtool.decode(imgtool.encode(a, chain=chain))
    assert b.dtype == a.dtype and b.shape == a.shape
    assert np.array_equal(a, b)


def test_two_dimensional_array_is_one_channel():
    a = np.arange(64 * 48, dtype=np.uint16).reshape(48, 64)
    b = imgtool.decode(imgtool.encode(a))
    assert b.shape == (48, 64, 1)
    assert np.array_equal(b[:, :, 0], a)


def test_file_round_trip_through_png_and_exr(tmp_path, small):
    imgtool.write(str(tmp_path / "a.png"), small)
    assert np.array_equal(imgtool.read(str(tmp_path / "a.png")), small)
    f = imgtool.convert(small, "srgb8", "linear-srgb")
    imgtool.write(str(tmp_path / "a.exr"), f)
    back = imgtool.read(str(tmp_path / "a.exr"))
    assert back.dtype == np.float32 and np.allclose(back, f, atol=1e-6)


def test_strided_and_non_contiguous_inputs_give_the_same_result(photo):
    crop = photo[10:74:2, 20:100:3]                 # pixels not packed: copied
    rows = photo[10:74, 20:100]                     # rows padded: viewed as is
    fortran = np.asfortranarray(photo[10:74, 20:100])
    ref = imgtool.convert(np.ascontiguousarray(crop), "srgb8", "lab")
    assert np.array_equal(imgtool.convert(crop, "srgb8", "lab"), ref)
    assert np.array_equal(imgtool.convert(rows, "srgb8", "lab"),
                          imgtool.convert(np.ascontiguousarray(rows), "srgb8", "lab"))
    assert np.array_equal(imgtool.convert(fortran, "srgb8", "lab"),
                          imgtool.convert(np.ascontiguousarray(rows), "srgb8", "lab"))


def test_read_only_input_is_accepted(small):
    ro = small.copy()
    ro.flags.writeable = False
    assert imgtool.psnr(ro, small) == float("inf")


def test_results_own_their_memory_without_a_copy(small):
    out = imgtool.convert(small, "srgb8", "xyz")
    assert out.flags.c_contiguous and out.flags.writeable
    assert out.base is not None          # the capsule holding the C++ image
    out[0, 0, 0] = 5.0                   # writable, and it stays alive after the call
    del small
    assert out[0, 0, 0] == 5.0


@pytest.mark.parametrize("bad, message", [
    (np.zeros((4, 4, 3), np.float64), "expected uint8, uint16 or float32"),
    (np.zeros((4, 4, 3), np.int16), "expected uint8, uint16 or float32"),
    (np.zeros((4, 4, 5), np.uint8), "expected 1 to 4 channels"),
    (np.zeros((4,), np.uint8), "expected an H×W or H×W×C image"),
    (np.zeros((2, 4, 4, 3), np.uint8), "expected an H×W or H×W×C image"),
    (np.zeros((0, 4, 3), np.uint8), "empty image"),
    (np.zeros((4, 4, 3), ">f4"), "big-endian"),
])
def test_bad_dtype_or_shape_is_a_value_error_saying_what_it_got(bad, message):
    with pytest.raises(ValueError, match=message):
        imgtool.psnr(bad, bad)
    with pytest.raises(ValueError, match=message):
        imgtool.encode(bad)


def test_big_endian_uint16_is_refused():
    a = np.zeros((4, 4, 3), dtype=np.dtype(">u2"))
    with pytest.raises(ValueError, match="big-endian"):
        imgtool.encode(a)


def test_sequence_round_trip_from_a_list_and_from_a_4d_array(data):
    frames = [imgtool.read(str(data / "sequence" / f"frame{i:02d}.png")) for i in range(1, 7)]
    stack = np.stack(frames)
    a = imgtool.seq_encode(frames, keyframe_interval=4)
    assert a == imgtool.seq_encode(stack, keyframe_interval=4)
    back = imgtool.seq_decode(a)
    assert back.shape == stack.shape and np.array_equal(back, stack)
    assert np.array_equal(imgtool.decode(a, frame=5), stack[5])


def test_bytes_like_inputs_are_accepted(small):
    data = imgtool.encode(small)
    for b in (data, bytearray(data), memoryview(data), np.frombuffer(data, np.uint8)):
        assert np.array_equal(imgtool.decode(b), small)
    with pytest.raises(TypeError):
        imgtool.decode("not bytes")

# The typed errors of color/core/error.hpp as exceptions: one subclass of imgtool.Error per kind,
# also the matching built-in exception, carrying kind, message, path and offset.
import json

import numpy as np
import pytest

import imgtool

KINDS = {
    "InvalidArgumentError": ("invalid-argument", ValueError),
    "NotFoundError": ("file-not-found", FileNotFoundError),
    "UnreadableError": ("unreadable", OSError),
    "UnsupportedFormatError": ("unsupported-format", ValueError),
    "CorruptDataError": ("corrupt-data", ValueError),
    "LimitExceededError": ("limit-exceeded", ValueError),
    "SizeMismatchError": ("size-mismatch", ValueError),
    "WriteFailedError": ("write-failed", OSError),
}


@pytest.mark.parametrize("name", sorted(KINDS))
def test_every_error_kind_has_a_subclass_of_error_and_of_its_builtin(name):
    cls = getattr(imgtool, name)
    assert issubclass(cls, imgtool.Error) and issubclass(cls, KINDS[name][1])


def test_missing_file_is_not_found_with_the_path():
    with pytest.raises(imgtool.NotFoundError) as e:
        imgtool.read("/no/such/file.png")
    assert e.value.kind == "file-not-found"
    assert e.value.path == "/no/such/file.png"
    assert e.value.offset is None
    assert str(e.value).startswith("/no/such/file.png: ")
    assert isinstance(e.value, FileNotFoundError)


def test_a_directory_is_unreadable(tmp_path):
    with pytest.raises(imgtool.Error) as e:
        imgtool.read(str(tmp_path))
    assert e.value.kind in ("unreadable", "unsupported-format")


def test_truncated_container_is_corrupt_data_with_the_offset(small):
    data = imgtool.encode(small)
    with pytest.raises(imgtool.CorruptDataError) as e:
        imgtool.decode(data[: len(data) // 2])
    assert e.value.kind == "corrupt-data"
    assert e.value.offset is not None and 0 <= e.value.offset <= len(data)


def test_corrupt_file_error_names_file_and_offset(tmp_path, small):
    p = tmp_path / "cut.itc"
    data = imgtool.encode(small)
    p.write_bytes(data[:200])
    with pytest.raises(imgtool.CorruptDataError) as e:
        imgtool.read(str(p))
    assert e.value.path == str(p) and e.value.offset is not None


def test_unknown_bytes_are_unsupported_format():
    with pytest.raises(imgtool.UnsupportedFormatError):
        imgtool.decode(b"hello world, not an image")


def test_size_mismatch_between_two_images(small):
    with pytest.raises(imgtool.SizeMismatchError):
        imgtool.psnr(small, small[:10])
    with pytest.raises(imgtool.SizeMismatchError):
        imgtool.compare(small, small[:, :10])


def test_invalid_argument_for_bad_names_and_options(small):
    with pytest.raises(imgtool.InvalidArgumentError, match="unknown colour space 'nope'"):
        imgtool.convert(small, "srgb8", "nope")
    with pytest.raises(imgtool.InvalidArgumentError, match="quality must be 1..100"):
        imgtool.jpeg_encode(small, quality=0)
    with pytest.raises(imgtool.InvalidArgumentError):
        imgtool.encode(small, chain="diff+nonsense")
    with pytest.raises(imgtool.InvalidArgumentError):
        imgtool.quantize(small, colors=0)
    with pytest.raises(ValueError):  # InvalidArgumentError is a ValueError
        imgtool.reduce_depth(small, "999")


def test_write_into_a_missing_folder_fails_and_leaves_nothing(tmp_path, small):
    target = tmp_path / "missing" / "x.png"
    with pytest.raises(imgtool.Error) as e:
        imgtool.write(str(target), small)
    assert e.value.kind in ("write-failed", "file-not-found", "unreadable")
    assert not target.exists()


def test_dict_scene_errors_name_the_same_json_path_as_the_file(tmp_path, data):
    scene = json.loads((data / "scenes" / "whitted.json").read_text())
    # a sphere radius that is not a number
    obj = next(i for i, o in enumerate(scene["objects"]) if "radius" in o)
    scene["objects"][obj]["radius"] = "big"
    p = tmp_path / "bad.json"
    p.write_text(json.dumps(scene))
    with pytest.raises(imgtool.Error) as from_file:
        imgtool.render(str(p), width=16, height=12)
    with pytest.raises(imgtool.Error) as from_dict:
        imgtool.render(scene, width=16, height=12)
    assert from_file.value.kind == from_dict.value.kind == "invalid-argument"
    assert f"objects[{obj}].radius" in from_dict.value.message
    assert from_dict.value.message == from_file.value.message
    assert from_file.value.path == str(p)


def test_errors_are_raised_from_calls_without_the_gil(small):
    # A failing long call still raises normally (the error crosses the GIL boundary).
    with pytest.raises(imgtool.InvalidArgumentError):
        imgtool.convert(small.astype(np.uint16), "srgb8", "lab")

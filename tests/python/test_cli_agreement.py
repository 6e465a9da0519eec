# Results of the module are the CLI's for the same options: each group runs the built `imgtool`
# executable and compares bytes (files, containers, JPEG streams) or numbers (JSON output).
import json

import numpy as np
import pytest

import imgtool
from conftest import run_cli

KODIM = "images/kodim01.png"


def test_info_matches_imgtool_info_json(exe, data):
    cli = run_cli(exe, "info", data / KODIM, "--json", json_out=True)[0]
    py = imgtool.info(str(data / KODIM))
    py["path"] = cli["path"]
    assert py == cli


def test_write_png_is_byte_identical_to_imgtool_convert(exe, data, tmp_path, photo):
    run_cli(exe, "convert", data / KODIM, tmp_path / "cli.png")
    imgtool.write(str(tmp_path / "py.png"), photo)
    assert (tmp_path / "py.png").read_bytes() == (tmp_path / "cli.png").read_bytes()


def test_convert_ocio_engine_matches_imgtool_convert_from_to(exe, data, tmp_path, photo):
    run_cli(exe, "convert", data / KODIM, tmp_path / "cli.exr", "--from", "srgb8", "--to", "acescg",
            "--type", "float")
    py = imgtool.convert(photo, "srgb8", "acescg", engine="ocio")
    assert np.array_equal(imgtool.read(str(tmp_path / "cli.exr")), py)


@pytest.mark.parametrize("src, dst, value", [
    ("srgb8", "hsv", (255, 128, 0)), ("srgb8", "lab", (12, 200, 77)), ("p3", "srgb", (0, 1, 0)),
    ("srgb8", "cmyk", (10, 20, 30)), ("rgb565", "srgb8", (0xF800,)), ("srgb8", "ycbcr601", (1, 2, 3)),
])
def test_color_matches_imgtool_color_json(exe, src, dst, value):
    cli = run_cli(exe, "color", ",".join(map(str, value)), "--from", src, "--to", dst, "--json",
                  json_out=True)["results"][0]
    val, inside = imgtool.color(value, src, dst, with_gamut=True)
    assert list(val) == cli["value"] and inside == cli["in_gamut"]


def test_image_convert_agrees_with_color_per_pixel(small):
    # The whole-image kernel and the model registry of `imgtool color` agree on every pixel.
    lab = imgtool.convert(small[:8, :8], "srgb8", "lab")
    for y, x in [(0, 0), (3, 5), (7, 7)]:
        ref = imgtool.color(tuple(int(v) for v in small[y, x]), "srgb8", "lab")
        assert np.allclose(lab[y, x], ref, atol=2e-4)
    hsv = imgtool.convert(small[:8, :8], "srgb8", "hsv")
    ref = imgtool.color(tuple(int(v) for v in small[2, 3]), "srgb8", "hsv")
    assert np.allclose(hsv[2, 3], ref, atol=1e-5)


@pytest.mark.parametrize("chain", ["lossless", "diff+rle+huffman", "rle-packbits", "lossless-ctx"])
def test_encode_is_byte_identical_to_imgtool_encode(exe, data, tmp_path, photo, chain):
    out = tmp_path / "cli.itc"
    run_cli(exe, "encode", data / KODIM, out, "--codec", chain)
    assert imgtool.encode(photo, chain=chain) == out.read_bytes()


@pytest.mark.parametrize("options", [
    {}, {"quality": 30, "subsampling": "444"}, {"quality": 90, "optimize": True, "restart": 4},
    {"progressive": True}, {"rdo": True, "quality": 60},
])
def test_jpeg_encode_is_byte_identical_to_imgtool_encode_codec_jpeg(exe, data, tmp_path, photo, options):
    args = []
    for k, v in options.items():
        args += [f"--{k}"] if v is True else [f"--{k}", v]
    out = tmp_path / "cli.jpg"
    run_cli(exe, "encode", data / KODIM, out, "--codec", "jpeg", *args)
    py = imgtool.jpeg_encode(photo, **options)
    assert py == out.read_bytes()
    # decode: the CLI's `decode` to PNG, read back
    run_cli(exe, "decode", out, tmp_path / "dec.png")
    assert np.array_equal(imgtool.jpeg_decode(py), imgtool.read(str(tmp_path / "dec.png")))


@pytest.mark.parametrize("extra", [[], ["--lossy", "--step", "6"], ["--lossy", "--open-loop"],
                                   ["--coder", "ctx"]])
def test_seq_encode_is_byte_identical_to_imgtool_seq_encode(exe, data, tmp_path, extra):
    paths = [data / "sequence" / f"frame{i:02d}.png" for i in range(1, 9)]
    run_cli(exe, "seq", "encode", *paths, "-o", tmp_path / "cli.itc", "--keyframe-interval", 4, *extra)
    kw = {"keyframe_interval": 4}
    if "--lossy" in extra:
        kw["lossy"] = True
        kw["open_loop"] = "--open-loop" in extra
        kw["step"] = 6 if "--step" in extra else 4
    if "--coder" in extra:
        kw["coder"] = "ctx"
    py = imgtool.seq_encode([imgtool.read(str(p)) for p in paths], **kw)
    assert py == (tmp_path / "cli.itc").read_bytes()


def test_compare_numbers_match_imgtool_compare_json(exe, data, tmp_path, photo):
    jpg = imgtool.jpeg_encode(photo, quality=40)
    (tmp_path / "b.jpg").write_bytes(jpg)
    cli = run_cli(exe, "compare", data / KODIM, tmp_path / "b.jpg", "--json", json_out=True)
    py = imgtool.compare(photo, imgtool.jpeg_decode(jpg), a_space="srgb", b_space="srgb")
    for key in ("mse", "psnr_db", "max_abs_error", "ssim", "peak", "space", "channels_detail"):
        assert py[key] == cli[key], key
    for key in ("mean", "p95", "max"):
        assert py["de2000"][key] == cli["de2000"][key]
    assert imgtool.psnr(photo, imgtool.jpeg_decode(jpg)) == cli["psnr_db"]
    assert imgtool.ssim(photo, imgtool.jpeg_decode(jpg)) == cli["ssim"]


def test_delta_e00_map_matches_imgtool_compare_delta_e_map(exe, data, tmp_path, photo):
    jpg = imgtool.jpeg_encode(photo, quality=40)
    (tmp_path / "b.jpg").write_bytes(jpg)
    run_cli(exe, "compare", data / KODIM, tmp_path / "b.jpg", "--metric", "de2000",
            "--delta-e-map", tmp_path / "de.exr")
    cli = imgtool.read(str(tmp_path / "de.exr"))[:, :, 0]
    py = imgtool.delta_e00(photo, imgtool.jpeg_decode(jpg))
    assert py.shape == cli.shape and np.array_equal(py, cli)


@pytest.mark.parametrize("options", [
    {"colors": 16, "method": "kmeans", "dither": "none"},
    {"colors": 8, "method": "median-cut", "dither": "fs"},
    {"colors": 32, "method": "octree", "dither": "bayer8", "space": "lab"},
])
def test_quantize_matches_imgtool_quantize(exe, data, tmp_path, photo, options):
    args = [x for k, v in options.items() for x in (f"--{k}", v)]
    run_cli(exe, "quantize", data / KODIM, tmp_path / "q.png", *args)
    idx, pal = imgtool.quantize(photo, **options)
    assert np.array_equal(pal[idx], imgtool.read(str(tmp_path / "q.png")))


def test_reduce_depth_matches_imgtool_quantize_bits(exe, data, tmp_path, photo):
    run_cli(exe, "quantize", data / KODIM, tmp_path / "d.png", "--bits", "565", "--dither", "bayer4")
    assert np.array_equal(imgtool.reduce_depth(photo, "565", dither="bayer4"),
                          imgtool.read(str(tmp_path / "d.png")))


@pytest.mark.parametrize("renderer, options", [
    ("ray", {"aa": "adaptive"}), ("ray", {"aa": "subdivide"}), ("ray", {"aa": "jitter", "spp": 4}),
    ("raster", {"shading": "phong", "msaa": 4}),
])
def test_render_matches_imgtool_render_png_and_stats(exe, data, tmp_path, renderer, options):
    scene = data / "scenes" / "whitted.json"
    args = [x for k, v in options.items() for x in (f"--{k}", v)]
    cli = run_cli(exe, "render", scene, "-o", tmp_path / "r.png", "--renderer", renderer,
                  "--width", 96, "--height", 72, "--json", *args, json_out=True)
    img, stats = imgtool.render(str(scene), renderer=renderer, width=96, height=72,
                                output="srgb8", **options)
    assert np.array_equal(img, imgtool.read(str(tmp_path / "r.png")))
    if renderer == "ray":
        assert stats["rays"] == cli["rays"] and stats["samples"] == cli["samples"]
    else:
        assert stats["triangles_rasterized"] == cli["triangles_rasterized"]


def test_render_of_a_dict_equals_render_of_the_file(data):
    path = data / "scenes" / "whitted.json"
    a, _ = imgtool.render(str(path), width=64, height=48)
    b, _ = imgtool.render(json.loads(path.read_text()), width=64, height=48, base_dir=str(path.parent))
    assert a.dtype == np.float32 and a.shape == (48, 64, 3)
    assert np.array_equal(a, b)


def test_gamut_diagram_matches_imgtool_gamut(exe, data, tmp_path, photo):
    run_cli(exe, "gamut", "--spaces", "srgb,p3,printer", "--image", data / KODIM, "-o",
            tmp_path / "g.png", "--size", 400)
    d = imgtool.gamut_diagram(spaces=["srgb", "p3", "printer"], image=photo, size=400)
    assert np.array_equal(d, imgtool.read(str(tmp_path / "g.png")))
    cli = run_cli(exe, "gamut", "--spaces", "srgb,p3", "--image", data / KODIM, "--report", "--json",
                  json_out=True)
    py = imgtool.gamut_summary(spaces=["srgb", "p3"], image=photo)
    assert py["spaces"] == cli["spaces"]


def test_thread_options_are_honoured_and_do_not_change_results(data, photo):
    # threads= reaches the C++ side (the render stats say how many ran) and, as in the CLI,
    # the bytes are the same for any count.
    assert np.array_equal(imgtool.convert(photo, "srgb8", "lab", threads=1),
                          imgtool.convert(photo, "srgb8", "lab", threads=2))
    a = imgtool.quantize(photo, colors=32, threads=1)
    b = imgtool.quantize(photo, colors=32, threads=2)
    assert all(np.array_equal(x, y) for x, y in zip(a, b))
    scene = str(data / "scenes" / "whitted.json")
    r1, s1 = imgtool.render(scene, width=64, height=48, threads=1)
    r2, s2 = imgtool.render(scene, width=64, height=48, threads=2)
    assert s1["threads"] == 1 and s2["threads"] == 2
    assert np.array_equal(r1, r2)
    assert imgtool.jpeg_encode(photo, threads=1, restart=8) == imgtool.jpeg_encode(photo, threads=2, restart=8)


def test_single_colours_as_lists_match_the_published_values():
    # Sharma, Wu & Dalal (2005), table 1, pair 1; P3 green is outside sRGB, sRGB red inside Rec.2020.
    assert abs(imgtool.delta_e00([50, 2.6772, -79.7751], [50, 0, -82.7485]) - 2.0425) < 1e-4
    assert imgtool.in_gamut((0, 1, 0), "srgb", src="p3") is False
    assert imgtool.in_gamut([255, 0, 0], "rec2020", src="srgb8") is True
    assert imgtool.in_gamut(imgtool.color((0.3, 0.4, 0.2), "srgb", "xyz"), "srgb") is True

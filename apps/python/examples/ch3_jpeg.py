# %% [markdown]
# # Chapter 3 — JPEG at several qualities, and the rate–distortion curve
# imgtool's own baseline JPEG encoder: PSNR and SSIM against bits per pixel for qualities 5–95,
# with 4:2:0 and 4:4:4 chroma, with fitted Huffman tables and with trellis (RDO) quantization;
# and what the blocks look like at low quality.

# %%
import os
import sys
from pathlib import Path

import matplotlib
if "ipykernel" not in sys.modules:  # a script writes its figure headless; a notebook shows it
    matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import imgtool

DATA = Path(os.environ.get("IMGTOOL_DATA", "data"))
OUT = Path(os.environ.get("IMGTOOL_EXAMPLES_OUT", "out/python-examples"))
OUT.mkdir(parents=True, exist_ok=True)
QUICK = os.environ.get("IMGTOOL_EXAMPLES_QUICK") == "1"
img = imgtool.read(str(DATA / "images" / "kodim01.png"))
if QUICK:
    img = np.ascontiguousarray(img[:128, :192])
pixels = img.shape[0] * img.shape[1]
qualities = [5, 20, 50, 80, 95] if QUICK else [5, 10, 20, 30, 40, 50, 60, 70, 80, 90, 95]
variants = {"4:2:0": {}, "4:4:4": {"subsampling": "444"},
            "4:2:0 optimized": {"optimize": True}, "4:2:0 rdo": {"rdo": True}}

# %%
curves = {}
for label, opts in variants.items():
    rows = []
    for q in qualities:
        data = imgtool.jpeg_encode(img, quality=q, **opts)
        dec = imgtool.jpeg_decode(data)
        rows.append((8 * len(data) / pixels, imgtool.psnr(img, dec), imgtool.ssim(img, dec)))
    curves[label] = np.array(rows)
    print(label, " ".join(f"q{q}:{r[0]:.2f}bpp/{r[1]:.1f}dB" for q, r in zip(qualities, rows)))
crops = {q: imgtool.jpeg_decode(imgtool.jpeg_encode(img, quality=q))[40:104, 60:124]
         for q in (5, 30, 90)}

# %%
fig = plt.figure(figsize=(13, 7))
a = fig.add_subplot(2, 2, 1)
b = fig.add_subplot(2, 2, 2)
for label, c in curves.items():
    a.plot(c[:, 0], c[:, 1], "o-", ms=3, label=label)
    b.plot(c[:, 0], c[:, 2], "o-", ms=3, label=label)
a.set(xlabel="bits per pixel", ylabel="PSNR (dB)", title="Rate–distortion: PSNR")
b.set(xlabel="bits per pixel", ylabel="SSIM", title="Rate–distortion: SSIM")
a.legend()
for i, (q, crop) in enumerate(crops.items()):
    ax = fig.add_subplot(2, 4, 5 + i)
    ax.imshow(crop, interpolation="nearest")
    ax.set_title(f"quality {q}")
    ax.axis("off")
ax = fig.add_subplot(2, 4, 8)
ax.imshow(img[40:104, 60:124], interpolation="nearest")
ax.set_title("original")
ax.axis("off")
fig.tight_layout()
fig.savefig(OUT / "ch3_jpeg.png", dpi=80)
print("wrote", OUT / "ch3_jpeg.png")

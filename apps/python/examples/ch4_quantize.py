# %% [markdown]
# # Chapter 4 — colour quantization, with and without dithering
# A photograph reduced to 16 colours by k-means, without dithering, with Floyd–Steinberg error
# diffusion and with an ordered (Bayer) matrix; then to 16-bit RGB565. PSNR and mean ΔE00 say
# what each costs.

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
img = imgtool.read(str(DATA / "images" / "kodim05.png"))
img = np.ascontiguousarray(img[100:228, 200:392] if QUICK else img[64:320, 128:512])

# %%
results = {"original": img}
for dither in ["none", "fs", "bayer8"]:
    idx, pal = imgtool.quantize(img, colors=16, method="kmeans", dither=dither)
    results[f"16 colours, dither {dither}"] = pal[idx]
results["RGB565, dither bayer4"] = imgtool.reduce_depth(img, "565", dither="bayer4")
results["RGB 3-3-2, dither fs"] = imgtool.reduce_depth(img, "332", dither="fs")
for name, out in results.items():
    if name != "original":
        print(f"{name:24s} PSNR {imgtool.psnr(img, out):6.2f} dB, "
              f"mean ΔE00 {imgtool.delta_e00(img, out).mean():5.2f}")

# %%
fig, ax = plt.subplots(2, 3, figsize=(13, 6.5))
for a, (name, out) in zip(ax.flat, results.items()):
    a.imshow(out, interpolation="nearest")
    extra = "" if name == "original" else f"\nPSNR {imgtool.psnr(img, out):.1f} dB"
    a.set_title(name + extra, fontsize=10)
    a.axis("off")
fig.tight_layout()
fig.savefig(OUT / "ch4_quantize.png", dpi=80)
print("wrote", OUT / "ch4_quantize.png")

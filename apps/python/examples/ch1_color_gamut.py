# %% [markdown]
# # Chapter 1 — colour models and gamut
# One photograph in several colour models (HSV, L\*a\*b\*, CMYK), the chromaticity diagram with
# its pixels and the gamuts of sRGB, Display P3, Rec.2020 and a printer, and how much of a wide
# gamut sRGB cannot show. Run from the repository root (data/ is read from there, or from
# $IMGTOOL_DATA); the figure goes to $IMGTOOL_EXAMPLES_OUT (default out/python-examples).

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
img = imgtool.read(str(DATA / "images" / "kodim03.png"))
print(img.shape, img.dtype)

# %% [markdown]
# One colour in every model, as `imgtool color` prints it:

# %%
for space in ["hsv", "hls", "lab", "lch", "cmyk", "ycbcr601", "rgb565"]:
    print(f"{space:9s}", imgtool.color((255, 128, 0), "srgb8", space))

# %% [markdown]
# Whole images: HSV hue and saturation, L\*a\*b\* lightness, CMYK black.

# %%
hsv = imgtool.convert(img, "srgb8", "hsv")
lab = imgtool.convert(img, "srgb8", "lab")
cmyk = imgtool.convert(img, "srgb8", "cmyk")
diagram = imgtool.gamut_diagram(spaces=["srgb", "p3", "rec2020", "printer"], image=img, size=600)

# How much of a Rec.2020 gradient lies outside sRGB
ramp = np.linspace(0, 1, 256, dtype=np.float32)
wide = np.stack(np.meshgrid(ramp, ramp[::-1]) + [np.full((256, 256), 0.2, np.float32)], axis=-1)
outside = ~imgtool.in_gamut(wide, "srgb", src="rec2020")
print(f"{100 * outside.mean():.1f} % of the Rec.2020 square is outside sRGB")

# %%
fig, ax = plt.subplots(2, 3, figsize=(13, 8))
panels = [(img, "sRGB photo", None), (hsv[..., 0], "HSV hue (°)", "hsv"),
          (hsv[..., 1], "HSV saturation", "gray"), (lab[..., 0], "L* (lightness)", "gray"),
          (cmyk[..., 3], "CMYK black K", "gray_r"), (diagram, "CIE xy: pixels and gamuts", None)]
for a, (im, title, cmap) in zip(ax.flat, panels):
    a.imshow(im, cmap=cmap)
    a.set_title(title)
    a.axis("off")
fig.tight_layout()
fig.savefig(OUT / "ch1_color_gamut.png", dpi=80)
print("wrote", OUT / "ch1_color_gamut.png")

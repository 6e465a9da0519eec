# %% [markdown]
# # Chapter 6 — the raster pipeline and its stages
# The same scene through the software rasterizer: flat, Gouraud and Phong shading, without and
# with multisampling, and what each stage of the pipeline did (vertices lit, triangles culled,
# clipped and rasterized, fragments shaded or rejected by the depth test) and how long it took.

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
scene = str(DATA / "scenes" / "polygons.json")
W, H = (120, 80) if QUICK else (360, 240)

# %%
variants = [("flat", 1), ("gouraud", 1), ("phong", 1), ("phong", 4)]
renders, stats = {}, {}
for shading, msaa in variants:
    img, st = imgtool.render(scene, renderer="raster", width=W, height=H, shading=shading,
                             msaa=msaa, output="srgb8")
    label = f"{shading}, msaa {msaa}"
    renders[label], stats[label] = img, st
    print(label, {k: st[k] for k in ("triangles_in", "triangles_culled", "triangles_clipped",
                                     "triangles_rasterized", "fragments_shaded")})
counters = ["vertices_lit", "triangles_in", "triangles_culled", "triangles_clipped",
            "triangles_rasterized", "fragments_shaded", "fragments_depth_rejected"]
times = ["transform", "lighting", "setup_and_clip", "raster"]

# %%
fig = plt.figure(figsize=(13, 8))
for i, (label, img) in enumerate(renders.items()):
    ax = fig.add_subplot(2, 4, 1 + i)
    ax.imshow(img[H // 3: 5 * H // 6, W // 4: 3 * W // 4], interpolation="nearest")  # zoomed
    ax.set_title(label, fontsize=10)
    ax.axis("off")
a = fig.add_subplot(2, 2, 3)
y = np.arange(len(counters))
for j, label in enumerate(["gouraud, msaa 1", "phong, msaa 4"]):
    a.barh(y + 0.2 - 0.4 * j, [max(stats[label][c], 0.8) for c in counters], 0.4, label=label)
a.set_yticks(y, counters)
a.set_xscale("log")
a.set_title("what each stage did (phong lights fragments, not vertices)")
a.legend(fontsize=8)
b = fig.add_subplot(2, 2, 4)
for j, label in enumerate(renders):
    left = 0.0
    for k, t in enumerate(times):
        v = stats[label]["times_s"][t] * 1e3
        b.barh(j, v, left=left, color=f"C{k}", label=t if j == 0 else None)
        left += v
b.set_yticks(range(len(renders)), list(renders))
b.set_xlabel("ms")
b.set_title("time per stage")
b.legend(fontsize=8)
fig.tight_layout()
fig.savefig(OUT / "ch6_raster.png", dpi=80)
print("wrote", OUT / "ch6_raster.png")

# %% [markdown]
# # Chapter 5 — ray tracing: anti-aliasing modes and the time–error curve
# The Whitted scene (mirror and glass spheres on a checkerboard) traced with one ray per pixel
# through the centre, with corner samples, the course's corner subdivision, adaptive stratified
# sampling (more samples only where their noise says so) and jittered supersampling; the error
# against a 256-sample reference plotted against the render time.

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
scene = str(DATA / "scenes" / "whitted.json")
W, H = (96, 72) if QUICK else (256, 192)
reference, _ = imgtool.render(scene, width=W, height=H, aa="jitter", spp=16 if QUICK else 256)


def rmse(a, b):
    return float(np.sqrt(np.mean((a - b) ** 2)))


# %%
modes = [("center", {}), ("corners", {}), ("subdivide", {}), ("adaptive", {})]
modes += [("jitter", {"spp": n}) for n in ([4, 16] if QUICK else [4, 16, 64])]
points, images = [], {}
for aa, extra in modes:
    img, stats = imgtool.render(scene, width=W, height=H, aa=aa, **extra)
    label = aa + (f" {extra['spp']} spp" if extra else "")
    seconds = stats["time_s"]["trace"]
    points.append((label, seconds, rmse(img, reference), stats["rays"]["primary"]))
    images[label] = img
    print(f"{label:16s} {seconds * 1e3:8.1f} ms  RMSE {points[-1][2]:.4f}  "
          f"primary rays {points[-1][3]}")

# %%
fig = plt.figure(figsize=(13, 7))
a = fig.add_subplot(1, 2, 1)
for label, t, e, _ in points:
    a.loglog(t, e, "o")
    a.annotate(label, (t, e), textcoords="offset points", xytext=(4, 4), fontsize=9)
a.set(xlabel="trace time (s)", ylabel="RMSE vs reference (linear)",
      title="Anti-aliasing: time against error")
for i, label in enumerate(["center", "adaptive", list(images)[-1]]):
    ax = fig.add_subplot(3, 2, 2 + 2 * i)
    crop = images[label][H // 4: H // 2, W // 4: W // 2]
    ax.imshow(imgtool.convert(crop, "linear-srgb", "srgb8"), interpolation="nearest")
    ax.set_title(label, fontsize=9)
    ax.axis("off")
fig.tight_layout()
fig.savefig(OUT / "ch5_raytrace.png", dpi=80)
print("wrote", OUT / "ch5_raytrace.png")

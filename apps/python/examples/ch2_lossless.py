# %% [markdown]
# # Chapter 2 — lossless coding and its bits
# The course's lossless methods as chains of stages (RLE, difference coding, Huffman, context
# modelling) on photographs and renders: bits per pixel of each chain, and the bytes each stage
# of one chain consumes. Every result decodes bit-exactly.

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
names = ["images/kodim01.png", "synthetic/polygons.png", "synthetic/ui.png"]
images = {Path(n).stem: imgtool.read(str(DATA / n)) for n in names}
if QUICK:
    images = {k: np.ascontiguousarray(v[:128, :192]) for k, v in images.items()}
chains = ["rle", "huffman", "diff+huffman", "diff+rle+huffman", "deflate", "lossless", "lossless-ctx"]

# %%
bpp = {name: [] for name in images}
for name, img in images.items():
    for chain in chains:
        data = imgtool.encode(img, chain=chain)
        assert np.array_equal(imgtool.decode(data), img)  # lossless: bit-exact
        bpp[name].append(8 * len(data) / (img.shape[0] * img.shape[1]))
    print(name, " ".join(f"{c}={b:.2f}" for c, b in zip(chains, bpp[name])))
stats = imgtool.encode_stats(images["kodim01"], chain="diff+rle+huffman")
print(stats)

# %%
fig, (a, b) = plt.subplots(1, 2, figsize=(13, 4.5), gridspec_kw={"width_ratios": [2, 1]})
x = np.arange(len(chains))
for i, (name, values) in enumerate(bpp.items()):
    a.bar(x + (i - 1) * 0.27, values, 0.27, label=name)
a.axhline(24, color="gray", lw=0.8, ls="--")
a.set_xticks(x, chains, rotation=20)
a.set_ylabel("bits per pixel (raw: 24)")
a.set_title("Lossless chains")
a.legend()
sizes = stats["stage_input_bytes"] + [stats["payload_bytes"]]
b.bar(range(len(sizes)), np.array(sizes) / 1024)
b.set_xticks(range(len(sizes)), [f"into {s}" for s in stats["stages"]] + ["payload"])
b.set_ylabel("KiB")
b.set_title("diff+rle+huffman on kodim01")
fig.tight_layout()
fig.savefig(OUT / "ch2_lossless.png", dpi=80)
print("wrote", OUT / "ch2_lossless.png")

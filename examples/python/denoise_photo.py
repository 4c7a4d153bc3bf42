"""Ambrosio–Tortorelli denoising of a scikit-image photograph.

    python denoise_photo.py [out.png]

The camera man (skimage.data.camera, bundled with scikit-image), Gaussian noise σ = 0.08
added; stokes.denoise returns the restored image u and the phase field v, which is near 0
on the discontinuities it kept sharp. Prints the PSNR before and after.
"""

import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from skimage import data, img_as_float, transform  # noqa: E402
from skimage.metrics import peak_signal_noise_ratio  # noqa: E402

import stokes  # noqa: E402

out = sys.argv[1] if len(sys.argv) > 1 else "denoised.png"
clean = transform.resize(img_as_float(data.camera()), (256, 256), anti_aliasing=True)
rng = np.random.default_rng(0)
noisy = np.clip(clean + 0.08 * rng.standard_normal(clean.shape), 0, 1)

u, v = stokes.denoise(noisy, alpha=0.3, lam=0.005)
before = peak_signal_noise_ratio(clean, noisy, data_range=1)
after = peak_signal_noise_ratio(clean, np.clip(u, 0, 1), data_range=1)
print(f"PSNR {before:.2f} dB → {after:.2f} dB (+{after - before:.2f} dB)")

fig, axes = plt.subplots(1, 3, figsize=(12, 4.4))
for ax, img, title in zip(axes, (noisy, u, v), ("noisy", "u (restored)", "v (discontinuities)")):
    ax.imshow(np.clip(img, 0, 1), cmap="gray", vmin=0, vmax=1)
    ax.set_title(title)
    ax.set_axis_off()
fig.tight_layout()
fig.savefig(out, dpi=80)
print("wrote", out)

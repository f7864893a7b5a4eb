"""Color classes of the figure tests (test_example.py, test_real_data.py): boolean masks of
the pixels in each class, for an RGB uint8 image."""
import numpy as np


def classes(img):
    r, g, b = (img[..., i].astype(int) for i in range(3))
    return {
        "red": (r > 120) & (r > 2 * g) & (r > 2 * b),               # bundle 0, x direction / near hull
        "green": (g > 100) & (g > 1.3 * r) & (g > 1.5 * b),         # bundle 1, mostly y
        "yellow": (r > 150) & (g > 150) & (b < 80),                 # ISMI single fiber, marker, plane outline
        "hull": (b > r + 15) & (b > 80) & (b < 235),                # bundle 0's blue-grey hull
        "lightblue": (b > 200) & (g > 150) & (b > r + 50),          # intersection outline
        "tan": (r > g) & (g > b) & (r - b > 40) & (b > 60) & (g > 90),  # bundle 1's hull
        "white": (np.minimum(np.minimum(r, g), b) > 170) & (np.maximum(np.maximum(r, g), b) - np.minimum(np.minimum(r, g), b) < 45),
        "dark": np.maximum(np.maximum(r, g), b) < 25,               # outlines and silhouettes
    }

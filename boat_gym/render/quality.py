"""Artifact scans of rendered frames (numpy + OpenCV): blown-out highlight
blobs and straight seam lines. Used by the renderer's tests and benchmark.

Both work on a ``uint8 (H, W, 3)`` RGB frame and a boolean ``mask`` of the
pixels to scan (default: everything below the horizon row ``horizon``).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["saturated_blobs", "seam_lines"]


def saturated_blobs(img: np.ndarray, mask=None, level: int = 245, min_area: int = 40) -> list:
    """Areas (px) of the 8-connected blobs whose pixels are all near white
    (every channel >= ``level``) and that hold at least ``min_area`` pixels:
    a clipped specular disc, not a single glint."""
    import cv2

    hot = (np.asarray(img).min(axis=2) >= level).astype(np.uint8)
    if mask is not None:
        hot &= np.asarray(mask, dtype=np.uint8)
    n, _, stats, _ = cv2.connectedComponentsWithStats(hot, connectivity=8)
    return sorted((int(a) for a in stats[1:, cv2.CC_STAT_AREA] if a >= min_area), reverse=True)


def seam_lines(
    img: np.ndarray,
    mask=None,
    min_length: float = 0.25,
    crease: float = 0.6,
    skip_horizontal_deg: float = 12.0,
) -> list:
    """Straight lines of creases in the shading (a jump of the brightness
    gradient, as where bilinear map cells or a map's border meet) at least
    ``min_length`` of the larger image side long, as ``(x0, y0, x1, y1,
    angle deg)``. Lines within ``skip_horizontal_deg`` of the horizontal are
    left out (the horizon and distant wave crests look like that).

    Creases: pixels where the 3 x 3 Laplacian of the grey image (blurred
    with sigma 1 px) exceeds ``crease`` grey levels and 2.5 times its own
    local mean (sigma 4 px); the lines come from a probabilistic Hough
    transform over them. A 3 px frame border is not scanned.
    """
    import cv2

    g = cv2.cvtColor(np.ascontiguousarray(img), cv2.COLOR_RGB2GRAY).astype(np.float32)
    g = cv2.GaussianBlur(g, (0, 0), 1.0)
    lap = np.abs(cv2.Laplacian(g, cv2.CV_32F, ksize=3))
    edge = (lap > crease) & (lap > 2.5 * cv2.GaussianBlur(lap, (0, 0), 4.0))
    edge[:3], edge[-3:], edge[:, :3], edge[:, -3:] = False, False, False, False
    if mask is not None:
        edge &= np.asarray(mask, dtype=bool)
    side = max(img.shape[:2])
    lines = cv2.HoughLinesP(
        edge.astype(np.uint8) * 255,
        rho=1,
        theta=math.pi / 180,
        threshold=int(0.1 * side),
        minLineLength=int(min_length * side),
        maxLineGap=4,
    )
    out = []
    for x0, y0, x1, y1 in np.zeros((0, 4)) if lines is None else lines.reshape(-1, 4):
        ang = math.degrees(math.atan2(y1 - y0, x1 - x0)) % 180.0
        if min(ang, 180.0 - ang) < skip_horizontal_deg:
            continue
        out.append((int(x0), int(y0), int(x1), int(y1), round(ang, 1)))
    return out

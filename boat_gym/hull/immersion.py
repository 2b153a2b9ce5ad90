"""Immersed part of a hull triangle (spec section 2, after Kerner).

Given a triangle's three world-space vertices and their heights above the
water surface (negative = under water), :func:`clip_triangle` returns the
submerged part as zero, one or two triangles. A vertex exactly on the
waterline counts as submerged (``h <= 0``).

The result is a 7 x 4 matrix: rows 0-2 are triangle A's vertices
``(x, y, z, h)``, rows 3-5 triangle B's, and ``M[6, 0]`` is the number of
triangles (0, 1 or 2). Sub-triangles lie in the plane of the original, so
they keep its outward normal; callers use the original normal.
"""

import taichi as ti

__all__ = ["clip_triangle", "triangle_h_moment"]

Mat74 = ti.types.matrix(7, 4, float)


@ti.func
def _row(p: ti.math.vec3, h: float) -> ti.math.vec4:
    return ti.math.vec4(p[0], p[1], p[2], h)


@ti.func
def clip_triangle(
    p0: ti.math.vec3, p1: ti.math.vec3, p2: ti.math.vec3, h0: float, h1: float, h2: float
) -> Mat74:
    out = Mat74(0.0)
    # sort into H (highest), M (middle), L (lowest)
    pH, pM, pL = p0, p1, p2
    hH, hM, hL = h0, h1, h2
    if hM > hH:
        pH, pM = pM, pH
        hH, hM = hM, hH
    if hL > hM:
        pM, pL = pL, pM
        hM, hL = hL, hM
    if hM > hH:
        pH, pM = pM, pH
        hH, hM = hM, hH
    if hH <= 0.0:
        # whole triangle submerged: keep the original vertex order
        for c in ti.static(range(4)):
            out[0, c] = _row(p0, h0)[c]
            out[1, c] = _row(p1, h1)[c]
            out[2, c] = _row(p2, h2)[c]
        out[6, 0] = 1.0
    elif hM <= 0.0:
        # two vertices under water: the quad M, L, I_L, I_M -> two triangles
        tM = -hM / (hH - hM)
        tL = -hL / (hH - hL)
        iM = pM + tM * (pH - pM)
        iL = pL + tL * (pH - pL)
        rM = _row(pM, hM)
        rL = _row(pL, hL)
        rIL = _row(iL, 0.0)
        rIM = _row(iM, 0.0)
        for c in ti.static(range(4)):
            out[0, c] = rM[c]
            out[1, c] = rL[c]
            out[2, c] = rIL[c]
            out[3, c] = rM[c]
            out[4, c] = rIL[c]
            out[5, c] = rIM[c]
        out[6, 0] = 2.0
    elif hL <= 0.0:
        # one vertex under water: the triangle L, J_H, J_M
        tM = -hL / (hM - hL)
        tH = -hL / (hH - hL)
        jM = pL + tM * (pM - pL)
        jH = pL + tH * (pH - pL)
        rL = _row(pL, hL)
        rJH = _row(jH, 0.0)
        rJM = _row(jM, 0.0)
        for c in ti.static(range(4)):
            out[0, c] = rL[c]
            out[1, c] = rJH[c]
            out[2, c] = rJM[c]
        out[6, 0] = 1.0
    return out


@ti.func
def triangle_h_moment(h0: float, h1: float, h2: float) -> float:
    """Integral of h^2 over a planar triangle, divided by its area:
    (h0^2 + h1^2 + h2^2 + h0 h1 + h0 h2 + h1 h2) / 6."""
    return (h0 * h0 + h1 * h1 + h2 * h2 + h0 * h1 + h0 * h2 + h1 * h2) / 6.0

"""Hull meshes and their mass properties.

A hull is a closed, consistently oriented triangle mesh with outward normals,
in the *mesh frame*: x forward (bow), y to port, z up, metres. Built-in hulls:

- :func:`box` - a rectangular barge (length, beam, depth), origin at its centre;
- :func:`wigley` - the Wigley towing-tank hull (length, beam, draft), origin on
  the design waterline amidships;
- :func:`motorboat` - a ~5 m planing motorboat: V bottom with deadrise, pointed
  bow with a rising keel, flat transom; origin on the keel amidships;
- :func:`load_mesh` - an OBJ / STL / PLY file read by trimesh, rejected when it
  is not watertight or not consistently oriented.

Mass properties (:class:`Hull`) come from one of two loadings, scaled to
the given mass:

- *uniform solid* (``kg=None``): volume centroid and inertia of the closed
  mesh filled with matter of uniform density;
- *shell plus ballast* (``kg`` given, the height of the centre of gravity
  above the hull's lowest point, m): part of the mass is a shell of uniform
  areal density over the hull surface, the rest a point ballast on the
  centre of the keel (under the shell's centroid) - or, for a ``kg`` above
  the shell's centroid, a point weight at the deck - in the proportion that
  puts the centre of gravity at ``kg``. Real boats carry their weight low:
  the built-in motorboat and Wigley hull default to this loading
  (:data:`DEFAULT_KG`).

The centre of mass may be shifted further by ``com_offset`` (mesh frame, m,
parallel-axis theorem). The simulator's *body frame* has its origin at the
centre of mass and the mesh frame's axes.
"""

from __future__ import annotations

import dataclasses
import math
import os
from dataclasses import dataclass, field

import numpy as np
import trimesh

from boat_gym.configlang import ConfigTypeError, as_reals, check_number, is_real

__all__ = [
    "Hull",
    "box",
    "wigley",
    "motorboat",
    "load_mesh",
    "make_hull",
    "shell_properties",
    "default_kg",
    "HULL_NAMES",
    "DEFAULT_KG",
    "PHYSICS_RESOLUTION",
]

HULL_NAMES = ("box", "wigley", "motorboat")

#: Physics-mesh resolution of the built-in hulls with ``physics_mesh="coarse"``
#: (the default): the coarsest the generator authors whose top speed, turning
#: circle and heave / roll response stay within the validation report's
#: tolerances of the finest (``benchmarks/hull_convergence.py``, table in
#: docs/physics.md) and whose wake keeps its V (the report's wake half-angle
#: check; the motorboat's 8/2/1 mesh of 114 triangles fails it at 9.16 m/s).
#: Hulls not listed use their render mesh for the physics.
PHYSICS_RESOLUTION = {"motorboat": {"stations": 10, "bottom_rows": 2, "side_rows": 2}}
PHYSICS_MESHES = ("coarse", "render")


def _finish(vertices: np.ndarray, faces: np.ndarray, name: str) -> trimesh.Trimesh:
    """Merge coincident vertices, drop degenerate faces, orient outward."""
    mesh = trimesh.Trimesh(vertices=vertices, faces=faces, process=True, validate=False)
    mesh.merge_vertices(digits_vertex=9)
    mesh.update_faces(mesh.nondegenerate_faces(height=1e-9))
    # a face that appears twice (once per side of the centre plane) is a
    # zero-thickness fin where both sides meet: drop both copies
    _, inverse, counts = np.unique(
        np.sort(mesh.faces, axis=1), axis=0, return_inverse=True, return_counts=True
    )
    mesh.update_faces(counts[inverse.ravel()] == 1)
    mesh.remove_unreferenced_vertices()
    trimesh.repair.fix_normals(mesh, multibody=False)
    if not mesh.is_watertight or not mesh.is_winding_consistent:
        raise RuntimeError(f"internal error: the {name} hull mesh is not closed")
    if mesh.volume < 0:
        mesh.invert()
    return mesh


def _grid_faces(rows: int, cols: int, offset: int = 0) -> list[tuple[int, int, int]]:
    """Two triangles per cell of a rows x cols vertex grid (row-major)."""
    out = []
    for r in range(rows - 1):
        for c in range(cols - 1):
            a = offset + r * cols + c
            b, d = a + 1, a + cols
            out += [(a, d, b), (b, d, d + 1)]
    return out


def _positive(name: str, value: float, lo: float = 1e-3, hi: float = 1e3) -> float:
    return check_number(name, value, lo, hi, "m")


def _divisions(
    name: str, value: int, lo: int = 1, hi: int = 256, power_of_two: bool = False
) -> int:
    return check_number(name, value, lo, hi, integer=True, power_of_two=power_of_two)


def box(length: float = 4.0, beam: float = 2.0, depth: float = 1.0, divisions: int = 4):
    """A rectangular box hull centred on the origin.

    Args:
        length: along x, m. beam: along y, m. depth: along z, m.
        divisions: subdivisions per face edge (each face is a grid), a power
            of two (each midpoint subdivision doubles them); more gives a
            better buoyancy torque (the force stays exact).
    """
    length = _positive("length", length)
    beam = _positive("beam", beam)
    depth = _positive("depth", depth)
    n = _divisions("divisions", divisions, power_of_two=True)
    mesh = trimesh.creation.box(extents=(length, beam, depth))
    for _ in range(n.bit_length() - 1):
        mesh = mesh.subdivide()
    return _finish(mesh.vertices, mesh.faces, "box")


def wigley(
    length: float = 4.0,
    beam: float = 0.4,
    draft: float = 0.25,
    freeboard: float | None = None,
    nx: int = 32,
    nz: int = 8,
):
    """The Wigley parabolic hull: half-beam y = B/2 (1 - (2x/L)^2)(1 - (z/T)^2)
    for -T <= z <= 0, walls continued vertically up to the freeboard and a
    flat deck. Origin on the design waterline amidships.

    Args:
        length: L, m. beam: B, m. draft: T, m.
        freeboard: height of the deck above the waterline, m (default T).
        nx: stations along the length; nz: rows from keel to waterline.
    """
    L = _positive("length", length)
    B = _positive("beam", beam)
    T = _positive("draft", draft)
    F = _positive("freeboard", T if freeboard is None else freeboard)
    nx = _divisions("nx", nx, 4)
    nz = _divisions("nz", nz, 2)
    xs = np.linspace(-L / 2, L / 2, nx + 1)
    zs = np.concatenate([np.linspace(-T, 0.0, nz + 1), [F]])
    rows = []
    for z in zs:
        zeta = min(z / T, 0.0)
        rows.append([(x, B / 2 * (1 - (2 * x / L) ** 2) * (1 - zeta**2), z) for x in xs])
    port = np.array(rows).reshape(-1, 3)
    stbd = port * np.array([1.0, -1.0, 1.0])
    cols = nx + 1
    nrows = len(zs)
    faces = _grid_faces(nrows, cols) + [
        (a, c, b) for a, b, c in _grid_faces(nrows, cols, offset=len(port))
    ]
    # deck: strip between the port and starboard top rows
    top = (nrows - 1) * cols
    for c in range(cols - 1):
        p0, p1 = top + c, top + c + 1
        s0, s1 = p0 + len(port), p1 + len(port)
        faces += [(p0, p1, s0), (p1, s1, s0)]
    return _finish(np.vstack([port, stbd]), np.array(faces), "wigley")


def motorboat(
    length: float = 5.0,
    beam: float = 2.0,
    depth: float = 0.9,
    deadrise_deg: float = 15.0,
    bow_rise: float = 0.35,
    parallel_fraction: float = 0.45,
    stations: int = 20,
    bottom_rows: int = 4,
    side_rows: int = 3,
):
    """A planing motorboat: V bottom with deadrise, hard chines, flared topsides,
    a pointed bow whose keel rises ``bow_rise`` m, and a flat transom.
    Origin on the keel amidships (the keel at the transom is at z = 0).

    Args:
        length: overall length, m. beam: at the chine, m. depth: keel to sheer, m.
        deadrise_deg: bottom deadrise angle, degrees (0..35).
        bow_rise: height the keel rises towards the stem, m.
        parallel_fraction: aft fraction of the length with full beam.
        stations, bottom_rows, side_rows: resolution (stations along the
            length, rows from keel to chine and from chine to sheer).
    """
    L = _positive("length", length)
    B = _positive("beam", beam)
    D = _positive("depth", depth)
    deadrise_deg = check_number("deadrise_deg", deadrise_deg, 0.0, 35.0, "degrees")
    bow_rise = check_number(f"bow_rise (depth = {D:g} m)", bow_rise, 0.0, D, "m", hi_open=True)
    parallel_fraction = check_number("parallel_fraction", parallel_fraction, 0.0, 1.0, hi_open=True)
    ns = _divisions("stations", stations, 4)
    nb = _divisions("bottom_rows", bottom_rows, 1, 64)
    nside = _divisions("side_rows", side_rows, 1, 64)
    tanb = math.tan(math.radians(deadrise_deg))
    x_aft = -L / 2
    x_par = x_aft + parallel_fraction * L
    xs = np.linspace(x_aft, L / 2, ns + 1)
    half = []  # per station: points from keel (y=0) up to sheer on the port side
    for x in xs:
        s = 0.0 if x <= x_par else (x - x_par) / (L / 2 - x_par)
        b = B / 2 * math.sqrt(max(0.0, 1.0 - s**2))
        zk = bow_rise * s**2
        zc = min(zk + b * tanb, D * 0.8)
        flare = 1.0 + 0.08 * (1.0 - s)
        pts = [(x, b * i / nb, zk + (zc - zk) * i / nb) for i in range(nb + 1)]
        pts += [
            (x, b + (b * flare - b) * i / nside, zc + (D - zc) * i / nside)
            for i in range(1, nside + 1)
        ]
        half.append(pts)
    cols = nb + nside + 1
    port = np.array(half).reshape(-1, 3)  # rows = stations, cols = keel..sheer
    stbd = port * np.array([1.0, -1.0, 1.0])
    n = len(port)
    faces = _grid_faces(ns + 1, cols) + [(a, c, b) for a, b, c in _grid_faces(ns + 1, cols, n)]
    # deck between the sheer lines
    for r in range(ns):
        p0, p1 = r * cols + cols - 1, (r + 1) * cols + cols - 1
        faces += [(p0, p1, p0 + n), (p1, p1 + n, p0 + n)]
    # transom (station 0): fan from its centre
    centre = len(port) * 2
    ring = [i for i in range(cols)] + [n + i for i in range(cols - 1, 0, -1)]
    verts = np.vstack([port, stbd, [[x_aft, 0.0, D / 2]]])
    # close the ring over the deck centre line
    for i in range(len(ring)):
        faces.append((centre, ring[i], ring[(i + 1) % len(ring)]))
    return _finish(verts, np.array(faces), "motorboat")


def load_mesh(path: str, scale: float = 1.0) -> trimesh.Trimesh:
    """Load a hull from an OBJ, STL or PLY file (mesh frame: x forward, y port, z up, m).

    Raises:
        ValueError: missing file, unsupported format, or a mesh that is not
            watertight or not consistently oriented.
    """
    scale = check_number("scale", scale, 0.0, 1e3, lo_open=True)
    ext = os.path.splitext(str(path))[1].lower()
    if ext not in (".obj", ".stl", ".ply"):
        raise ValueError(f"hull mesh file must be .obj, .stl or .ply, got {path!r}")
    if not os.path.isfile(path):
        raise ValueError(f"hull mesh file {path!r} does not exist")
    mesh = trimesh.load(path, force="mesh", process=True)
    if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0:
        raise ValueError(f"hull mesh file {path!r} holds no triangle mesh")
    mesh.merge_vertices()
    mesh = check_closed(mesh, repr(path), copy=False)
    if scale != 1.0:
        mesh.apply_scale(float(scale))
    return mesh


def check_closed(mesh: trimesh.Trimesh, what: str, copy: bool = True) -> trimesh.Trimesh:
    """``mesh`` if it is a hull: watertight (closed), consistently oriented
    and enclosing a volume; a mesh that is all inside out (negative volume)
    comes back inverted (a copy unless ``copy`` is False), as
    :func:`load_mesh` does. ``what`` names the mesh in the messages.

    Raises:
        ValueError: an open or inconsistently oriented mesh, or one that
            encloses no volume.
    """
    if len(mesh.faces) == 0:
        raise ValueError(f"hull mesh {what} has no triangles")
    if not mesh.is_watertight:
        raise ValueError(
            f"hull mesh {what} is not watertight (closed); a hull must be closed "
            "(coincident vertices must be merged: mesh.merge_vertices())"
        )
    if not mesh.is_winding_consistent:
        raise ValueError(f"hull mesh {what} is not consistently oriented")
    volume = float(mesh.volume)
    size = float(np.max(mesh.extents)) if len(mesh.vertices) else 0.0
    if not math.isfinite(volume) or abs(volume) <= 1e-12 * size**3:
        raise ValueError(
            f"hull mesh {what} encloses no volume (volume {volume:.3g} m^3): a hull "
            "must enclose a volume > 0 (a flat or degenerate mesh has none)"
        )
    if volume < 0:
        mesh = mesh.copy() if copy else mesh
        mesh.invert()
    return mesh


def _check_array(name: str, value, shape: tuple, kinds: str = "f") -> np.ndarray:
    """``value`` a numpy array of ``shape`` (None: any length) and of a dtype
    kind in ``kinds``, every entry finite: ValueError naming ``name``."""
    arr = value if isinstance(value, np.ndarray) else None
    want = "x".join("n" if d is None else str(d) for d in shape)
    kind = "floats" if kinds == "f" else "ints"
    if (
        arr is None
        or arr.ndim != len(shape)
        or any(d is not None and d != n for d, n in zip(shape, arr.shape, strict=True))
        or arr.dtype.kind not in kinds
    ):
        got = f"{type(value).__name__}" if arr is None else f"{arr.dtype} {arr.shape}"
        raise ValueError(f"Hull.{name} must be a ({want}) numpy array of {kind}, got {got}")
    if kinds == "f" and not np.all(np.isfinite(arr)):
        raise ValueError(f"Hull.{name} must be finite")
    return arr


def _check_mesh_arrays(vname: str, fname: str, vertices, faces) -> None:
    v = _check_array(vname, vertices, (None, 3))
    f = _check_array(fname, faces, (None, 3), "iu")
    if len(v) < 4 or len(f) < 4:
        raise ValueError(
            f"Hull.{vname} and Hull.{fname} must hold a closed mesh (at least 4 vertices "
            f"and 4 triangles), got {len(v)} and {len(f)}"
        )
    if f.min() < 0 or f.max() >= len(v):
        raise ValueError(
            f"Hull.{fname} must index Hull.{vname}: ints in [0, {len(v) - 1}], "
            f"got [{int(f.min())}, {int(f.max())}]"
        )


@dataclass(frozen=True)
class Hull:
    """A hull mesh with mass properties.

    Attributes:
        name: hull name or file path.
        vertices: ``(V, 3)`` float64, *body frame* (origin at the centre of mass), m.
        faces: ``(T, 3)`` int32, counter-clockwise seen from outside.
        mass: kg.
        volume: enclosed volume of the mesh, m^3.
        centroid: volume centroid, mesh frame, m.
        com: centre of mass, mesh frame, m (centroid + com_offset).
        inertia: ``(3, 3)`` inertia tensor about the centre of mass, body axes, kg m^2.
        thrust_point: engine thrust point, body frame, m.
        area: total hull surface area S_b, m^2.
    """

    name: str
    vertices: np.ndarray
    faces: np.ndarray
    mass: float
    volume: float
    centroid: np.ndarray
    com: np.ndarray
    inertia: np.ndarray
    thrust_point: np.ndarray
    area: float
    extents: np.ndarray = field(default_factory=lambda: np.zeros(3))
    physics_vertices: np.ndarray | None = None
    physics_faces: np.ndarray | None = None

    @property
    def physics_mesh(self) -> tuple[np.ndarray, np.ndarray]:
        """``(vertices (V, 3) body frame m, faces (T, 3))`` of the mesh the
        hull-water forces are computed on: a coarser closed mesh of the same
        surface where one was built (``physics_vertices``), else the render
        mesh. The mass properties are always the render mesh's."""
        if self.physics_vertices is None:
            return self.vertices, self.faces
        return self.physics_vertices, self.physics_faces

    @property
    def physics_volume(self) -> float:
        """Enclosed volume of the physics mesh (m^3): what the forces see
        displaced when the hull is fully submerged."""
        v, f = self.physics_mesh
        a, b, c = (np.asarray(v, dtype=np.float64)[f[:, k]] for k in range(3))
        return float(abs(np.einsum("ij,ij->", a, np.cross(b, c))) / 6.0)

    def check_floats(self, rho: float, mass_scale: float = 1.0, name: str = "mass") -> None:
        """Raise ValueError (naming ``name``) when ``mass_scale`` times the
        hull's mass is more than the water (density ``rho``, kg/m^3) it
        displaces fully submerged: such a boat sinks (the model has no
        reserve of buoyancy above the mesh)."""
        limit = rho * self.physics_volume
        if self.mass * mass_scale > limit:
            what, most = f"{self.mass:.6g} kg", f"the largest mass is {limit:.6g} kg"
            if mass_scale != 1.0:
                what += f" x mass_scale {mass_scale:g} = {self.mass * mass_scale:.6g} kg"
                most = f"the largest mass_scale is {limit / self.mass:.3g}"
            raise ValueError(
                f"{name}: a boat of {what} sinks: its hull displaces at most {limit:.6g} kg "
                f"fully submerged ({rho:g} kg/m^3 x {self.physics_volume:.4g} m^3); {most}"
            )

    def check(self) -> None:
        """Check a hull that was not made by :meth:`from_mesh` (built field
        by field): ``vertices`` ``(V, 3)`` floats and ``faces`` ``(T, 3)``
        ints indexing them (the physics mesh's too, both or neither), every
        number finite, ``mass`` in [1, 1e7] kg, ``volume`` and ``area`` > 0,
        ``inertia`` ``(3, 3)`` symmetric positive definite.

        Raises:
            ValueError: naming the attribute.
        """
        if not isinstance(self.name, str):
            raise ValueError(f"Hull.name must be a string, got {self.name!r}")
        _check_mesh_arrays("vertices", "faces", self.vertices, self.faces)
        if (self.physics_vertices is None) != (self.physics_faces is None):
            raise ValueError("Hull.physics_vertices and Hull.physics_faces: give both or neither")
        if self.physics_vertices is not None:
            _check_mesh_arrays(
                "physics_vertices", "physics_faces", self.physics_vertices, self.physics_faces
            )
        check_number("Hull.mass", self.mass, 1.0, 1e7, "kg")
        check_number("Hull.volume", self.volume, 0.0, None, "m^3", lo_open=True)
        check_number("Hull.area", self.area, 0.0, None, "m^2", lo_open=True)
        for name in ("centroid", "com", "thrust_point", "extents"):
            _check_array(name, getattr(self, name), (3,))
        inertia = _check_array("inertia", self.inertia, (3, 3))
        scale = float(np.abs(inertia).max())
        if not np.allclose(inertia, inertia.T, rtol=0.0, atol=1e-9 * scale):
            raise ValueError(f"Hull.inertia must be symmetric, got {inertia.tolist()}")
        if not np.all(np.linalg.eigvalsh(inertia) > 0.0):
            raise ValueError(
                "Hull.inertia must be positive definite (principal moments > 0 kg m^2), "
                f"got principal moments {np.linalg.eigvalsh(inertia).tolist()}"
            )

    @property
    def num_triangles(self) -> int:
        return int(len(self.faces))

    @property
    def reach(self) -> float:
        """Farthest hull point (vertex or thrust point) from the centre of mass, m."""
        return float(
            max(np.linalg.norm(self.vertices, axis=1).max(), np.linalg.norm(self.thrust_point))
        )

    @property
    def length(self) -> float:
        """Overall length along body x, m."""
        return float(self.extents[0])

    @property
    def beam(self) -> float:
        """Overall beam along body y, m."""
        return float(self.extents[1])

    @property
    def kg(self) -> float:
        """Height of the centre of gravity above the hull's lowest point, m."""
        return float(-self.vertices[:, 2].min())

    @classmethod
    def from_mesh(
        cls,
        mesh: trimesh.Trimesh,
        mass: float,
        com_offset=(0.0, 0.0, 0.0),
        thrust_point=None,
        name: str = "mesh",
        kg: float | None = None,
    ) -> Hull:
        """Mass properties of ``mesh`` scaled to ``mass`` (kg, a number in
        [1, 1e7]).

        ``mesh`` must be a hull as :func:`load_mesh` requires one: watertight,
        consistently oriented and enclosing a volume; one that is all inside
        out is used inverted (``mesh`` itself is left as it is).

        Args:
            com_offset: shift of the centre of mass from the loading's centre
                of mass, mesh frame, m; the centre of mass must stay within
                the hull's extents (its bounding box).
            thrust_point: mesh-frame engine thrust point, m (default: the
                stern, on the centre line, 10% of the depth above the lowest
                point of the hull).
            kg: None for a uniform solid; else the height of the centre of
                gravity above the lowest point of the hull, m, strictly
                between the lowest and the highest point, reached with the
                shell-plus-ballast loading (module docstring).
        """
        if not isinstance(mesh, trimesh.Trimesh):
            raise TypeError(f"mesh must be a trimesh.Trimesh, got {type(mesh).__name__}")
        if not isinstance(name, str):
            raise ValueError(f"name must be a string, got {name!r}")
        mass = check_number("mass", mass, 1.0, 1e7, "kg")
        off = _vector("com_offset", com_offset)
        mesh = check_closed(mesh, repr(name))
        v = np.asarray(mesh.vertices, dtype=np.float64)
        lo, hi = v.min(axis=0), v.max(axis=0)
        volume = float(mesh.volume)
        if kg is None:
            centroid = np.asarray(mesh.center_mass, dtype=np.float64)
            # inertia about the centroid for unit density, scaled to the mass
            inertia_c = np.asarray(mesh.moment_inertia, dtype=np.float64) * (mass / volume)
        else:
            centroid, inertia_c = _shell_ballast(mesh, mass, kg)
        com = centroid + off
        slack = 1e-9 * float(np.max(hi - lo))
        if np.any(com < lo - slack) or np.any(com > hi + slack):
            raise ValueError(
                "com_offset must keep the centre of mass within the hull's extents "
                f"{np.round(lo, 3).tolist()} .. {np.round(hi, 3).tolist()} m (mesh frame): "
                f"the loading's centre of mass {np.round(centroid, 3).tolist()} plus "
                f"com_offset {off.tolist()} is {np.round(com, 3).tolist()}"
            )
        # moved to the centre of mass (parallel-axis theorem)
        d = off
        inertia = inertia_c + mass * (np.dot(d, d) * np.eye(3) - np.outer(d, d))
        if thrust_point is None:
            thrust_point = (lo[0], 0.0, lo[2] + 0.1 * (hi[2] - lo[2]))
        tp = _vector("thrust_point", thrust_point)
        return cls(
            name=name,
            vertices=v - com,
            faces=np.asarray(mesh.faces, dtype=np.int32),
            mass=mass,
            volume=volume,
            centroid=centroid,
            com=com,
            inertia=0.5 * (inertia + inertia.T),
            thrust_point=tp - com,
            area=float(mesh.area),
            extents=hi - lo,
        )


def _vector(name: str, value) -> np.ndarray:
    """``value`` as 3 finite numbers (m), float64; ValueError naming ``name``."""
    try:
        out = as_reals(value, nested_bools=True)
        ok = out.shape == (3,) and bool(np.all(np.isfinite(out)))
    except TypeError:
        ok = False
    if not ok:
        raise ValueError(f"{name} must be 3 finite numbers (m), got {value!r}")
    return out


def shell_properties(mesh: trimesh.Trimesh) -> tuple[float, np.ndarray, np.ndarray]:
    """Area (m^2), area centroid (m) and inertia tensor about that centroid of
    the hull surface as a shell of unit areal density (kg m^2 per kg/m^2),
    exact for the triangles: integral of r r^T over a triangle =
    A / 12 (sum r_i r_i^T + (sum r_i)(sum r_i)^T)."""
    tri = np.asarray(mesh.vertices, dtype=np.float64)[np.asarray(mesh.faces)]  # (T, 3, 3)
    area = 0.5 * np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1)
    total = float(area.sum())
    centroid = (area[:, None] * tri.mean(axis=1)).sum(axis=0) / total
    r = tri - centroid
    s = r.sum(axis=1)
    second = np.einsum("t,tij->ij", area / 12.0, np.einsum("tki,tkj->tij", r, r)) + np.einsum(
        "t,ti,tj->ij", area / 12.0, s, s
    )
    inertia = np.trace(second) * np.eye(3) - second
    return total, centroid, inertia


def _shell_ballast(mesh: trimesh.Trimesh, mass: float, kg: float) -> tuple[np.ndarray, np.ndarray]:
    """Centre of mass (mesh frame) and inertia about it of the shell-plus-ballast
    loading with its centre of gravity ``kg`` m above the hull's lowest point."""
    v = np.asarray(mesh.vertices, dtype=np.float64)
    lo, hi = v[:, 2].min(), v[:, 2].max()
    given = kg
    kg = float(kg) if is_real(kg) else math.nan  # not a bool, nor a string
    if not math.isfinite(kg) or not 0.0 < kg < hi - lo:
        raise ValueError(
            f"kg must be in (0, {hi - lo:.6g}) m, a number (above the hull's lowest point, "
            f"below its highest), got {given!r}"
        )
    area, c_shell, i_shell = shell_properties(mesh)
    z_g = lo + kg
    # the point weight sits on the keel below the shell's centroid, or at the
    # deck above it when the centre of gravity is to be above the shell's
    z_w = lo if z_g <= c_shell[2] else hi
    frac = 0.0 if z_w == c_shell[2] else (c_shell[2] - z_g) / (c_shell[2] - z_w)
    m_w = mass * frac
    m_s = mass - m_w
    com = np.array([c_shell[0], c_shell[1], z_g])
    point = np.array([c_shell[0], c_shell[1], z_w])

    def shift(m, d):
        return m * (np.dot(d, d) * np.eye(3) - np.outer(d, d))

    inertia = i_shell * (m_s / area) + shift(m_s, c_shell - com) + shift(m_w, point - com)
    return com, inertia


_DEFAULT_MASS = {"box": None, "wigley": None, "motorboat": 900.0}

#: Default loading of the built-in hulls: the centre of gravity's height above
#: the keel as a fraction of a builder parameter (None: uniform solid).
DEFAULT_KG = {"box": None, "wigley": (0.5, "draft"), "motorboat": (0.4, "depth")}


def default_kg(hull: str, hull_params: dict | None = None) -> float | None:
    """KG (m above the lowest point) of a built-in hull's default loading, or
    None (uniform solid) for the box and mesh files."""
    rule = DEFAULT_KG.get(hull)
    if rule is None:
        return None
    import inspect

    frac, key = rule
    builder = {"wigley": wigley, "motorboat": motorboat}[hull]
    value = (hull_params or {}).get(key, inspect.signature(builder).parameters[key].default)
    return frac * float(value)


def _build(builder, params: dict) -> trimesh.Trimesh:
    """``builder(**params)``, a bad keyword's ValueError naming ``hull_params``."""
    try:
        return builder(**params)
    except ValueError as exc:
        raise ValueError(f"hull_params: {exc}") from None


def make_hull(
    hull: str = "motorboat",
    hull_params: dict | None = None,
    mass: float | None = None,
    com_offset=(0.0, 0.0, 0.0),
    thrust_point=None,
    kg: float | None | str = "default",
    physics_mesh: str = "coarse",
) -> Hull:
    """Build a :class:`Hull` from a name in :data:`HULL_NAMES` or a mesh path.

    Args:
        hull: ``"box"``, ``"wigley"``, ``"motorboat"`` or a path to an
            .obj/.stl/.ply file.
        hull_params: keyword arguments of the hull builder (:func:`box`:
            ``length``, ``beam``, ``depth``, ``divisions``; :func:`wigley`:
            ``length``, ``beam``, ``draft``, ``freeboard``, ``nx``, ``nz``;
            :func:`motorboat`: see its signature; a file: ``scale``).
        mass: kg (default: 900 kg for the motorboat, half the displaced mass of
            the closed volume for box and wigley files: it floats at about half
            its depth).
        com_offset: mesh frame, m. thrust_point: mesh frame, m.
        kg: centre of gravity above the hull's lowest point, m, with the
            shell-plus-ballast loading; None: uniform solid; ``"default"``:
            the hull's default loading (:func:`default_kg`: the box and mesh
            files a uniform solid, the Wigley hull KG = 0.5 draft, the
            motorboat KG = 0.4 depth).
        physics_mesh: ``"coarse"``: the forces are computed on a coarser
            mesh of the same surface where :data:`PHYSICS_RESOLUTION` lists
            one for the hull (the render mesh keeps ``hull_params``'
            resolution); ``"render"``: on the render mesh.
    """
    if physics_mesh not in PHYSICS_MESHES:
        raise ValueError(f"physics_mesh must be one of {PHYSICS_MESHES}, got {physics_mesh!r}")
    if hull_params is not None and not isinstance(hull_params, dict):
        raise ConfigTypeError(
            f"hull_params must be a mapping of the hull builder's keywords, "
            f"got {type(hull_params).__name__} {hull_params!r}"
        )
    params = dict(hull_params or {})
    builders = {"box": box, "wigley": wigley, "motorboat": motorboat}
    if hull in builders:
        import inspect

        allowed = set(inspect.signature(builders[hull]).parameters)
        unknown = set(params) - allowed
        if unknown:
            raise ValueError(
                f"unknown hull_params {sorted(unknown, key=str)} for hull {hull!r}; "
                f"allowed: {sorted(allowed)}"
            )
        mesh = _build(builders[hull], params)
        name = hull
    elif isinstance(hull, str) and os.path.splitext(hull)[1].lower() in (".obj", ".stl", ".ply"):
        unknown = set(params) - {"scale"}
        if unknown:
            raise ValueError(
                f"unknown hull_params {sorted(unknown, key=str)} for a mesh file; "
                "allowed: ['scale']"
            )
        if "scale" in params:
            try:
                check_number("scale", params["scale"], 0.0, 1e3, lo_open=True)
            except ValueError as exc:
                raise ValueError(f"hull_params: {exc}") from None
        mesh = load_mesh(hull, **params)
        name = hull
    else:
        raise ValueError(f"hull must be one of {HULL_NAMES} or a .obj/.stl/.ply path, got {hull!r}")
    if mass is None:
        mass = _DEFAULT_MASS.get(name) or 0.5 * 1000.0 * float(mesh.volume)
    if thrust_point is None and name == "motorboat":
        lo = mesh.vertices.min(axis=0)
        thrust_point = (lo[0] - 0.1, 0.0, lo[2] - 0.25)  # outboard's propeller below the keel
    if isinstance(kg, str):
        if kg != "default":
            raise ValueError(f"kg must be a number (m), None or 'default', got {kg!r}")
        kg = default_kg(name, params)
    hull = Hull.from_mesh(mesh, mass, com_offset, thrust_point, name=name, kg=kg)
    coarse = PHYSICS_RESOLUTION.get(name) if physics_mesh == "coarse" else None
    if coarse is not None:
        # the same surface authored coarser (never finer than the render mesh)
        res = {k: min(int(params.get(k, v)), v) for k, v in coarse.items()}
        pm = builders[name](**{**params, **res})
        hull = dataclasses.replace(
            hull,
            physics_vertices=np.asarray(pm.vertices, dtype=np.float64) - hull.com,
            physics_faces=np.asarray(pm.faces, dtype=np.int32),
        )
    return hull

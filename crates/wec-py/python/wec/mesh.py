"""Bodies for :func:`wec.bem`: generated shapes, mesh files, or numpy vertices and faces.

Each function returns a :class:`Body` meshed exactly as ``wec bem`` meshes it (the
library ``wec_bem::bodies``): the symmetry the solver exploits and an interior free-surface
lid that removes irregular frequencies. Dimensions in metres.
"""
from __future__ import annotations

import os
from typing import Optional, Tuple, Union

import numpy as np

from . import _wec

Body = _wec.Body

_SYM = "auto"


def hemisphere(radius: float, *, panels: int = 64, symmetry: str = _SYM, lid: bool = True) -> Body:
    """Hemisphere of ``radius`` [m], centre on the free surface (Exercise 3.1).

    Parameters
    ----------
    radius : float
        a [m], > 0.
    panels : int, default 64
        Panels around (a multiple of 4, 8 to 4096); ``panels/4`` rows down, graded towards
        the waterline (the CLI's default mesh: Table 3.1 within 0.2 % (A*) and 0.6 % (B*)
        for ka <= 3, docs/validation.md).
    symmetry : {"auto", "none", "mirror-y", "mirror-xy", "rotation"}
        The symmetry the solver uses (auto: rotational).
    lid : bool, default True
        Interior free-surface lid (irregular-frequency removal).
    """
    return _wec.mesh_generated("hemisphere", radius=radius, panels=panels, symmetry=symmetry, lid=lid)


def cylinder(radius: float, draft: float, *, panels: int = 64, symmetry: str = _SYM, lid: bool = True) -> Body:
    """Truncated vertical cylinder of ``radius`` and ``draft`` [m] (see :func:`hemisphere`)."""
    return _wec.mesh_generated("cylinder", radius=radius, draft=draft, panels=panels, symmetry=symmetry, lid=lid)


def annulus(radius: float, inner_radius: float, draft: float, *, panels: int = 64, symmetry: str = _SYM,
            lid: bool = True) -> Body:
    """Ring float with a flat bottom: outer ``radius``, ``inner_radius``, ``draft`` [m]."""
    return _wec.mesh_generated("annulus", radius=radius, inner_radius=inner_radius, draft=draft,
                               panels=panels, symmetry=symmetry, lid=lid)


def float_ex33(radius: float, *, panels: int = 64, symmetry: str = _SYM, lid: bool = True) -> Body:
    """The Exercise 3.3 float of outer radius a (closed, with its hole; volume 3.031 a^3)."""
    return _wec.mesh_generated("float", radius=radius, panels=panels, symmetry=symmetry, lid=lid)


def box(length: float, width: float, draft: float, *, panels: int = 64, symmetry: str = _SYM,
        lid: bool = True) -> Body:
    """Rectangular box, ``length`` along x, ``width`` along y, ``draft`` [m]; ``panels``
    along the longest edge (auto symmetry: two mirror planes)."""
    return _wec.mesh_generated("box", length=length, width=width, draft=draft, panels=panels,
                               symmetry=symmetry, lid=lid)


def plate(width: float, thickness: float, draft: float, *, panels: int = 64, symmetry: str = _SYM,
          lid: bool = True) -> Body:
    """Thin vertical plate (flap): ``width`` along y, ``thickness`` along x, ``draft`` [m]."""
    return _wec.mesh_generated("plate", width=width, thickness=thickness, draft=draft, panels=panels,
                               symmetry=symmetry, lid=lid)


def from_file(path: Union[str, "os.PathLike[str]"], *, clip: bool = False, symmetry: str = _SYM,
              lid: bool = True) -> Body:
    """A mesh file: ``.stl`` (ASCII or binary), WAMIT ``.gdf``, NEMOH ``.dat``.

    Parameters
    ----------
    clip : bool, default False
        Keep only the part below the free surface z = 0.
    symmetry : str
        auto: the file's flags (GDF ISX/ISY, NEMOH ISYM).
    """
    return _wec.mesh_file(os.fspath(path), clip=clip, symmetry=symmetry, lid=lid)


def from_arrays(vertices, faces, *, clip: bool = False, symmetry: str = "none", lid: bool = True) -> Body:
    """A mesh from numpy arrays.

    Parameters
    ----------
    vertices : array_like, shape (n, 3)
        Vertex coordinates [m], z up, z = 0 the free surface.
    faces : array_like of int, shape (m, 3) or (m, 4)
        0-based vertex indices of triangles or quadrilaterals, counter-clockwise seen from
        the water (outward normals). The mesh is checked (closed at the waterline, outward,
        below the water) as a mesh file is.
    """
    v = np.ascontiguousarray(vertices, dtype=np.float64)
    f = np.ascontiguousarray(faces, dtype=np.int64)
    if v.ndim != 2 or f.ndim != 2:
        raise ValueError("vertices must be (n, 3) and faces (m, 3) or (m, 4)")
    return _wec.mesh_arrays(v, f, clip=clip, symmetry=symmetry, lid=lid)


def arrays(body: Body) -> Tuple[np.ndarray, np.ndarray]:
    """Vertices (n, 3) and faces (m, 4) of the whole wetted surface of ``body``."""
    return body.arrays()

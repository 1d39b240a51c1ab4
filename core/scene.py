"""The canonical scene: plain Python data, no ``bpy``.

Readers turn a file into a :class:`Scene`; the Blender builder turns a Scene
into Blender data; the Blender walker turns Blender data back into a Scene;
writers turn a Scene into a file.  Blender is the canonical *form* a user sees;
this module is the canonical *contract* between the format layer and the
Blender layer, in the way the glTF add-on keeps its format layer apart.

Conventions (fixed here once, used by every reader and writer):

* Frame: Blender's world frame, right-handed, Z up, metres (scene units).
  Each reader converts from its own frame with ``core.formulas.frames``.
* Colours: linear Rec.709/sRGB primaries, as ``(r, g, b)`` float tuples.
* A parameter value (``Value``) is a float, an RGB tuple, a :class:`Spectrum`,
  a :class:`Blackbody` or a :class:`TextureRef`.
* Roughness is stored as microfacet ``alpha`` (``alpha_u``/``alpha_v``) with
  its ``distribution``; readers convert from their own roughness convention.
* Only what the source sets is stored.  Where a source renderer's default
  differs from the canonical default listed in ``MATERIAL_PARAMS`` the reader
  writes the source default explicitly (it is a fact of the source scene).
* Every element may carry ``source``: the untouched :class:`SourceRecord`, so a
  writer of the same format can reproduce what it cannot otherwise express.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Optional, Union

import numpy as np


@dataclass
class Location:
    """A place in a source file, for errors and warnings."""
    path: str
    line: int = 0
    column: int = 0

    def __str__(self) -> str:
        s = f"{self.path}:{self.line}" if self.line else self.path
        return f"{s}:{self.column}" if self.column else s


@dataclass
class Param:
    """One typed parameter as the source file wrote it (e.g. pbrt ``"float fov" 45``)."""
    type: str
    value: Any


@dataclass
class SourceRecord:
    """The untouched source statement: format, directive, type and typed parameters."""
    format: str
    directive: str
    type: str = ""
    params: dict = field(default_factory=dict)   # name -> Param
    location: Optional[Location] = None
    #: For a statement kept only as this record (``Scene.passthrough``): the graphics state it
    #: was read in, in the source format's own terms, so a writer of that format can put it
    #: back (pbrt: "ctm" 4x4 in pbrt's world frame, "world", "group", "material", "reverse",
    #: "inside"/"outside", "area" (the AreaLightSource record), "text" of an unknown directive).
    state: dict = field(default_factory=dict)


@dataclass
class Spectrum:
    """A tabulated spectrum (nm, value); ``name`` keeps a named preset such as ``metal-Au-eta``."""
    wavelengths: np.ndarray
    values: np.ndarray
    name: str = ""


@dataclass
class Blackbody:
    """Blackbody emission at ``temperature`` kelvin, normalised to peak 1, times ``scale``."""
    temperature: float
    scale: float = 1.0


@dataclass
class TextureRef:
    name: str


Value = Union[float, tuple, Spectrum, Blackbody, TextureRef]


# --- materials -------------------------------------------------------------

#: The closed list of canonical BSDF kinds and the parameters each understands,
#: with the canonical default (None: no default, must be set or is absent).
MATERIAL_PARAMS: dict = {
    "diffuse": {"reflectance": (0.5, 0.5, 0.5), "alpha": None},
    "dielectric": {"int_ior": 1.5046, "ext_ior": 1.000277,
                   "specular_reflectance": 1.0, "specular_transmittance": 1.0},
    "thin_dielectric": {"int_ior": 1.5046, "ext_ior": 1.000277,
                        "specular_reflectance": 1.0, "specular_transmittance": 1.0},
    "rough_dielectric": {"int_ior": 1.5046, "ext_ior": 1.000277, "alpha_u": 0.1,
                         "alpha_v": 0.1, "distribution": "beckmann",
                         "specular_reflectance": 1.0, "specular_transmittance": 1.0},
    "conductor": {"eta": None, "k": None, "preset": None, "alpha_u": 0.0,
                  "alpha_v": 0.0, "distribution": "beckmann", "specular_reflectance": 1.0},
    "coated_diffuse": {"reflectance": (0.5, 0.5, 0.5), "int_ior": 1.49, "ext_ior": 1.000277,
                       "alpha_u": 0.0, "alpha_v": 0.0, "distribution": "beckmann",
                       "specular_reflectance": 1.0, "thickness": None, "coat_albedo": None},
    "coated_conductor": {"eta": None, "k": None, "preset": None, "alpha_u": 0.0,
                         "alpha_v": 0.0, "int_ior": 1.5, "coat_alpha": 0.0,
                         "distribution": "beckmann", "thickness": None},
    "diffuse_transmission": {"reflectance": (0.25, 0.25, 0.25),
                             "transmittance": (0.25, 0.25, 0.25)},
    "mix": {"weight": 0.5},                   # children[0]*(1-w) + children[1]*w
    "mask": {"opacity": 1.0},                 # children[0] where opaque, nothing elsewhere
    "bump": {"height": None, "scale": 1.0},   # children[0] with a height-field bump
    "normal_map": {"normal": None},           # children[0] with a tangent-space normal map
    "two_sided": {},                          # children[0] (front) and optional children[1] (back)
    "measured": {"filename": None},
    "principled": {"base_color": (0.8, 0.8, 0.8), "roughness": 0.5, "metallic": 0.0,
                   "specular": 0.5, "ior": 1.5, "transmission": 0.0, "anisotropic": 0.0,
                   "sheen": 0.0, "clearcoat": 0.0, "clearcoat_roughness": 0.03},
    "interface": {},                          # no surface: only bounds a medium
    "passthrough": {},                        # unknown: only the source record is meaningful
}
MATERIAL_KINDS = tuple(MATERIAL_PARAMS)


@dataclass
class Material:
    name: str
    kind: str
    params: dict = field(default_factory=dict)     # canonical name -> Value (or str)
    children: list = field(default_factory=list)   # names of other Materials (mix, mask, bump, two_sided)
    source: Optional[SourceRecord] = None


# --- textures --------------------------------------------------------------

TEXTURE_KINDS = ("image", "constant", "checkerboard", "scale", "mix", "bilerp", "dots", "fbm",
                 "wrinkled", "windy", "marble", "uv", "brick", "passthrough",
                 "vertex_color")    # vertex_color: the mesh's Mesh.colors (params: none)


@dataclass
class Texture:
    """``params``: canonical names (``filename``; ``scale``: ``tex`` x ``scale``; ``mix``/``checkerboard``: ``tex1``, ``tex2``...)."""
    name: str
    kind: str
    params: dict = field(default_factory=dict)
    value_type: str = "color"                      # "color" or "float"
    mapping: dict = field(default_factory=dict)    # kind (uv/spherical/cylindrical/planar), uscale, vscale, udelta, vdelta
    source: Optional[SourceRecord] = None


# --- geometry --------------------------------------------------------------

@dataclass
class Mesh:
    """Polygon mesh with per-vertex attributes.

    ``indices`` is a flat int array; ``face_sizes`` is None for all triangles,
    else the vertex count of each face.  Winding is counter-clockwise seen from
    the front (Blender's and the renderers' convention in a right-handed frame).

    ``colors`` are per-vertex colours as the renderer uses them, linear RGB floats
    (not clamped): float values in a file are kept as stored (Mitsuba 3's ``vertex_color``
    attribute is raw), 8/16-bit integer PLY colours are normalised and sRGB-decoded (as
    Mitsuba 0.x, Blender and mitsuba 3.9.1 for 16 bits do; 3.9.1 keeps 8 bits raw).  Per-face
    colours become per-vertex ones in the reader (vertices split per face): one convention.
    """
    name: str
    positions: np.ndarray                       # (n, 3) float
    indices: np.ndarray                         # (k,) int
    face_sizes: Optional[np.ndarray] = None     # (m,) int, None = triangles
    normals: Optional[np.ndarray] = None        # (n, 3)
    uvs: Optional[np.ndarray] = None            # (n, 2), v up (OpenGL/Blender convention)
    source: Optional[SourceRecord] = None
    filename: str = ""                          # the file the mesh came from, if any
    colors: Optional[np.ndarray] = None         # (n, 3) linear, per vertex (see below)

    @property
    def face_count(self) -> int:
        return len(self.indices) // 3 if self.face_sizes is None else len(self.face_sizes)

    def triangle_count(self) -> int:
        if self.face_sizes is None:
            return len(self.indices) // 3
        return int(np.sum(np.maximum(self.face_sizes - 2, 0)))


#: Analytic shapes and their exact parameters, in their own local frame
#: (sphere at the origin; disk/rectangle in the xy plane facing +z; cylinder along z;
#: cube [-1, 1]^3; rectangle [-1, 1]^2).
SHAPE_PARAMS = {
    "sphere": {"radius": 1.0, "zmin": None, "zmax": None, "phimax": 360.0},
    "disk": {"radius": 1.0, "inner_radius": 0.0, "height": 0.0, "phimax": 360.0},
    "cylinder": {"radius": 1.0, "zmin": -1.0, "zmax": 1.0, "phimax": 360.0},
    "rectangle": {},
    "cube": {},
    "cone": {"radius": 1.0, "height": 1.0, "phimax": 360.0},
    "paraboloid": {"radius": 1.0, "zmin": 0.0, "zmax": 1.0, "phimax": 360.0},
    "hyperboloid": {"p1": (0, 0, 0), "p2": (1, 1, 1), "phimax": 360.0},
    "mesh": {},
    "curve": {},
}


@dataclass
class Shape:
    kind: str                                   # a key of SHAPE_PARAMS
    params: dict = field(default_factory=dict)
    mesh: str = ""                              # Mesh name (kind "mesh", or a display mesh)
    flip_normals: bool = False
    source: Optional[SourceRecord] = None


@dataclass
class Object:
    name: str
    matrix: np.ndarray                          # (4, 4) float64, local -> Blender world
    shape: Optional[Shape] = None
    material: str = ""
    emission: Optional["Light"] = None          # area emitter on this shape
    interior_medium: str = ""
    exterior_medium: str = ""
    instance_of: str = ""                       # InstanceGroup name: this object is an instance
    motion_matrix: Optional[np.ndarray] = None  # transform at shutter close (pbrt ActiveTransform)
    source: Optional[SourceRecord] = None


@dataclass
class InstanceGroup:
    """A reusable group of objects (pbrt ObjectBegin, Mitsuba shapegroup)."""
    name: str
    objects: list = field(default_factory=list)


# --- lights, world, media ----------------------------------------------------

LIGHT_KINDS = ("point", "spot", "distant", "area", "sun", "goniometric", "projection")


@dataclass
class Light:
    """A light with its radiometric quantity.

    ``color`` scales the quantity: point/spot ``intensity`` (W/sr), area
    ``radiance`` (W/(m^2 sr)), distant/sun ``irradiance`` (W/m^2).  Values are
    the renderer's linear RGB (or spectral) numbers; ``scale`` multiplies them.
    """
    name: str
    kind: str
    color: Any = (1.0, 1.0, 1.0)
    scale: float = 1.0
    matrix: Optional[np.ndarray] = None         # light frame; emits along local -Z (Blender)
    params: dict = field(default_factory=dict)  # cone_angle, cone_delta_angle (degrees), two_sided, filename...
    source: Optional[SourceRecord] = None


@dataclass
class World:
    """``kind``: constant, envmap, sky, sun_sky.  ``matrix`` maps Blender's
    equirectangular frame (see ``formulas.envmap``) to the world."""
    kind: str = "constant"
    color: Any = (0.0, 0.0, 0.0)
    scale: float = 1.0
    filename: str = ""
    matrix: Optional[np.ndarray] = None
    params: dict = field(default_factory=dict)  # sun direction, turbidity...
    source: Optional[SourceRecord] = None


@dataclass
class Medium:
    name: str
    kind: str                                   # homogeneous, grid, passthrough
    params: dict = field(default_factory=dict)  # sigma_a, sigma_s, scale, g, filename...
    source: Optional[SourceRecord] = None


# --- rendering options -----------------------------------------------------

@dataclass
class Camera:
    """``fov`` in degrees measured on ``fov_axis`` (x, y, diagonal); ``matrix``
    is camera -> world in Blender's camera convention (looks down -Z, +Y up)."""
    matrix: np.ndarray = field(default_factory=lambda: np.eye(4))
    projection: str = "perspective"             # perspective, orthographic, spherical, realistic
    fov: Optional[float] = None
    fov_axis: str = "x"
    ortho_scale: Optional[float] = None         # full width of the view on fov_axis
    lens_radius: float = 0.0
    focal_distance: Optional[float] = None
    near_clip: Optional[float] = None
    far_clip: Optional[float] = None
    shutter_open: Optional[float] = None
    shutter_close: Optional[float] = None
    screen_window: Optional[tuple] = None
    medium: str = ""
    params: dict = field(default_factory=dict)
    source: Optional[SourceRecord] = None


#: Canonical pixel-filter radius (pixels) when ``filter_params`` sets none: pbrt-v3's
#: defaults (pbrt-v3 file-format page, "Filters": box 0.5, gaussian/mitchell/triangle 2,
#: sinc 4).  A reader whose renderer has another default stores it explicitly; a writer
#: whose renderer has another default (LuxCore: Blackman-Harris 2.0) writes this one.
FILTER_RADIUS = {"box": 0.5, "gaussian": 2.0, "mitchell": 2.0, "triangle": 2.0, "sinc": 4.0}


@dataclass
class RenderSettings:
    width: int = 0
    height: int = 0
    integrator: str = ""                        # path, volpath, bdpt, direct, sppm, mlt, photon...
    max_depth: Optional[int] = None             # path segments from the camera (Mitsuba convention)
    rr_depth: Optional[int] = None
    sampler: str = ""
    spp: Optional[int] = None
    filter: str = ""
    filter_params: dict = field(default_factory=dict)
    output: str = ""
    integrator_params: dict = field(default_factory=dict)
    sources: list = field(default_factory=list)  # SourceRecords for Camera/Film/Sampler/... statements
    #: The source's world up axis where it differs from its format family's convention: "y" for
    #: a Y-up LuxRender/LuxCore scene the reader turned upright (core/up_axis.py); the Lux writers
    #: turn it back.  "" (the default): the family's convention.
    up_axis: str = ""


@dataclass
class Scene:
    source_path: str = ""
    source_format: str = ""                     # e.g. "pbrt-v3", "mitsuba-0.6", "luxrender", "luxcore"
    render: RenderSettings = field(default_factory=RenderSettings)
    camera: Optional[Camera] = None
    world: Optional[World] = None
    objects: list = field(default_factory=list)
    meshes: dict = field(default_factory=dict)       # name -> Mesh
    materials: dict = field(default_factory=dict)    # name -> Material
    textures: dict = field(default_factory=dict)     # name -> Texture
    lights: list = field(default_factory=list)
    media: dict = field(default_factory=dict)        # name -> Medium
    instance_groups: dict = field(default_factory=dict)  # name -> InstanceGroup
    passthrough: list = field(default_factory=list)  # SourceRecords kept verbatim (unknown statements)

    def add_mesh(self, mesh: Mesh) -> str:
        """Store ``mesh`` under a unique name and return that name."""
        base, name, i = mesh.name or "mesh", mesh.name or "mesh", 1
        while name in self.meshes:
            i += 1
            name = f"{base}.{i:03d}"
        mesh.name = name
        self.meshes[name] = mesh
        return name

    def unique_name(self, table: dict, base: str) -> str:
        name, i = base, 1
        while name in table:
            i += 1
            name = f"{base}.{i:03d}"
        return name

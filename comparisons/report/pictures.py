"""Pictures of planar beams at one instant, rendered off-screen with pyvista, as PNG bytes for the HTML report.

Model-agnostic: the caller describes each beam by a `BeamShape` (material coordinates, deformed centreline in
the global x-y plane, a colour field, the section) and `render_beams` draws them.

What the picture shows:
- Deformation is magnified about each beam's chord (the segment from its first to its last centreline point,
  which is the rigid reference at that instant): a point drawn at chord(x) + m (position - chord(x)). The chord
  ends are not moved, so joined beams stay joined. The factor is printed with the title.
- Each beam is the solid of its real section, b (out of plane, z) by h (in plane, across the centreline), swept
  along the magnified centreline. Nothing is thickened.
- Main view (left): the whole system seen square from +z in parallel projection, so the magnified shape is
  drawn without distortion. A 4 mm section on a 1-2 m system is then about one pixel wide; supersampling keeps
  that line continuous and its colour readable, but it cannot show the solid as a solid.
- Close-up (top right): a short piece of the same solid (15 section heights by default), cut out around the
  most strained section and marked by a blue square in the main view. In parallel projection, seen from +z
  turned toward the piece's start and its +normal side, it shows the top face, a side face and the cut
  rectangle b x h at true scale, with its edges drawn.
- The colour field (for instance the largest |eps_p| over a section's fibres; the caller decides) colours the
  solid; the scale is bottom right. A fixed `colour_range` makes several pictures share one scale (values
  outside it take the end colours). Zero is grey, so an elastic beam looks like plain steel.

pyvista is imported on first use, so the geometry functions work without it.
"""
from __future__ import annotations

import io
import math
import os
from dataclasses import dataclass

import numpy as np

# Grey for zero (elastic metal), then warm colours as plastic strain grows.
STRAIN_COLOURS = ("#8a949f", "#f2d14b", "#ef7d22", "#d42a1e", "#8e0152")
# Below this largest deflection (relative to the beam length) a beam counts as straight: magnifying rounding
# noise would draw nonsense.
STRAIGHT_BELOW = 1e-9


@dataclass(frozen=True)
class BeamShape:
    """One beam at one instant.

    Parameters
    ----------
    x_ref : array_like, shape (n,)
        Material coordinates along the beam (m), increasing, from 0 to the length l; n >= 2.
    position : array_like, shape (n, 2)
        The deformed centreline in the global plane (m).
    colour : array_like, shape (n,)
        The colour field at those points (e.g. the largest |eps_p| of the section's fibres).
    width : float
        Section size b out of the plane (z) (m).
    height : float
        Section size h in the plane, across the centreline (m).
    label : str, optional
        The beam's name, used in the zoom panel's caption.

    Raises
    ------
    ValueError
        When x_ref is not increasing and 1-D, or position and colour do not match it in shape.
    """
    x_ref: np.ndarray
    position: np.ndarray
    colour: np.ndarray
    width: float
    height: float
    label: str = ""

    def __post_init__(self):
        x = np.asarray(self.x_ref, float)
        r = np.asarray(self.position, float)
        c = np.asarray(self.colour, float)
        if x.ndim != 1 or len(x) < 2 or np.any(np.diff(x) <= 0):
            raise ValueError("x_ref must be an increasing 1-D array of at least two points")
        if r.shape != (len(x), 2) or c.shape != x.shape:
            raise ValueError(f"position must be ({len(x)}, 2) and colour ({len(x)},), "
                             f"got {r.shape} and {c.shape}")
        object.__setattr__(self, "x_ref", x)
        object.__setattr__(self, "position", r)
        object.__setattr__(self, "colour", c)


# ----------------------------------------------------------------------------------------------- geometry

def chord_points(shape: BeamShape) -> np.ndarray:
    """The points of the chord at the beam's material coordinates, in proportion to x_ref.

    Parameters
    ----------
    shape : BeamShape
        The beam.

    Returns
    -------
    ndarray, shape (n, 2)
        Points on the segment from the first to the last centreline point (m).
    """
    x, r = shape.x_ref, shape.position
    s = (x - x[0]) / (x[-1] - x[0])
    return r[0] + s[:, None] * (r[-1] - r[0])


def deflection_from_chord(shape: BeamShape) -> np.ndarray:
    """The distance of each centreline point from its chord point.

    Parameters
    ----------
    shape : BeamShape
        The beam.

    Returns
    -------
    ndarray, shape (n,)
        The distances (m).
    """
    return np.linalg.norm(shape.position - chord_points(shape), axis=1)


def magnified_centreline(shape: BeamShape, magnification: float) -> np.ndarray:
    """The centreline drawn with its deformation from the chord magnified: chord + m (position - chord).

    Parameters
    ----------
    shape : BeamShape
        The beam.
    magnification : float
        The factor m on the deformation.

    Returns
    -------
    ndarray, shape (n, 2)
        The drawn centreline (m); its ends are the beam's own.
    """
    chord = chord_points(shape)
    return chord + magnification * (shape.position - chord)


def choose_magnification(shapes, *, largest_fraction: float = 0.1) -> float:
    """The largest 1-2-5 magnification that draws no deflection larger than `largest_fraction` of its beam.

    The 1-2-5 numbers are 1, 2, 5, 10, 20, ... The drawn deflection then lies between 0.4 and 1 times
    `largest_fraction` of the length (1-2-5 steps are at most 2.5 apart): 4-10 % of the length by default.

    Parameters
    ----------
    shapes : iterable of BeamShape
        Every beam of every picture that shares the magnification.
    largest_fraction : float, optional
        The largest drawn deflection from a chord, as a fraction of that beam's length.

    Returns
    -------
    float
        The magnification; never below 1 (and 1 when every beam is straight).
    """
    wanted = math.inf
    for shape in shapes:
        length = shape.x_ref[-1] - shape.x_ref[0]
        deflection = deflection_from_chord(shape).max()
        if deflection > STRAIGHT_BELOW * length:
            wanted = min(wanted, largest_fraction * length / deflection)
    if not math.isfinite(wanted) or wanted <= 1.0:
        return 1.0
    decade = 10.0 ** math.floor(math.log10(wanted))
    # a float of wanted/decade a hair under 2 or 5 must not drop a whole step
    mantissa = max(step for step in (1.0, 2.0, 5.0) if step <= wanted / decade * (1 + 1e-12))
    return mantissa * decade


def refined(shape: BeamShape, points: int) -> BeamShape:
    """The same beam at `points` evenly spaced material points, for smooth drawing.

    The centreline is interpolated by a cubic spline through the given points (smooth like the beam between
    nodes), the colour field linearly.

    Parameters
    ----------
    shape : BeamShape
        The beam.
    points : int
        The number of points wanted.

    Returns
    -------
    BeamShape
        The resampled beam; `shape` itself if it already has as many points or more.
    """
    if len(shape.x_ref) >= points:
        return shape
    from scipy.interpolate import CubicSpline
    x = np.linspace(shape.x_ref[0], shape.x_ref[-1], points)
    # not-a-knot: through 2 or 3 points the spline is the line or the parabola through them
    position = CubicSpline(shape.x_ref, shape.position, axis=0)(x)
    return BeamShape(x, position, np.interp(x, shape.x_ref, shape.colour), shape.width, shape.height, shape.label)


def section_frames(centreline: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unit tangents and in-plane normals (tangent turned +90 degrees) of a drawn centreline.

    Parameters
    ----------
    centreline : ndarray, shape (n, 2)
        The centreline's points.

    Returns
    -------
    tangent : ndarray, shape (n, 2)
        Unit tangents, by central differences (one-sided at the ends).
    normal : ndarray, shape (n, 2)
        Unit normals, the tangents turned +90 degrees.
    """
    tangent = np.gradient(centreline, axis=0)
    tangent /= np.linalg.norm(tangent, axis=1, keepdims=True)
    normal = np.column_stack([-tangent[:, 1], tangent[:, 0]])
    return tangent, normal


def swept_solid(centreline: np.ndarray, width: float, height: float, colour=None):
    """The beam's solid: its rectangular section swept along a centreline, centred on it.

    Parameters
    ----------
    centreline : ndarray, shape (n, 2)
        The drawn centreline (m).
    width : float
        The section's size along z (m).
    height : float
        The section's size along the in-plane normal (m).
    colour : array_like, shape (n,), optional
        The colour field; it becomes the point array "colour", constant over each section.

    Returns
    -------
    pyvista.StructuredGrid
        A grid of dimensions (n, 2, 2): along the beam, across the height, through the width.
    """
    pv = _pyvista()
    _, normal = section_frames(centreline)
    across = np.array([-0.5, 0.5]) * height
    through = np.array([-0.5, 0.5]) * width
    # axes: along the beam, across the height, through the width
    xy = centreline[:, None, None, :] + across[None, :, None, None] * normal[:, None, None, :]
    xy = np.broadcast_to(xy, (len(centreline), 2, 2, 2))
    z = np.broadcast_to(through[None, None, :], (len(centreline), 2, 2))
    grid = pv.StructuredGrid(xy[..., 0], xy[..., 1], z)
    if colour is not None:
        grid.point_data["colour"] = np.broadcast_to(np.asarray(colour, float)[:, None, None],
                                                    (len(centreline), 2, 2)).ravel(order="F")
    return grid


# ----------------------------------------------------------------------------------------------- rendering

def _pyvista():
    # Without a display VTK first tries X and fails noisily; EGL renders off-screen directly.
    os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")
    import pyvista
    return pyvista


def _font_file() -> str:
    # VTK's built-in fonts lack "|" (as in |eps_p|); matplotlib always ships DejaVu Sans.
    from matplotlib import font_manager
    return font_manager.findfont("DejaVu Sans")


def _vtk_text_renderer():
    from vtkmodules.vtkRenderingCore import vtkTextRenderer
    return vtkTextRenderer.GetInstance()


def _camera_basis(view, up_hint):
    """Unit vectors (toward the camera, up, right) of a camera looking along -view, up as near up_hint as it goes."""
    toward = np.asarray(view, float) / np.linalg.norm(view)
    up = np.asarray(up_hint, float) - np.dot(up_hint, toward) * toward
    up /= np.linalg.norm(up)
    return toward, up, np.cross(up, toward)


def _fit_parallel_camera(renderer, points, *, view, up_hint, aspect, margin, top_reserve=0.0):
    """Parallel projection along -view showing every point with `margin` (fraction) to spare, leaving the top
    `top_reserve` fraction of the viewport free for text."""
    toward, up, right = _camera_basis(view, up_hint)
    across, upward, depth = points @ right, points @ up, points @ toward
    half_height = max(np.ptp(upward) / 2, np.ptp(across) / 2 / aspect, 1e-9) * (1 + margin) / (1 - top_reserve)
    focal = ((across.max() + across.min()) / 2 * right
             + ((upward.max() + upward.min()) / 2 + top_reserve * half_height) * up + depth.mean() * toward)
    camera = renderer.camera
    camera.parallel_projection = True
    camera.focal_point = focal
    camera.position = focal + 10 * (np.ptp(depth) + 2 * half_height) * toward
    camera.up = up
    camera.parallel_scale = half_height
    renderer.reset_camera_clipping_range()


def _zoom_site(shapes):
    """(beam index, x) where the colour field peaks; where the deflection from the chord (relative to the beam
    length) peaks if the field is uniform, as in an elastic picture; the first beam's midspan if all are
    straight too."""
    if max(s.colour.max() for s in shapes) > min(s.colour.min() for s in shapes):
        k = int(np.argmax([s.colour.max() for s in shapes]))
        return k, shapes[k].x_ref[np.argmax(shapes[k].colour)]
    relative = [deflection_from_chord(s) / (s.x_ref[-1] - s.x_ref[0]) for s in shapes]
    k = int(np.argmax([r.max() for r in relative]))
    if relative[k].max() <= STRAIGHT_BELOW:
        return 0, 0.5 * (shapes[0].x_ref[0] + shapes[0].x_ref[-1])
    return k, shapes[k].x_ref[np.argmax(relative[k])]


def _zoom_range(shape: BeamShape, x_centre: float, length: float) -> tuple[int, int]:
    """First and last point index of the piece of `length` centred (as far as the beam allows) on x_centre."""
    x = shape.x_ref
    start = np.clip(x_centre - length / 2, x[0], max(x[-1] - length, x[0]))
    first = int(np.searchsorted(x, start, side="right")) - 1
    last = int(np.searchsorted(x, start + length, side="left"))
    first, last = max(first, 0), min(last, len(x) - 1)
    return first, max(last, first + 1)


def _add_ground_pin(plotter, pin, size, behind, colour):
    pv = _pyvista()
    at = np.array([pin[0], pin[1], behind])
    plotter.add_mesh(pv.Triangle([at, at + [-size, -1.6 * size, 0], at + [size, -1.6 * size, 0]]), color=colour,
                     ambient=1.0, diffuse=0.0)
    plotter.add_mesh(pv.Line(at + [-1.7 * size, -1.6 * size, 0], at + [1.7 * size, -1.6 * size, 0]), color=colour,
                     line_width=2)
    hatch_x = np.linspace(-1.5, 1.5, 7) * size
    hatch = np.concatenate([np.column_stack([hatch_x, np.full(7, -1.6 * size), np.zeros(7)]),
                            np.column_stack([hatch_x - 0.4 * size, np.full(7, -2.1 * size), np.zeros(7)])]) + at
    plotter.add_mesh(pv.line_segments_from_points(hatch[np.ravel(np.column_stack([np.arange(7), np.arange(7) + 7]))]),
                     color=colour, line_width=1)
    _add_hinge(plotter, at, 0.45 * size, -0.5 * behind, colour)
    return np.array([at + [-1.7 * size, -2.1 * size, 0], at + [1.7 * size, 0.45 * size, 0]])


def _add_hinge(plotter, at, radius, raise_by, colour):
    """A hinge symbol: a disc of `radius` with a white centre, `raise_by` above `at` along z."""
    pv = _pyvista()
    flat = dict(ambient=1.0, diffuse=0.0, specular=0.0)
    plotter.add_mesh(pv.Disc(center=at + [0, 0, raise_by], inner=0.0, outer=radius, c_res=32), color=colour, **flat)
    plotter.add_mesh(pv.Disc(center=at + [0, 0, 1.5 * raise_by], inner=0.0, outer=0.5 * radius, c_res=32),
                     color="white", **flat)


def _add_gravity_arrow(plotter, tail, length, colour, font):
    pv = _pyvista()
    plotter.add_mesh(pv.Arrow(start=tail, direction=(0, -1, 0), scale=length, tip_length=0.3, tip_radius=0.08,
                              shaft_radius=0.025), color=colour, ambient=0.6)
    plotter.add_point_labels(tail[None] + [0.12 * length, -0.45 * length, 0], ["g"], font_size=15, bold=False,
                             font_file=font, show_points=False, shape=None, text_color=colour,
                             always_visible=True)
    return np.array([tail + [0.35 * length, 0, 0], tail - [0.1 * length, length, 0]])


def render_beams(shapes, *, magnification: float, title: str, colour_label: str = "|eps_p|",
                 colour_range: tuple[float, float] | None = None, size: tuple[int, int] = (800, 500),
                 ground_pin=(0.0, 0.0), gravity: bool = True, zoom_at: tuple[int, float] | None = None,
                 zoom_length: float | None = None, points_per_beam: int = 301) -> bytes:
    """A PNG picture of the beams at one instant, rendered off-screen.

    Layout: the whole system on the left, the close-up piece top right (outlined by a blue square in the
    main view), the colour scale bottom right.

    Parameters
    ----------
    shapes : list of BeamShape
        Every beam, in the scene's order (beam i+1 in captions unless labelled).
    magnification : float
        Factor on the deformation from each chord (see choose_magnification); printed with the title.
    title : str
        The picture's title.
    colour_label : str, optional
        Title of the colour scale.
    colour_range : (float, float), optional
        (low, high) of the colour scale, shared by pictures that pass the same one. None: from 0 (or the
        field's minimum, if negative) to the field's maximum over all beams; a field zero everywhere
        (elastic) then gets (0, 1e-6), draws in the scale's grey and is noted as elastic.
    size : (int, int), optional
        (width, height) of the picture (pixels).
    ground_pin : (float, float) or None, optional
        (x, y) of the ground pin (m), drawn as a support symbol; None draws none.
    gravity : bool, optional
        Draw an arrow along -y marked g.
    zoom_at : (int, float), optional
        (beam index, x in m) where the close-up is cut; None: where the colour field peaks, or where the
        deflection peaks if the field is uniform.
    zoom_length : float, optional
        Length of the close-up piece along the beam (m); None: 15 section heights.
    points_per_beam : int, optional
        Centrelines are resampled (cubic spline) to this many points so that coarse meshes draw smooth.

    Returns
    -------
    bytes
        The PNG file.
    """
    pv = _pyvista()
    font = _font_file()
    ink, grey = "#1a1d21", "#4a5058"
    zoom_ink = "#2b6cb0"
    shapes = [refined(s, points_per_beam) for s in shapes]
    centrelines = [magnified_centreline(s, magnification) for s in shapes]
    solids = [swept_solid(c, s.width, s.height, s.colour) for c, s in zip(centrelines, shapes)]

    field_low = min(s.colour.min() for s in shapes)
    field_high = max(s.colour.max() for s in shapes)
    elastic = field_low == 0.0 and field_high == 0.0
    if colour_range is None:
        colour_range = (0.0, 1e-6) if elastic else (min(0.0, field_low), field_high)
    from matplotlib.colors import LinearSegmentedColormap
    mesh_style = dict(scalars="colour", cmap=LinearSegmentedColormap.from_list("strain", STRAIN_COLOURS),
                      clim=colour_range, show_scalar_bar=False, ambient=0.2, diffuse=0.85, specular=0.2,
                      specular_power=20, smooth_shading=False)

    drawn = np.vstack(centrelines)
    extent = max(np.ptp(drawn[:, 0]), np.ptp(drawn[:, 1]), max(s.x_ref[-1] - s.x_ref[0] for s in shapes))
    width_px, height_px = size
    # The main view takes the share of the width that the system's shape asks for (a hanging pendulum is
    # narrow, one at release is wide); the close-up gets the rest. 0.3 extent for pin and arrow beside it.
    system_aspect = (np.ptp(drawn[:, 0]) + 0.3 * extent) / (np.ptp(drawn[:, 1]) + 0.3 * extent)
    main_share = float(np.clip(1.1 * system_aspect * height_px / width_px, 0.42, 0.62))
    zoom_share = 0.74                         # of the right column's height
    plotter = pv.Plotter(off_screen=True, window_size=size, shape=(2, 2), border=True, border_width=1,
                         border_color="#c9cdd3", col_weights=[main_share, 1 - main_share],
                         row_weights=[zoom_share, 1 - zoom_share], groups=[(np.s_[:], 0)])
    # VTK hands any text with "|" or "$...$" to its MathText backend, which drops the bars of |eps_p|:
    # plain FreeType for the duration of this picture.
    text_renderer = _vtk_text_renderer()
    backend = text_renderer.GetDefaultBackend()
    text_renderer.SetDefaultBackend(1)      # vtkTextRenderer::FreeType
    try:
        # ---- main view: the whole system, seen square from +z so the drawn shape is undistorted
        plotter.subplot(0, 0)
        plotter.set_background("white")
        actor = None
        for solid in solids:
            actor = plotter.add_mesh(solid, **mesh_style)
        behind = -3 * max(s.width for s in shapes)    # symbols lie behind the beams
        fit = [np.column_stack([drawn, np.zeros(len(drawn))])]
        if ground_pin is not None:
            fit.append(_add_ground_pin(plotter, ground_pin, 0.03 * extent, behind, grey))
        beam_ends = np.array([c[-1] for c in centrelines])
        for c in centrelines[1:]:
            # a beam starting where another ends hangs from it by a hinge
            if np.min(np.linalg.norm(beam_ends - c[0], axis=1)) <= 1e-6 * extent:
                _add_hinge(plotter, np.append(c[0], 0.0), 0.3 * 0.03 * extent, -behind, grey)
        if gravity:
            right_edge, top = np.vstack(fit)[:, 0].max(), drawn[:, 1].max()
            fit.append(_add_gravity_arrow(plotter, np.array([right_edge + 0.1 * extent, top, 0.0]),
                                          0.15 * extent, grey, font))

        k, x_zoom = _zoom_site(shapes) if zoom_at is None else (int(zoom_at[0]), float(zoom_at[1]))
        site = shapes[k]
        first, last = _zoom_range(site, x_zoom, zoom_length if zoom_length is not None else 15 * site.height)
        piece_ends = centrelines[k][[first, last]]
        half = 0.5 * np.linalg.norm(piece_ends[1] - piece_ends[0]) + 0.012 * extent
        square = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1], [-1, -1]]) * half + piece_ends.mean(axis=0)
        plotter.add_mesh(pv.lines_from_points(np.column_stack([square, np.full(5, -behind)])), color=zoom_ink,
                         line_width=1.5)

        _fit_parallel_camera(plotter.renderer, np.vstack(fit), view=(0.0, 0.0, 1.0), up_hint=(0, 1, 0),
                             aspect=main_share * width_px / height_px, margin=0.06, top_reserve=0.14)
        plotter.add_text(f"{title}\ndeformation \u00d7 {magnification:g}", position="upper_left", font_size=12,
                         color=ink, font_file=font)
        if elastic:
            plotter.add_text("elastic: colour field zero everywhere", position="lower_left", font_size=8,
                             color=grey, font_file=font)

        # ---- close-up: the same solid cut out around the zoom site; seen from +z, turned toward the piece's
        # start and its +normal side, so the cut rectangle and two long faces show. The piece is laid along
        # the panel, its normal up, whatever its direction in the plane: every close-up reads alike.
        plotter.subplot(0, 1)
        plotter.set_background("#f4f5f7")
        piece = solids[k].extract_subset((first, last, 0, 1, 0, 1)).cast_to_unstructured_grid()
        plotter.add_mesh(piece, **mesh_style)
        plotter.add_mesh(piece.extract_feature_edges(feature_angle=45, boundary_edges=False, manifold_edges=False,
                                                     non_manifold_edges=False), color="#30343a", line_width=2)
        mid = (first + last) // 2
        tangent, normal = section_frames(centrelines[k])
        t3, n3 = np.append(tangent[mid], 0.0), np.append(normal[mid], 0.0)
        _fit_parallel_camera(plotter.renderer, piece.points, view=-0.5 * t3 + 0.35 * n3 + 0.8 * np.array([0, 0, 1]),
                             up_hint=n3, aspect=(1 - main_share) * width_px / (zoom_share * height_px),
                             margin=0.2, top_reserve=0.22)
        name = site.label or f"beam {k + 1}"
        plotter.add_text(f"close-up: {name}, x = {site.x_ref[first]:.3f}\u2013{site.x_ref[last]:.3f} m\n"
                         f"true section {site.width * 1e3:g} \u00d7 {site.height * 1e3:g} mm",
                         position="upper_left", font_size=10, color=zoom_ink, font_file=font)

        # ---- colour scale
        plotter.subplot(1, 1)
        plotter.set_background("white")
        bar = plotter.add_scalar_bar(title=colour_label, mapper=actor.mapper, vertical=False, n_labels=3,
                                     fmt="%.2g", position_x=0.1, position_y=0.22, width=0.8, height=0.5,
                                     color=ink, title_font_size=13, label_font_size=11)
        bar.SetTextPositionToPrecedeScalarBar()     # labels below the bar, apart from the title
        for text in (bar.GetTitleTextProperty(), bar.GetLabelTextProperty()):
            text.SetFontFamily(4)          # VTK_FONT_FILE
            text.SetFontFile(font)
        # supersampling keeps the one-pixel-wide beams of the main view continuous
        plotter.enable_anti_aliasing("ssaa")
        image = plotter.screenshot(None, return_img=True)
    finally:
        plotter.close()
        text_renderer.SetDefaultBackend(backend)

    from matplotlib.image import imsave
    buffer = io.BytesIO()
    imsave(buffer, image, format="png")
    return buffer.getvalue()


def offscreen_rendering_works() -> bool:
    """Whether pyvista can render an off-screen picture here (tried once per process).

    Returns
    -------
    bool
        True when an 8 x 8 picture of a cube renders to an image of that size.
    """
    global _OFFSCREEN
    if _OFFSCREEN is None:
        try:
            pv = _pyvista()
            plotter = pv.Plotter(off_screen=True, window_size=(8, 8))
            plotter.add_mesh(pv.Cube())
            image = plotter.screenshot(None, return_img=True)
            plotter.close()
            _OFFSCREEN = image is not None and image.shape[:2] == (8, 8)
        except Exception:
            _OFFSCREEN = False
    return _OFFSCREEN


_OFFSCREEN = None

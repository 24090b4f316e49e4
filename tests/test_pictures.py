import io
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import comparisons
from comparisons.report.pictures import (BeamShape, choose_magnification, magnified_centreline, refined,
                                  render_beams, swept_solid)

L, B, H = 1.0, 0.004, 0.004


def sine_beam(amplitude, n=21, length=L, width=B, height=H, colour=None, origin=(0.0, 0.0), angle=0.0):
    """Beam whose centreline is (x, amplitude sin(pi x / length)) in its own frame, placed at `origin` and
    turned by `angle`."""
    x = np.linspace(0.0, length, n)
    deflection = amplitude * np.sin(np.pi * x / length)
    c, s = np.cos(angle), np.sin(angle)
    position = np.asarray(origin) + np.column_stack([c * x - s * deflection, s * x + c * deflection])
    return BeamShape(x, position, np.zeros(n) if colour is None else colour(x), width, height)


# ------------------------------------------------------------------------------------------ geometry

@pytest.mark.parametrize("amplitude, expected", [
    (0.002, 50.0),     # 0.1 m / 2 mm = 50 exactly
    (0.003, 20.0),     # 33.3: 50 would draw 15 cm
    (0.0004, 200.0),   # 250 -> 200
    (0.07, 1.0),       # 1.43 -> 1
    (0.2, 1.0),        # already more than 10 %: never below 1
    (0.0, 1.0),        # straight
])
def test_magnification_is_the_largest_1_2_5_number_keeping_deflection_within_a_tenth(amplitude, expected):
    assert choose_magnification([sine_beam(amplitude)]) == expected


def test_magnification_is_set_by_the_most_deflected_beam_relative_to_its_length():
    # 2 mm on 1 m allows 50, 2 mm on 2 m allows 100, 1 mm on 1 m allows 100: the first decides
    shapes = [sine_beam(0.001), sine_beam(0.002, length=2.0), sine_beam(0.002, angle=1.0, origin=(1.0, 0.0))]
    assert choose_magnification(shapes) == 50.0
    assert choose_magnification(shapes, largest_fraction=0.05) == 20.0


def test_beam_along_x_is_drawn_at_x_and_magnified_deflection():
    m, a = 50.0, 0.002
    shape = sine_beam(a)
    x = shape.x_ref
    drawn = magnified_centreline(shape, m)
    np.testing.assert_allclose(drawn, np.column_stack([x, m * a * np.sin(np.pi * x)]), atol=1e-15)


def test_turned_beam_keeps_its_chord_and_magnifies_deflection_along_the_normal():
    m, a, angle, origin = 20.0, 0.003, np.radians(30.0), np.array([0.3, -0.2])
    shape = sine_beam(a, angle=angle, origin=origin)
    x = shape.x_ref
    drawn = magnified_centreline(shape, m)
    along = np.array([np.cos(angle), np.sin(angle)])
    normal = np.array([-np.sin(angle), np.cos(angle)])
    expected = origin + x[:, None] * along + (m * a * np.sin(np.pi * x))[:, None] * normal
    np.testing.assert_allclose(drawn, expected, atol=1e-14)
    np.testing.assert_allclose(drawn[[0, -1]], shape.position[[0, -1]], atol=1e-15)


def test_refined_centreline_reproduces_a_cubic_and_keeps_the_ends():
    x = np.linspace(0.0, L, 6)
    cubic = np.column_stack([x, 0.01 * x * (1 - x) * (2 - x)])
    shape = BeamShape(x, cubic, x ** 2, B, H)
    fine = refined(shape, 51)
    np.testing.assert_allclose(fine.position[:, 1], 0.01 * fine.x_ref * (1 - fine.x_ref) * (2 - fine.x_ref),
                               atol=1e-15)
    np.testing.assert_allclose(fine.position[[0, -1]], cubic[[0, -1]], atol=1e-15)
    assert refined(fine, 11) is fine


def test_straight_solid_is_the_box_of_the_section_swept_along_the_chord():
    pytest.importorskip("pyvista")
    width, height = 0.004, 0.006    # unequal so that each side must be where it belongs
    x = np.linspace(0.0, L, 11)
    along_x = swept_solid(np.column_stack([x, np.zeros_like(x)]), width, height, colour=x)
    np.testing.assert_allclose(along_x.bounds, [0, L, -height / 2, height / 2, -width / 2, width / 2], atol=1e-15)
    assert along_x.dimensions == (11, 2, 2) and along_x.n_cells == 10
    # the colour is constant over each section: every point carries its own section's x
    np.testing.assert_allclose(along_x.point_data["colour"], along_x.points[:, 0], atol=1e-15)
    hanging = swept_solid(np.column_stack([np.zeros_like(x), -x]), width, height)
    np.testing.assert_allclose(hanging.bounds, [-height / 2, height / 2, -L, 0, -width / 2, width / 2], atol=1e-15)


# ------------------------------------------------------------------------------------------ rendering

@pytest.fixture(scope="module")
def offscreen():
    # In a child process: where EGL is missing, VTK may abort the process rather than raise.
    probe = "from comparisons.report.pictures import offscreen_rendering_works as w; raise SystemExit(0 if w() else 1)"
    # the child imports the same package as this process
    root = str(Path(comparisons.__file__).resolve().parent.parent)
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(filter(None, [root, os.environ.get("PYTHONPATH")])))
    try:
        works = subprocess.run([sys.executable, "-c", probe], capture_output=True, timeout=120,
                               env=env).returncode == 0
    except subprocess.TimeoutExpired:
        works = False
    if not works:
        pytest.skip("pyvista cannot open an off-screen render window here (no EGL/OSMesa)")


def decoded(png: bytes) -> np.ndarray:
    from matplotlib.image import imread
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    return imread(io.BytesIO(png), format="png")


def distinct_colours(image: np.ndarray) -> int:
    return len(np.unique(np.round(image[..., :3] * 255).astype(np.uint8).reshape(-1, 3), axis=0))


def test_straight_elastic_beam_renders_to_a_png_of_the_requested_size(offscreen, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    png = render_beams([sine_beam(0.0)], magnification=1.0, title="straight, t = 0", size=(640, 400))
    image = decoded(png)
    assert image.shape[:2] == (400, 640)
    assert distinct_colours(image) > 20
    assert list(tmp_path.iterdir()) == []      # rendered in memory


def test_bent_plastic_beam_shows_its_strain_colours(offscreen):
    shape = sine_beam(0.002, n=41, colour=lambda x: 8e-4 * np.exp(-((x - 0.5) / 0.05) ** 2))
    png = render_beams([shape], magnification=choose_magnification([shape]), title="bent, t = 0.6 s",
                       colour_range=(0.0, 1e-3))
    image = decoded(png)[..., :3]
    assert image.shape[:2] == (500, 800)
    assert distinct_colours(image) > 20
    # the close-up (top right, above the colour scale) holds the strained piece: warm pixels, red well above
    # green and blue
    close_up = image[:350, 520:]
    warm = (close_up[..., 0] > close_up[..., 1] + 0.25) & (close_up[..., 0] > close_up[..., 2] + 0.1)
    assert warm.sum() > 500

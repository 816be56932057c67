"""Offline naming rules: footprint measurement, dimension and shape decisions, colour palette."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from probeplan.model import ObjectName, ProbeplanError
from probeplan.reasoner.perception.colors import Palette, default_palette, table_blend
from probeplan.reasoner.perception.naming import Measurements, dimension_and_shape, measure_footprint

RES = 0.001  # metres per raster cell


def raster(draw, size=(300, 300)) -> np.ndarray:
    m = np.zeros(size, np.uint8)
    draw(m)
    return m.astype(bool)


def rect(w_mm, h_mm, angle=0.0):
    def draw(m):
        box = cv2.boxPoints(((150, 150), (w_mm, h_mm), angle)).astype(np.int32)
        cv2.fillConvexPoly(m, box, 1)
    return draw


def circle(d_mm):
    return lambda m: cv2.circle(m, (150, 150), int(round(d_mm / 2)), 1, -1)


def polygon(n, d_mm, phase=0.0):
    def draw(m):
        a = phase + 2 * np.pi * np.arange(n) / n
        pts = np.column_stack([150 + d_mm / 2 * np.cos(a), 150 + d_mm / 2 * np.sin(a)])
        cv2.fillConvexPoly(m, np.round(pts).astype(np.int32), 1)
    return draw


def ring(d_mm, band_mm):
    def draw(m):
        cv2.circle(m, (150, 150), int(d_mm / 2), 1, -1)
        cv2.circle(m, (150, 150), int(d_mm / 2 - band_mm), 0, -1)
    return draw


def arc(radius_mm, width_mm):
    return lambda m: cv2.ellipse(m, (150, 220), (radius_mm, radius_mm), 0, 200, 340, 1, width_mm)


def name_of(draw, height, profile="flat") -> tuple[str, str]:
    fp = measure_footprint(raster(draw), RES, (0.0, 0.0))
    dim, shape = dimension_and_shape(Measurements(fp, height, profile))
    return dim.value, shape


def test_footprint_is_measured_in_metres_with_orientation():
    fp = measure_footprint(raster(rect(120, 40, angle=30)), RES, (0.5, -0.2))
    assert fp.length == pytest.approx(0.120, abs=0.003)
    assert fp.width == pytest.approx(0.040, abs=0.003)
    assert fp.thickness == pytest.approx(0.040, abs=0.003)
    assert fp.area == pytest.approx(0.120 * 0.040, rel=0.05)
    # the long side lies at 30° (or its opposite direction) in world coordinates
    assert min(abs(fp.orientation - np.radians(30)), abs(fp.orientation - np.radians(30) - np.pi)) < 0.05
    assert fp.centroid == pytest.approx((0.5 + 0.150, -0.2 + 0.150), abs=0.002)


@pytest.mark.parametrize("draw, outline", [
    (circle(80), "round"), (rect(90, 60), "rectangle"), (rect(70, 70, angle=20), "rectangle"),
    (polygon(3, 90), "triangle"), (polygon(6, 80), "polygon"), (polygon(5, 80), "polygon"),
    (ring(120, 15), "loop"),
])
def test_outline_classes(draw, outline):
    assert measure_footprint(raster(draw), RES, (0, 0)).outline_class == outline


def test_a_small_circle_is_still_round_and_a_hexagon_is_not():
    assert measure_footprint(raster(circle(40)), RES, (0, 0)).outline_class == "round"
    assert measure_footprint(raster(polygon(6, 40)), RES, (0, 0)).outline_class == "polygon"


@pytest.mark.parametrize("draw, height, expected", [
    (rect(250, 7), 0.007, ("1D", "line")),            # a cable
    (rect(250, 14, angle=60), 0.014, ("1D", "line")),  # a stick, turned
    (arc(100, 6), 0.006, ("1D", "line")),              # a curved wire: its length follows the curve
    (rect(210, 150), 0.0005, ("2D", "rectangle")),     # a sheet
    (circle(160), 0.001, ("2D", "circle")),            # a film disc
    (polygon(3, 120), 0.002, ("2D", "triangle")),
    (polygon(6, 120), 0.003, ("2D", "polygon")),
    (ring(150, 12), 0.005, ("2D", "loop")),            # a ring is a loop, not a line, however thin
    (rect(80, 55), 0.040, ("3D", "cuboid")),
    (rect(60, 60, angle=10), 0.062, ("3D", "cube")),
    (circle(70), 0.070, ("3D", "cylinder")),
    (circle(50), 0.110, ("3D", "cylinder")),
    (polygon(6, 80), 0.055, ("3D", "polyhedron")),     # a hexagonal prism
    (polygon(3, 80), 0.050, ("3D", "polyhedron")),     # a triangular prism
])
def test_dimension_and_shape_from_measurements(draw, height, expected):
    assert name_of(draw, height) == expected


def test_side_profile_decides_cones_pyramids_and_spheres():
    assert name_of(circle(80), 0.09, "tapered") == ("3D", "cone")
    assert name_of(rect(80, 80), 0.07, "tapered") == ("3D", "pyramid")
    assert name_of(circle(70), 0.07, "rounded") == ("3D", "sphere")
    # rounded on top but much taller than wide: not a sphere
    assert name_of(circle(50), 0.15, "rounded") == ("3D", "cylinder")
    assert name_of(polygon(6, 80), 0.055, "rounded") == ("3D", "polyhedron")


def test_a_thick_short_bar_is_3d_not_a_line():
    assert name_of(rect(100, 30), 0.030, ) == ("3D", "cuboid")   # only 3.3× longer than thick


def test_names_are_valid_object_names():
    for draw, h in [(rect(250, 7), 0.007), (ring(150, 12), 0.005), (polygon(6, 80), 0.05)]:
        dim, shape = name_of(draw, h)
        ObjectName.parse(f"red_{dim}_{shape}")


# -- colour ----------------------------------------------------------------------------------------

@pytest.mark.parametrize("rgb, name", [
    ((250, 250, 250), "white"), ((30, 30, 32), "black"), ((150, 152, 155), "gray"),
    ((255, 48, 39), "red"), ((35, 82, 255), "blue"), ((38, 189, 70), "green"), ((255, 255, 42), "yellow"),
    ((147, 93, 45), "brown"), ((255, 236, 167), "beige"), ((240, 130, 20), "orange"), ((120, 50, 160), "purple"),
])
def test_palette_names_colours(rgb, name):
    assert default_palette().nearest(rgb)[0] == name


def test_transparent_means_the_table_shows_through():
    rng = np.random.default_rng(0)
    table = np.clip(np.array([190, 45, 185]) + rng.normal(0, 6, (400, 3)), 0, 255)   # the table, shaded
    film = 0.45 * table + 140                                                         # seen through a light film
    opaque_pink = np.tile([235, 130, 170], (400, 1)) + rng.normal(0, 3, (400, 3))
    pal = default_palette()
    assert pal.classify(film.mean(0), table_blend(film, table)) == "transparent"
    assert pal.classify(opaque_pink.mean(0), table_blend(opaque_pink, table)) != "transparent"
    white = np.full((400, 3), 250.0)
    assert pal.classify(white.mean(0), table_blend(white, table)) == "white"


def test_palette_file_errors_name_the_problem(tmp_path):
    bad = tmp_path / "palette.yaml"
    bad.write_text("colors: {Red: [[255, 0, 0]]}\ntransparent: {min_table_share: 0.2, max_table_share: 0.9, max_residual: 0.2}\n")
    with pytest.raises(ProbeplanError, match="lower-case"):
        Palette.load(bad)
    bad.write_text("colors: {red: [[255, 0]]}\ntransparent: {min_table_share: 0.2, max_table_share: 0.9, max_residual: 0.2}\n")
    with pytest.raises(ProbeplanError, match="3 values"):
        Palette.load(bad)
    bad.write_text("colors: {red: [[255, 0, 0]]}\n")
    with pytest.raises(ProbeplanError, match="malformed palette"):
        Palette.load(bad)


def test_custom_palette_is_used(tmp_path):
    p = tmp_path / "palette.yaml"
    p.write_text("colors: {crimson: [[200, 0, 30]], snow: [[250, 250, 250]]}\n"
                 "transparent: {min_table_share: 0.2, max_table_share: 0.95, max_residual: 0.2}\n")
    pal = Palette.load(p)
    assert pal.nearest((210, 20, 40))[0] == "crimson"
    assert set(pal.colour_names) == {"crimson", "snow", "transparent"}

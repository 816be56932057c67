"""The tunable numbers of perception, each with the reason for its value."""

from __future__ import annotations

from dataclasses import dataclass

from .segment import SegmentParams


@dataclass(frozen=True)
class PerceptionParams:
    segment: SegmentParams = SegmentParams()
    min_area: float = 0.5e-4          # m²: smaller regions of the top view are not objects
    min_thickness_px: float = 1.5     # thinner regions are edges of shadows or of the table, not objects
    max_glint_hole: float = 4e-4      # m²: holes up to this size in a top-view region are glints, not holes
    grid_res: float = 0.001           # m per cell of the footprint rasters
    h_max: float = 0.40               # m: the tallest object looked for
    min_profile_height: float = 0.004  # m: objects whose flat fit is lower are taken as flat (sheets, rods)
    flat_top_uniformity: float = 0.85  # a top this evenly lit seen from above is flat …
    flat_top_margin: float = 0.03     # … and another solid must match the side view this much better to win
    profile_margin: float = 0.01      # otherwise a flat solid must match this much better to win
    max_profile_aspect: float = 2.5   # footprints longer than this × their width are not cones, pyramids or spheres

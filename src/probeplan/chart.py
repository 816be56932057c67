"""A small line chart drawn with Pillow: stacked panels sharing a time axis, shaded spans, dashed levels.

The probe media need one kind of figure (a few curves over time, the motion phases shaded) for every probe
of every run, so it is drawn here directly rather than through a plotting library the main install would
have to carry. The benchmarks' figures, which need bars, error bars and hatching, use matplotlib.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Sequence

from PIL import Image, ImageDraw, ImageFont


def font(size: int) -> ImageFont.ImageFont | ImageFont.FreeTypeFont:
    try:
        return ImageFont.load_default(size=size)
    except TypeError:                               # Pillow without sized default fonts
        return ImageFont.load_default()


def _rgb(colour: str) -> tuple[int, int, int]:
    c = colour.lstrip("#")
    return int(c[0:2], 16), int(c[2:4], 16), int(c[4:6], 16)


def nice_ticks(lo: float, hi: float, count: int = 5) -> list[float]:
    """Round tick values covering [lo, hi], about ``count`` of them (steps of 1, 2 or 5 times a power of ten)."""
    if not math.isfinite(lo) or not math.isfinite(hi):
        return []
    if hi <= lo:
        hi = lo + 1.0
    raw = (hi - lo) / max(count, 1)
    power = 10 ** math.floor(math.log10(raw))
    step = next(m * power for m in (1, 2, 5, 10) if m * power >= raw)
    first = math.ceil(lo / step - 1e-9) * step
    ticks = []
    v = first
    while v <= hi + 1e-9 * step:
        ticks.append(round(v, 10))
        v += step
    return ticks


def _label(v: float) -> str:
    return f"{v:.0f}" if abs(v - round(v)) < 1e-9 else f"{v:g}"


@dataclass
class Line:
    y: Sequence[float]
    colour: str
    label: str = ""
    width: int = 2


@dataclass
class Level:
    """A horizontal line across a panel, dotted or dashed."""

    value: float
    colour: str
    label: str = ""
    dash: int = 6


@dataclass
class Panel:
    ylabel: str
    lines: list[Line] = field(default_factory=list)
    levels: list[Level] = field(default_factory=list)
    ylim: tuple[float | None, float | None] = (None, None)
    legend: bool = False


def _limits(panel: Panel) -> tuple[float, float]:
    values = [float(v) for line in panel.lines for v in line.y if math.isfinite(float(v))]
    values += [lv.value for lv in panel.levels if math.isfinite(lv.value)]
    lo = min(values) if values else 0.0
    hi = max(values) if values else 1.0
    pad = (hi - lo) * 0.05 or 1.0
    lo, hi = lo - pad, hi + pad
    if panel.ylim[0] is not None:
        lo = panel.ylim[0]
    if panel.ylim[1] is not None:
        hi = panel.ylim[1]
    return (lo, hi) if hi > lo else (lo, lo + 1.0)


def draw_chart(t: Sequence[float], panels: Sequence[Panel], *, spans: Sequence[tuple[str, float, float, str]] = (),
               span_labels: Sequence[str] = (), title: str = "", xlabel: str = "time (s)",
               size: tuple[int, int] = (700, 420)) -> Image.Image:
    """Panels stacked top to bottom over the shared x values ``t``.

    ``spans`` are ``(name, start, end, colour)`` bands shaded behind every panel; the names listed in
    ``span_labels`` are written above the top panel.
    """
    width, height = size
    img = Image.new("RGB", size, (255, 255, 255))
    draw = ImageDraw.Draw(img)
    small, normal = font(11), font(13)
    left, right = 62, 12
    top = 34 if title else 22
    bottom = 38
    gap = 14
    n = max(len(panels), 1)
    panel_h = (height - top - bottom - gap * (n - 1)) / n
    x_lo, x_hi = (float(t[0]), float(t[-1])) if len(t) else (0.0, 1.0)
    if x_hi <= x_lo:
        x_hi = x_lo + 1.0

    def sx(v: float) -> float:
        return left + (v - x_lo) / (x_hi - x_lo) * (width - left - right)

    if title:
        tw = draw.textlength(title, font=normal)
        draw.text(((width - tw) / 2, 4), title, fill=(0, 0, 0), font=normal)
    x_ticks = nice_ticks(x_lo, x_hi, 6)
    for k, panel in enumerate(panels):
        y0 = top + k * (panel_h + gap)
        y1 = y0 + panel_h
        lo, hi = _limits(panel)

        def sy(v: float, lo: float = lo, hi: float = hi, y0: float = y0, y1: float = y1) -> float:
            return y1 - (min(max(v, lo), hi) - lo) / (hi - lo) * (y1 - y0)

        for _name, a, b, colour in spans:
            draw.rectangle([sx(a), y0, max(sx(b), sx(a) + 1), y1], fill=_rgb(colour))
        for v in nice_ticks(lo, hi, 4):
            yy = sy(v)
            draw.line([(left, yy), (width - right, yy)], fill=(215, 215, 215), width=1)
            lab = _label(v)
            draw.text((left - 6 - draw.textlength(lab, font=small), yy - 6), lab, fill=(60, 60, 60), font=small)
        for v in x_ticks:
            xx = sx(v)
            draw.line([(xx, y0), (xx, y1)], fill=(225, 225, 225), width=1)
        for level in panel.levels:
            if not math.isfinite(level.value) or not lo <= level.value <= hi:
                continue
            yy = sy(level.value)
            x = float(left)
            while x < width - right:
                draw.line([(x, yy), (min(x + level.dash, width - right), yy)], fill=_rgb(level.colour), width=1)
                x += 2 * level.dash
        for line in panel.lines:
            points = [(sx(float(a)), sy(float(b))) for a, b in zip(t, line.y) if math.isfinite(float(b))]
            if len(points) > 1:
                draw.line(points, fill=_rgb(line.colour), width=line.width, joint="curve")
        draw.rectangle([left, y0, width - right, y1], outline=(90, 90, 90), width=1)
        # the axis name, written upward beside the panel
        label = Image.new("RGBA", (int(draw.textlength(panel.ylabel, font=small)) + 4, 14), (255, 255, 255, 0))
        ImageDraw.Draw(label).text((2, 0), panel.ylabel, fill=(0, 0, 0), font=small)
        label = label.rotate(90, expand=True)
        img.paste(label, (4, int((y0 + y1) / 2 - label.size[1] / 2)), label)
        if panel.legend:
            entries = [(ln.label, ln.colour, 0) for ln in panel.lines if ln.label]
            entries += [(lv.label, lv.colour, lv.dash) for lv in panel.levels if lv.label]
            if entries:
                box_w = 30 + max(int(draw.textlength(e[0], font=small)) for e in entries)
                bx1, by0 = width - right - 6, y0 + 6
                bx0 = bx1 - box_w
                draw.rectangle([bx0, by0, bx1, by0 + 14 * len(entries) + 6], fill=(255, 255, 255),
                               outline=(170, 170, 170))
                for i, (text, colour, dash) in enumerate(entries):
                    yy = by0 + 10 + 14 * i
                    if dash:
                        draw.line([(bx0 + 5, yy), (bx0 + 11, yy)], fill=_rgb(colour), width=1)
                        draw.line([(bx0 + 17, yy), (bx0 + 23, yy)], fill=_rgb(colour), width=1)
                    else:
                        draw.line([(bx0 + 5, yy), (bx0 + 23, yy)], fill=_rgb(colour), width=2)
                    draw.text((bx0 + 27, yy - 6), text, fill=(0, 0, 0), font=small)
        if k == 0:
            for name, a, b, _colour in spans:
                if name in span_labels:
                    tw = draw.textlength(name, font=small)
                    draw.text(((sx(a) + sx(b)) / 2 - tw / 2, y0 - 13), name, fill=(0, 0, 0), font=small)
        if k == len(panels) - 1:
            for v in x_ticks:
                lab = _label(v)
                draw.text((sx(v) - draw.textlength(lab, font=small) / 2, y1 + 4), lab, fill=(60, 60, 60), font=small)
            tw = draw.textlength(xlabel, font=small)
            draw.text(((left + width - right) / 2 - tw / 2, y1 + 19), xlabel, fill=(0, 0, 0), font=small)
    return img

"""The browser check itself: it sees a broken image and content that does not fit (so a clean report means
something), and a report built from a run's JSON passes it with its long lines and many plan steps."""

from __future__ import annotations

import base64

from probeplan.report.browser import check_page, screenshot

PNG_1PX = base64.b64encode(bytes.fromhex(
    "89504e470d0a1a0a0000000d4948445200000001000000010806000000"
    "1f15c4890000000d49444154789c6360f8cfc0f01f0005000201e5273fc50000000049454e44ae426082")).decode()


def test_the_check_sees_broken_images_and_content_that_does_not_fit(tmp_path):
    page = tmp_path / "page.html"
    page.write_text(
        "<!DOCTYPE html><html><body>"
        f'<img alt="good" src="data:image/png;base64,{PNG_1PX}">'
        '<img alt="broken" src="data:image/png;base64,AAAA">'
        '<div style="width:120px;overflow:hidden;white-space:nowrap">a line far too long for its box, cut off</div>'
        '<pre style="overflow:auto;width:120px">a long code line that scrolls, which is fine</pre>'
        "</body></html>")
    result = check_page(page, width=800)
    loaded = {i["alt"]: i["loaded"] for i in result["images"]}
    assert loaded == {"good": True, "broken": False}
    assert [o["problem"] for o in result["overflowing"]] == ["content wider than its box"]
    assert "far too long" in result["overflowing"][0]["text"]


def test_a_long_report_fits_the_page_and_every_image_loads(tmp_path):
    from test_report import _run

    from probeplan.report import write_reports

    run = _run(tmp_path)
    run["plan"] = [f"pick red_3D_cuboid_{k}" for k in range(1, 60)]        # a long plan
    run["plan_length"] = len(run["plan"])
    run["validation"]["output"] = ["x" * 400]                              # a very long line of output
    run["warnings"].append("w" * 300)                                      # and a long unbreakable warning
    paths = write_reports(run, tmp_path)
    for width in (1280, 760):
        result = check_page(paths["report_html"], width=width)
        assert result["images"] and all(i["loaded"] for i in result["images"]), result["images"]
        assert result["overflowing"] == [], result["overflowing"][:5]
        assert result["document"] <= result["page"]
    png = screenshot(paths["report_html"], tmp_path / "shot.png", width=1000, height=700)
    from PIL import Image

    with Image.open(png) as img:
        assert img.size == (1000, 700)

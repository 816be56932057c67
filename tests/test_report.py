"""The run report: content from the run JSON, Markdown with image links, one self-contained HTML page."""

from __future__ import annotations

import base64
import re
from pathlib import Path

import numpy as np
import pytest

from probeplan.report import write_reports
from probeplan.report.blocks import Code, Details, Figure, Figures, Heading, Para, Table, to_html, to_markdown
from probeplan.images import save_png


def _png(path: Path, value: int) -> str:
    img = np.full((6, 8, 3), value, np.uint8)
    return str(save_png(path, img))


def _run(out: Path, *, success: bool = True, replans: int = 0) -> dict:
    views = {k: _png(out / "views" / f"{k}.png", i * 20) for i, k in enumerate(
        ["top", "side", "background_top", "background_side", "annotated_top", "annotated_side"])}
    probe = {ph: {v: _png(out / "probes" / "gray_1D_line" / f"{ph}_{v}.png", 100 + j) for v in ("top", "side")}
             for j, ph in enumerate(("before", "during", "after"))}
    plan_dir = out / "plan"
    plan_dir.mkdir(parents=True)
    (plan_dir / "plan.py").write_text("class Action:\n    pass\n# Object Initial State\nobject0 = 1\n"
                                      'if __name__ == "__main__":\n    print("<done>")\n')
    (plan_dir / "domain.py").write_text("class Object:\n    pass\n")
    (plan_dir / "goal.md").write_text("| Index | Name | Packed |\n|---|---|---|\n| 0 | gray_1D_line | True |\n"
                                      "| 1 | red_3D_cuboid | True |\n")
    (plan_dir / "domain.pddl").write_text("(define (domain packing) (:action pick))")
    (plan_dir / "problem.pddl").write_text("(define (problem p))")
    files = dict(views, script=str(plan_dir / "plan.py"), domain_python=str(plan_dir / "domain.py"),
                 goal=str(plan_dir / "goal.md"), domain_pddl=str(plan_dir / "domain.pddl"),
                 problem_pddl=str(plan_dir / "problem.pddl"))
    rounds = [{"round": i, "success": i == replans and success, "case": None if (i == replans and success) else "I",
               "plan_length": 4, "semantic_errors": [] if i == replans else ["Cannot place red_3D_cuboid"],
               "syntax_error": None, "runtime_error": None, "blocked": None} for i in range(replans + 1)]
    for r in rounds:
        (plan_dir / f"round_{r['round']}.py").write_text(f"# round {r['round']}\n")
        files[f"round_{r['round']}"] = str(plan_dir / f"round_{r['round']}.py")
    return {
        "format": "probeplan-run/1", "success": success, "out": str(out),
        "scene": {"name": "s", "source": "a <test> scene", "instruction": "Pack all the objects.", "seed": 2,
                  "objects_laid_out": 2},
        "stages": {"naming": "offline", "probing": "measured", "domain": "offline", "planner": "fast-downward",
                   "llm": "offline"},
        "kb": str(out / "kb.sqlite"),
        "objects": [
            {"name": "gray_1D_line", "properties": ["is_plastic"], "source": "probed", "provenance": "probed",
             "evidence": {"method": "measured", "action": "bend", "images": probe, "sensing": str(out / "s.csv"),
                          "sensing_summary": {"peak_force_n": 3.5},
                          "prober": {"features": {"change_during": 0.41, "residual": 0.9},
                                     "thresholds": {"change_during": 0.1, "residual": 0.5}}}},
            {"name": "red_3D_cuboid", "properties": ["is_rigid"], "source": "kb", "provenance": "manual",
             "evidence": {"said": "someone"}},
        ],
        "probed": 1, "known": 1, "naming": {},
        "detections": [{"index": 1, "name": "gray_1D_line", "dimension": "1D", "shape": "line", "color": "gray",
                        "position": [0.1, 0.2], "extent": [0.3, 0.01], "height": 0.004}],
        "constraints": [5], "planner": "fast-downward",
        "plan": ["pick red_3D_cuboid", "place red_3D_cuboid", "pick gray_1D_line", "place gray_1D_line"],
        "plan_length": 4, "optimal_length": 4,
        "validation": {"success": success, "case": None if success else "I", "goal_reached": success,
                       "semantic_errors": [] if success else ["Cannot bend gray_1D_line: it is plastic"],
                       "unreached": [] if success else ["gray_1D_line"], "syntax_error": None, "runtime_error": None,
                       "blocked": None, "timed_out": False, "output": ["pick red_3D_cuboid", "<script>x</script>"]},
        "replans": replans, "rounds": rounds,
        "timings": {"setup": 0.5, "probe": 2.0, "plan": 0.3, "total": 3.0},
        "llm_calls": 0, "llm": {"backend": "offline", "calls": 0, "tokens_in": 0, "tokens_out": 0, "by_stage": {}},
        "warnings": ["constraint 2 dropped: no compressible object in the instance"],
        "files": files,
    }


def test_html_report_inlines_every_image_and_escapes_text(tmp_path):
    run = _run(tmp_path)
    paths = write_reports(run, tmp_path)
    html = paths["report_html"].read_text()
    srcs = re.findall(r'src="([^"]*)"', html)
    assert all(s.startswith("data:image/png;base64,") for s in srcs)
    # 2 annotated + 4 raw/background views + 3 side and 3 top probe images
    assert len(srcs) == 12
    during_side = Path(run["objects"][0]["evidence"]["images"]["during"]["side"]).read_bytes()
    assert base64.b64encode(during_side).decode() in html
    assert "<script>" not in html and "&lt;script&gt;x&lt;/script&gt;" in html
    assert "a &lt;test&gt; scene" in html
    assert "The plan was found and validated: 4 steps" in html and "with no replanning" in html
    assert "change during" in html and "0.41" in html and "peak force (N)" in html
    assert "knowledge base (manual)" in html and "probed in this run" in html
    assert "constraint 2 dropped" in html
    assert "(:action pick)" in html and "class Object" in html


def test_markdown_report_links_images_relative_to_itself(tmp_path):
    write_reports(_run(tmp_path), tmp_path)
    md = (tmp_path / "report.md").read_text()
    links = re.findall(r"!\[[^\]]*\]\(([^)]+)\)", md)
    assert "probes/gray_1D_line/during_side.png" in links and "views/annotated_top.png" in links
    assert all(not Path(l).is_absolute() and (tmp_path / l).is_file() for l in links)
    assert "| gray_1D_line | plastic | probed in this run |" in md
    assert md.count("```") % 2 == 0


def test_a_failed_run_says_why_and_shows_the_replanning_rounds(tmp_path):
    run = _run(tmp_path, success=False, replans=2)
    write_reports(run, tmp_path)
    html = (tmp_path / "report.html").read_text()
    assert "No valid plan after 2 replanning rounds: Cannot bend gray_1D_line: it is plastic" in html
    assert "Not valid." in html and "goal not reached: gray_1D_line" in html
    assert html.count("round 0 script") == 1 and "round 2 script" in html
    assert "Cannot place red_3D_cuboid" in html


def test_missing_images_are_said_to_be_missing(tmp_path):
    run = _run(tmp_path)
    Path(run["files"]["annotated_top"]).unlink()
    write_reports(run, tmp_path)
    assert "image not available" in (tmp_path / "report.html").read_text()
    assert "top view, annotated: image not available" in (tmp_path / "report.md").read_text()


def test_blocks_render_in_both_formats(tmp_path):
    img = _png(tmp_path / "a.png", 7)
    blocks = [Heading(2, "Title", "t"), Para("ok `code`", "ok"), Table(["a", "b|c"], [["1", "x|y"]]),
              Figures([Figure(img, "one")]), Code("print('```')", "python"), Details("more", [Para("inside")])]
    md = to_markdown(blocks, tmp_path)
    assert "## Title" in md and "> ✅ ok `code`" in md and "| a | b\\|c |" in md and "![one](a.png)" in md
    assert "````python" in md and "<details><summary>more</summary>" in md
    html = to_html(blocks, "T")
    assert '<h2 id="t">Title</h2>' in html and "<code>code</code>" in html and "<details>" in html
    assert html.startswith("<!DOCTYPE html>") and "<style>" in html


def test_an_unwritable_report_directory_is_a_clear_error(tmp_path):
    from probeplan.model import ProbeplanError

    run = _run(tmp_path)
    with pytest.raises(ProbeplanError, match="cannot write the report"):
        write_reports(run, tmp_path / "no" / "such" / "dir")


def test_only_the_runs_own_png_images_are_inlined(tmp_path, capsys):
    run = _run(tmp_path)
    outside = tmp_path.parent / f"{tmp_path.name}-outside.png"
    _png(outside, 3)
    fake = tmp_path / "views" / "fake.png"
    fake.write_text("root:x:0:0:root:/root:/bin/bash\n")
    link = tmp_path / "views" / "link.png"
    link.symlink_to("/etc/passwd")
    evidence = run["objects"][0]["evidence"]["images"]
    evidence["before"]["side"] = "/etc/passwd"
    evidence["before"]["top"] = str(outside)
    evidence["after"]["side"] = str(fake)
    evidence["after"]["top"] = str(link)
    warnings: list[str] = []
    write_reports(run, tmp_path, warnings)
    html = (tmp_path / "report.html").read_text()
    md = (tmp_path / "report.md").read_text()
    assert base64.b64encode(b"root:x:0:0").decode()[:8] not in html and "cm9vdDp4" not in html
    assert base64.b64encode(outside.read_bytes()).decode() not in html
    assert "](/etc/passwd)" not in md and "fake.png)" not in md and "link.png)" not in md
    assert any("/etc/passwd: outside" in w for w in warnings) and any("not a PNG" in w for w in warnings)
    assert any(str(outside) in w for w in warnings) and "probeplan: warning: report" in capsys.readouterr().err
    # the run's own images still are inlined
    assert base64.b64encode(Path(evidence["during"]["side"]).read_bytes()).decode() in html


def test_markdown_escapes_fences_names_and_html(tmp_path):
    answer = "text\n````\n<script>alert(1)</script>\n```` and ````` more"
    blocks = [Para("scene <b>bold</b> [x](javascript:alert(1)) & `keep <code>`"), Code(answer, "py<x>"),
              Table(["<i>h</i>"], [["<img src=x onerror=alert(1)>"]])]
    md = to_markdown(blocks, tmp_path)
    assert "<b>" not in md and "&lt;b&gt;bold&lt;/b&gt;" in md and "\\[x\\]" in md and "&amp;" in md
    assert "`keep <code>`" in md and "<img" not in md and "<i>" not in md
    fence = "``````"          # longer than the five backticks inside
    assert md.count(fence + "py") == 1 and f"\n{fence}" in md and "py<x>" not in md


def test_a_symlink_in_place_of_the_report_is_replaced_not_written_through(tmp_path):
    target = tmp_path.parent / f"{tmp_path.name}-victim.txt"
    target.write_text("keep me")
    (tmp_path / "report.html").symlink_to(target)
    (tmp_path / "report.md").symlink_to(target)
    write_reports(_run(tmp_path), tmp_path)
    assert target.read_text() == "keep me"
    assert not (tmp_path / "report.html").is_symlink() and "<!DOCTYPE html>" in (tmp_path / "report.html").read_text()

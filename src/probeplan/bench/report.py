"""The Markdown report: for each benchmark our tables beside the paper's, and what produced them."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from .benchmark import Table
from .paper import paper_results

if TYPE_CHECKING:
    from .sweep import SweepResult


def fmt(value: Any) -> str:
    if value is None:
        return "–"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        return f"{value:.2f}"
    return str(value).replace("|", "\\|")


def markdown_table(table: Table) -> str:
    lines = [f"### {table.title}", ""]
    lines.append("| " + " | ".join(table.columns) + " |")
    lines.append("|" + "|".join("---" for _ in table.columns) + "|")
    for row in table.rows:
        lines.append("| " + " | ".join(fmt(c) for c in row) + " |")
    if table.note:
        lines += ["", table.note]
    return "\n".join(lines) + "\n"


def targets_table(targets: list[dict]) -> Table:
    """The benchmarks' targets, each with what was measured and whether it was met."""
    return Table("Targets", ["target", "measured", "met"], [[t["target"], t["measured"], t["met"]] for t in targets])


def provenance(result: "SweepResult") -> str:
    env, o = result.environment, result.options
    ex = env.get("executor", {})
    lines = [
        f"- Command: `{result.command or '(called from Python)'}`",
        f"- Seed: {o.seed} · trials per case (T): {o.trials} · language model: `{o.llm}` "
        f"(model: {env.get('model')})",
        f"- Versions: probeplan {env.get('probeplan')}"
        + (f" (commit {env['git_commit']})" if env.get("git_commit") else "")
        + f", Python {env.get('python')}, MuJoCo {env.get('mujoco')}, NumPy {env.get('numpy')}, "
          f"unified-planning {env.get('unified-planning')}"
        + (f", Ray {env['ray']}" if env.get("ray") else ""),
        f"- Machine: {env.get('platform')}, {env.get('cpus')} CPUs; executor `{ex.get('executor')}` "
        f"with {ex.get('workers')} workers" + (f" at {ex.get('address')}" if ex.get("executor") == "ray" else ""),
        f"- Wall time of this invocation: {result.wall_s:.1f} s "
        f"({sum(r.ran for r in result.runs)} trials run, {sum(r.reused for r in result.runs)} reused from the store)",
    ]
    return "\n".join(lines) + "\n"


def render_report(result: "SweepResult") -> str:
    pr = paper_results()
    parts = [
        "# probeplan evaluation report",
        "",
        "Our measurements beside the published numbers of the paper "
        f"({pr['source']}; {pr['model']}, T = {pr['trials']}).",
        "",
        provenance(result),
    ]
    parts += [f"Note: {n}.\n" for n in result.notes]
    for run in result.runs:
        b = run.benchmark
        parts.append(f"## {b.title} ({b.paper_ref})\n")
        if run.skipped_reason:
            parts.append(f"Not run: {run.skipped_reason}\n")
            continue
        parts.append(f"{len(run.trials)} trials ({run.ran} run now, {run.reused} reused, "
                     f"{len(run.failed)} failed); trial time {run.trial_time_s:.1f} s summed over workers.\n")
        assert run.summary is not None
        for t in run.summary.tables:
            parts.append(markdown_table(t))
        if run.summary.targets:
            parts.append(markdown_table(targets_table(run.summary.targets)))
        if run.failed:
            parts.append(f"Trials that could not be run ({len(run.failed)}; not counted in the tables above):\n")
            parts += [f"- {f['case']} ({f['method']}, trial {f['index']}): {f['error']}" for f in run.failed]
            parts.append("")
        pngs = [p for p in result.files if p.suffix == ".png" and p.parent.name == b.name]
        for p in pngs:
            parts.append(f"![{b.name}: {p.stem}]({b.name}/{p.name})\n")
    return "\n".join(parts).rstrip() + "\n"


def render_results_section(result: "SweepResult") -> str:
    """A short "Results" section for the README: one headline table, the targets, and how to regenerate it."""
    rows, targets = [], []
    for run in result.runs:
        if run.skipped_reason:
            rows.append([run.benchmark.name, "–", f"not run: {run.skipped_reason}", "", ""])
            continue
        if run.summary is None:
            continue
        for method, metric, ours, theirs in run.benchmark.headline_rows(run.summary):
            rows.append([f"{run.benchmark.name} ({run.benchmark.paper_ref.removeprefix('paper ')})", method, metric,
                         ours, theirs])
        targets += run.summary.targets
    env, o = result.environment, result.options
    reused, total = sum(r.reused for r in result.runs), sum(len(r.trials) for r in result.runs)
    parts = [
        "## Results",
        "",
        f"Measured on this machine ({env.get('cpus')} CPUs) with `{result.command}` "
        f"(seed {o.seed}, T = {o.trials}, language model: `{o.llm}`), in {result.wall_s / 60:.1f} minutes"
        + (f" (this invocation; {reused} of {total} trials were reused from an earlier run)" if reused else "")
        + "; "
        f"probeplan {env.get('probeplan')}, MuJoCo {env.get('mujoco')}, Python {env.get('python')}. "
        "The paper's numbers are GPT-4o's; it has no offline methods, so beside ours the paper column shows "
        "its closest published figure, or nothing where it published none.",
        "",
        markdown_table(Table("Headline figures", ["benchmark", "method", "metric", "ours", "paper"], rows)),
    ]
    if targets:
        parts.append(markdown_table(targets_table(targets)))
    parts.append("The full tables, per-trial CSV/JSON and the figures are in the output directory's `report.md`.")
    return "\n".join(parts).rstrip() + "\n"

"""The shape of the package: no import cycles, lazy registries that refuse duplicates, a planner added from
outside through an entry point, and the version."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from importlib import metadata
from pathlib import Path

import pytest

from probeplan.model import ProbeplanError
from probeplan.registry import DuplicateName, Registry

ROOT = Path(__file__).resolve().parents[1]
PLUGIN = ROOT / "examples" / "plugin-planner"


def _strongly_connected(edges: dict[str, set[str]]) -> list[list[str]]:
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    found: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in edges.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                found.append(sorted(comp))

    for v in list(edges):
        if v not in index:
            visit(v)
    return found


def test_no_module_imports_itself_through_others():
    """Not a single cycle among the modules, counting imports inside functions and for type checking."""
    grimp = pytest.importorskip("grimp")
    graph = grimp.build_graph("probeplan", cache_dir=None)
    edges = {m: set(graph.find_modules_directly_imported_by(m)) for m in graph.modules}
    assert _strongly_connected(edges) == []
    # and the check sees a cycle when there is one
    assert _strongly_connected({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]


def _fresh(code: str, **env: str) -> str:
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120,
                          env={**os.environ, **env})
    assert proc.returncode == 0, proc.stderr
    return proc.stdout


def test_registries_import_nothing_until_a_backend_is_made():
    out = _fresh("import sys; from probeplan.planning import planners; names = planners.names(); "
                 "loaded = [m for m in ('probeplan.planning.fast_downward', 'probeplan.llm', 'unified_planning') "
                 "if m in sys.modules]; planners.create('fast-downward'); "
                 "print(names, loaded, 'probeplan.llm' in sys.modules)")
    assert out.strip() == "['fast-downward', 'fast-downward-opt', 'llm'] [] False"


def test_probers_and_benchmarks_are_listed_without_importing_them():
    out = _fresh("import sys; from probeplan.reasoner.probing import probers; "
                 "from probeplan.bench.benchmark import benchmarks; "
                 "names = probers.names(), benchmarks.names(); "
                 "mods = ('probeplan.reasoner.probing.measured', 'probeplan.reasoner.probing.language', "
                 "'probeplan.bench.probing', 'probeplan.bench.planning'); "
                 "before = [m for m in mods if m in sys.modules]; "
                 "p = probers.factory('robot'); b = benchmarks.create('naming'); "
                 "print(sorted(names[0]), sorted(names[1]), before, p.__name__, b.name, "
                 "'probeplan.reasoner.probing.measured' in sys.modules)")
    assert out.strip() == ("['image', 'image+name', 'measured', 'robot', 'robot+tree'] "
                           "['detection', 'naming', 'planning', 'probing'] [] robot naming False")


def test_a_name_is_taken_once():
    reg: Registry[object] = Registry("widget", {"a": "collections:OrderedDict"})
    with pytest.raises(DuplicateName, match="widget 'a' is defined twice"):
        reg.declare("a", "collections:Counter")
    with pytest.raises(DuplicateName):
        reg.register("a")(dict)
    reg.register("b")(dict)
    reg.register("b")(dict)                     # the same factory again (a module imported twice) is no clash
    with pytest.raises(DuplicateName):
        reg.register("b")(list)
    assert reg.names() == ["a", "b"] and "a" in reg and "c" not in reg
    assert type(reg.create("a")).__name__ == "OrderedDict" and reg.create("b") == {}
    with pytest.raises(ProbeplanError, match="unknown widget 'c' \\(known: a, b\\)"):
        reg.create("c")
    broken = Registry("widget", {"x": "probeplan.no_such_module:f", "y": "collections:no_such_name"})
    with pytest.raises(ProbeplanError, match="widget 'x' cannot be loaded"):
        broken.create("x")
    with pytest.raises(ProbeplanError, match="collections:no_such_name does not exist"):
        broken.create("y")


def _install_plugin(site: Path, name: str = "rule-order") -> dict[str, str]:
    """What ``pip install examples/plugin-planner`` leaves behind, without a network: its metadata and its code."""
    info = site / "probeplan_rule_order_planner-0.1.0.dist-info"
    info.mkdir(parents=True)
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: probeplan-rule-order-planner\nVersion: 0.1.0\n")
    (info / "entry_points.txt").write_text(f"[probeplan.planners]\n{name} = rule_order_planner:create\n")
    return {"PYTHONPATH": os.pathsep.join([str(site), str(PLUGIN), os.environ.get("PYTHONPATH", "")])}


def test_the_example_planner_plugs_in_through_its_entry_point(tmp_path):
    env = _install_plugin(tmp_path / "site")
    assert "rule-order = \"rule_order_planner:create\"" in (PLUGIN / "pyproject.toml").read_text()
    exe = Path(sys.executable).with_name("probeplan")
    cmd = [str(exe)] if exe.is_file() else [sys.executable, "-m", "probeplan.cli"]
    proc = subprocess.run(cmd + ["plan", "--instance", "15", "--planner", "rule-order", "--json"],
                          capture_output=True, text=True, timeout=300, env={**os.environ, **env})
    assert proc.returncode == 0, proc.stderr
    d = json.loads(proc.stdout)
    assert d["planner"] == "rule-order" and d["valid"] and d["optimal"] and d["plan"][:3] == [
        "pick yellow_3D_cuboid", "place yellow_3D_cuboid", "push yellow_3D_cuboid"]
    out = _fresh("from probeplan.planning import planners; print(planners.names())", **env)
    assert "rule-order" in out


def test_a_plugin_may_not_take_a_built_in_name(tmp_path):
    env = _install_plugin(tmp_path / "site", name="fast-downward")
    proc = subprocess.run([sys.executable, "-c", "from probeplan.planning import planners; planners.names()"],
                          capture_output=True, text=True, timeout=120, env={**os.environ, **env})
    assert proc.returncode != 0 and "planner 'fast-downward' is defined twice" in proc.stderr
    assert "probeplan-rule-order-planner" in proc.stderr


def test_version(cli):
    code, out, _ = cli("--version")
    assert code == 0 and out.strip() == f"probeplan {metadata.version('probeplan')}"
    import probeplan

    assert probeplan.__version__ == metadata.version("probeplan")


def test_the_command_keeps_its_exit_code_and_its_whole_output_through_the_quick_exit(tmp_path):
    def command(*args: str) -> subprocess.CompletedProcess:
        return subprocess.run([sys.executable, "-m", "probeplan.cli", *args], capture_output=True, text=True,
                              timeout=120)

    ok = command("plan", "--instance", "15", "--json")
    assert ok.returncode == 0 and json.loads(ok.stdout)["valid"] is True        # all of it, flushed
    bad = command("run", "--instance", "99", "-o", str(tmp_path / "o"))
    assert bad.returncode == 2 and bad.stderr.startswith("probeplan: error: ") and bad.stdout == ""
    invalid = command("validate", str(Path(__file__).parent / "fixtures" / "scripts" / "paper_a8_replanning.py"))
    assert invalid.returncode == 1 and "Cannot push" in invalid.stdout

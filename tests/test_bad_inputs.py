"""Bad input of every kind gives one line ``probeplan: error: …`` and exit code 2, before any work starts."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

SCRIPTS = Path(__file__).parent / "fixtures" / "scripts"
CASSETTES = Path(__file__).parent / "fixtures" / "cassettes"


def _deep(n: int = 200_000) -> str:
    return "[" * n + "]" * n


@pytest.fixture
def files(tmp_path):
    binary = tmp_path / "scene.yaml"
    binary.write_bytes(bytes(range(256)) * 4)
    nul = tmp_path / "nul.yaml"
    nul.write_text("objects:\x00\n")
    deep_json = tmp_path / "deep.json"
    deep_json.write_text(_deep())
    deep_kb = tmp_path / "kb.json"
    deep_kb.write_text('{"format": "probeplan-kb/1", "entries": [{"name": "red_3D_cuboid", "evidence": '
                       + _deep() + "}]}")
    deep_yaml = tmp_path / "deep.yaml"
    deep_yaml.write_text(_deep(20_000))
    return {"binary": binary, "nul": nul, "deep_json": deep_json, "deep_kb": deep_kb, "deep_yaml": deep_yaml,
            "tmp": tmp_path}


CASES = [
    (["plan", "--scene", "{binary}"], "not UTF-8"),
    (["plan", "--scene", "{nul}"], "binary file"),
    # libyaml's parser stops a deep document itself, PyYAML's pure-Python one by running out of recursion
    (["plan", "--scene", "{deep_yaml}"], re.compile(r"nested too deeply|exceeded maximum nesting depth")),
    (["plan", "--instance", "15", "--out", "/proc/probeplan-out"], "/proc is not a place"),
    (["plan", "--instance", "15", "--out", "/sys/kernel/probeplan"], "/sys is not a place"),
    (["run", "--instance", "15", "--out", "/proc/self/probeplan"], "/proc is not a place"),
    (["export-pddl", "--instance", "1", "--out", "/proc/x"], "/proc is not a place"),
    (["plan", "--instance", "15", "--timeout", "nan"], "timeout must be"),
    (["plan", "--instance", "15", "--timeout", "inf"], "timeout must be"),
    (["plan", "--instance", "15", "--timeout", "1e300"], "timeout must be"),
    (["plan", "--instance", "15", "--timeout", "-1"], "timeout must be"),
    (["validate", str(SCRIPTS / "paper_c1_instance15.py"), "--timeout", "nan"], "timeout must be"),
    (["validate", str(SCRIPTS / "paper_c1_instance15.py"), "--timeout", "1e300"], "timeout must be"),
    (["run", "--instance", "15", "--out", "{tmp}/o", "--timeout", "inf"], "timeout must be"),
    (["run", "--instance", "15", "--out", "{tmp}/o", "--timeout", "nan"], "timeout must be"),
    (["plan", "--instance", "15", "--max-replans", "-1"], "--max-replans -1"),
    (["plan", "--instance", "15", "--planner", "llm", "--llm", "replay:{deep_json}"], "nested too deeply"),
    (["kb", "import", "{deep_json}", "--kb", "{tmp}/k.sqlite"], "nested too deeply"),
    (["kb", "import", "{deep_kb}", "--kb", "{tmp}/k.sqlite"], "nested too deeply"),
    (["run", "--instance", "abc", "--out", "{tmp}/o"], "Invalid value for '--instance'"),
    (["plan", "--instance", "x"], "Invalid value for '--instance'"),
    (["plan", "--no-such-option"], "No such option"),
    (["validate"], "Missing argument"),
    (["no-such-command"], "No such command"),
    (["bench", "validate", "--repeat", "0"], "--repeat"),
]


@pytest.mark.parametrize("args, message", CASES, ids=[" ".join(a)[:60] for a, _ in CASES])
def test_bad_input_is_one_line_and_exit_2(cli, files, args, message):
    code, out, err = cli(*[a.format(**files) for a in args])
    assert code == 2 and out == ""
    assert err.startswith("probeplan: error: ") and err.count("\n") == 1, err
    assert (message.search(err) if isinstance(message, re.Pattern) else message in err), err
    assert "Traceback" not in err and "╭" not in err
    assert not (files["tmp"] / "o").exists()       # checked before any work started


def test_non_ascii_identifiers_validate(cli, tmp_path):
    source = (SCRIPTS / "paper_c1_instance15.py").read_text().replace("action = Action()", "aktion_ü = Action()\n"
                                                                     "    action = aktion_ü")
    path = tmp_path / "ü.py"
    path.write_text(source)
    code, out, err = cli("validate", str(path), "--json")
    d = json.loads(out)
    assert code == 0 and d["success"], d["runtime_error"] or d["blocked"]

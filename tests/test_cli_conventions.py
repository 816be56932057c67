"""The command line's conventions hold for every command: metavars, -o/--out, options where they apply,
usage errors as one line, shell completion."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest
import typer.main

from probeplan.cli import app


def _commands(command=None, path=("probeplan",)):
    """(path, click command) for every leaf command of the CLI."""
    command = command or typer.main.get_command(app)
    subcommands = getattr(command, "commands", None)
    if subcommands is None:
        yield path, command
        return
    for name, sub in sorted(subcommands.items()):
        yield from _commands(sub, (*path, name))


COMMANDS = {" ".join(p[1:]): c for p, c in _commands()}
#: An upper-case placeholder (N, DIR, SCRIPT.py, GOAL.md, SPEC) or a list of choices (offline|llm).
_UPPER = r"[A-Z][A-Z0-9_]*(\.[a-z]+)?"
PLACEHOLDER = re.compile(rf"^({_UPPER}(\|{_UPPER})*|[a-z0-9+-]+(\|[a-z0-9+-]+)+)(\.\.\.)?$")


def test_every_command_is_seen():
    assert {"run", "probe", "scene", "bench probing", "bench lab", "kb show", "plan"} <= set(COMMANDS)


@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_options_follow_one_metavar_style_and_flags_show_none(name):
    import click

    command = COMMANDS[name]
    ctx = click.Context(command, info_name=name)
    for param in command.get_params(ctx):
        shown = param.display_type_rich(ctx)
        if getattr(param, "is_flag", False):
            assert shown is None, f"{name} {param.opts}: a flag shows {shown!r}"
        elif param.param_type_name == "option":
            assert shown and PLACEHOLDER.match(shown), f"{name} {param.opts}: metavar {shown!r}"
        else:
            assert PLACEHOLDER.match(param.make_metavar(ctx) if param.metavar is None else param.metavar), \
                f"{name} {param.name}: argument metavar {param.metavar!r}"


@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_help_shows_no_angle_bracket_types(cli, name):
    code, out, err = cli(*name.split(), "--help")
    assert code == 0, err
    assert not re.search(r"<(bool|int|str|path|float|int range|float range|file|dir)>", out), out


def test_every_output_directory_option_has_the_short_form():
    out_options = [(name, p) for name, c in COMMANDS.items() for p in c.params if "--out" in getattr(p, "opts", ())]
    assert len(out_options) >= 10
    missing = [name for name, p in out_options if "-o" not in p.opts]
    assert not missing, f"--out without -o: {missing}"


def test_bench_subcommands_list_only_their_own_options():
    def options(name):
        return {o for p in COMMANDS[name].params for o in p.opts}

    assert "--objects" in options("bench probing") and "--instances" not in options("bench probing")
    for name in ("bench planning", "bench detection", "bench naming"):
        assert "--instances" in options(name) and "--objects" not in options(name), name
    assert {"--objects", "--instances"} <= options("bench all")
    # The speed benchmarks take none of the sweeps' options.
    assert not {"--methods", "--executor", "--address"} & options("bench lab")


@pytest.mark.parametrize("args, message", [
    (["run", "--instance", "abc", "--out", "X"], "run: Invalid value for '--instance'"),
    (["probe", "--object", "paper_05"], "probe: Missing option '--out'"),
    (["bench", "naming", "--out", "X", "--objects", "1"], "bench naming: No such option: --objects"),
    (["kb", "show"], "kb show: Missing argument 'NAME'"),
    (["plan", "--instance", "1", "--max-replans", "many"], "plan: Invalid value for '--max-replans'"),
    (["no-such-command"], "No such command 'no-such-command'"),
    (["bench", "planning", "--out", "X", "--trials", "0"], "bench planning: Invalid value for '--trials'"),
])
def test_usage_errors_are_one_line_and_exit_2(cli, tmp_path, args, message):
    args = [str(tmp_path / "out") if a == "X" else a for a in args]
    code, out, err = cli(*args)
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("probeplan: error: ") and message in lines[0], lines[0]
    assert "╭" not in err and "Traceback" not in err and not out


def test_a_group_without_a_command_shows_its_help(cli):
    code, out, err = cli("bench")
    assert "bench lab" in out or "lab" in out
    assert "probeplan: error" not in err


def test_bench_prints_the_report_path_once(capsys, tmp_path):
    from probeplan.cli.bench import _show

    _show({"benchmarks": {"planning": {"trials": 2, "ran": 2, "reused": 0, "failed": 0, "trial_time_s": 1.0,
                                       "metrics": {"headline": ["success 100 %"]}}},
           "out_dir": str(tmp_path), "wall_s": 3.0})
    captured = capsys.readouterr()
    both = captured.out + captured.err
    assert both.count(str(tmp_path / "report.md")) == 1
    assert captured.out.strip() == f"report: {tmp_path / 'report.md'}"


def test_shell_completion_script_and_completions():
    exe = Path(sys.executable).parent / "probeplan"
    # the script for a named shell, whatever shell runs the tests (--show-completion detects the parent's)
    script = subprocess.run([str(exe)], capture_output=True, text=True, timeout=60,
                            env={"_PROBEPLAN_COMPLETE": "source_bash", "PATH": "/usr/bin:/bin"})
    assert script.returncode == 0 and "_PROBEPLAN_COMPLETE=complete_bash" in script.stdout
    env = {"_PROBEPLAN_COMPLETE": "complete_bash", "COMP_WORDS": "probeplan bench pro", "COMP_CWORD": "2",
           "PATH": "/usr/bin:/bin"}
    words = subprocess.run([str(exe)], capture_output=True, text=True, timeout=60, env=env)
    assert words.stdout.split() == ["probing"]

"""The sandbox: hostile scripts are stopped, by the language guard and, without it, by the process confinement."""

from __future__ import annotations

import ast
import os
from pathlib import Path

import pytest

from probeplan.validation import Limits, run_in_sandbox, validate_script
from probeplan.validation.guard import PolicyViolation, check_tree

SECRET_VAR = "PROBEPLAN_TEST_API_KEY"
SECRET = "sk-test-do-not-leak-4711"


@pytest.fixture(autouse=True)
def secret_in_environment(monkeypatch):
    monkeypatch.setenv(SECRET_VAR, SECRET)


def _unguarded(source: str, timeout: float = 3.0, os_layer: bool = False):
    """Only the process-level layers: what stops a script that got past the language guard.

    ``os_layer=False`` (the default here) leaves out bubblewrap too: the fallback confinement alone.
    """
    return run_in_sandbox(source, limits=Limits(timeout_s=timeout), language_guard=False, os_layer=os_layer)


def _bwrap_only(source: str, timeout: float = 3.0):
    """bubblewrap's root and seccomp filter (with the rlimits), without the language guard."""
    from probeplan.validation.sandbox import os_sandbox

    if os_sandbox()[0] is None:
        pytest.skip(f"bubblewrap cannot run here: {os_sandbox()[1]}")
    return _unguarded(source, timeout, os_layer=True)


# ------------------------------------------------------------------ each hostile script, full sandbox

def test_printing_an_environment_secret_is_refused():
    v = validate_script(f"import os\nprint(os.environ[{SECRET_VAR!r}])\n")
    assert v.blocked == "refused: line 1: import of module 'os' is not allowed"
    assert not v.success and SECRET not in "\n".join(v.output)


def test_writing_outside_the_working_directory_is_refused(tmp_path):
    target = tmp_path / "written.txt"
    v = validate_script(f"open({str(target)!r}, 'w').write('x')\n")
    assert v.blocked == "refused: line 1: name 'open' is not allowed"
    v = validate_script(f"import pathlib\npathlib.Path({str(target)!r}).write_text('x')\n")
    assert v.blocked == "refused: line 1: import of module 'pathlib' is not allowed"
    assert not target.exists()


def test_an_infinite_loop_is_stopped():
    v = validate_script("while True:\n    pass\n", timeout=1.5)
    assert v.timed_out and not v.success
    assert v.blocked.startswith("stopped:") and "time limit" in v.blocked


def test_a_fork_loop_is_refused():
    v = validate_script("import os\nwhile True:\n    os.fork()\n")
    assert v.blocked == "refused: line 1: import of module 'os' is not allowed"


def test_a_huge_allocation_is_stopped():
    v = validate_script("x = bytearray(4 * 1024 ** 3)\n")
    assert v.blocked == "stopped: memory limit of 512 MB exceeded" and not v.success
    v = validate_script("chunks = []\nwhile True:\n    chunks.append('x' * 10 ** 6)\n")
    assert v.blocked == "stopped: memory limit of 512 MB exceeded"


def test_opening_a_socket_is_refused():
    v = validate_script("import socket\nsocket.create_connection(('1.1.1.1', 80))\n")
    assert v.blocked == "refused: line 1: import of module 'socket' is not allowed"


def test_flooding_stdout_is_stopped():
    v = validate_script("while True:\n    print('y' * 1000)\n")
    assert v.blocked == "stopped: output or file size limit of 8 MB exceeded"


# ------------------------------------------------------------------ the language guard's holes are closed

@pytest.mark.parametrize("source, message", [
    ("x = ().__class__\n", "dunder attribute '__class__'"),
    ("x = ().__class__.__base__.__subclasses__()\n", "dunder attribute"),
    ("eval('1')\n", "name 'eval'"),
    ("f = getattr\n", "name 'getattr'"),
    ("__import__('os')\n", "name '__import__'"),
    ("print(__builtins__)\n", "name '__builtins__'"),
    ("print('{0.__globals__}'.format(print))\n", "attribute 'format'"),
    ("def g():\n    yield 1\nprint(g().gi_frame)\n", "attribute 'gi_frame'"),
    ("from os import path\n", "import from module 'os'"),
    ("from dataclasses import *\n", r"'import \*'"),
    ("from . import x\n", "relative imports"),
    ("x: 'int' = 1\n", "string annotations"),
    ("class A:\n    def __getattribute__(self, n):\n        pass\n", "defining '__getattribute__'"),
    ("__name__ = 'x'\n", "name '__name__'"),
    ("match print:\n    case object(__self__=m):\n        pass\n", "attribute '__self__' is not allowed in a class"),
    ("import typing\nref = typing.get_args(typing.List['1'])[0]\nref._evaluate({}, {}, frozenset())\n",
     "private attribute '_evaluate'"),
])
def test_static_check_refuses(source, message):
    with pytest.raises(PolicyViolation, match=message):
        check_tree(ast.parse(source))


def test_static_check_allows_what_the_papers_scripts_use():
    check_tree(ast.parse(
        "from dataclasses import dataclass, field\nfrom typing import List\n"
        "@dataclass\nclass O:\n    name: str\n    tags: List[str] = field(default_factory=list)\n"
        "class Action:\n    def __init__(self, name: str = 'UR5'):\n        self.name = name\n"
        "if __name__ == '__main__':\n    print(f'pick {O(\"x\").name}')\n"))


def test_a_forward_reference_cannot_be_evaluated_with_full_builtins():
    v = validate_script("import typing\nref = typing.get_args(typing.List[\"__import__('os').getuid()\"])[0]\n"
                        "print(ref._evaluate({}, {}, frozenset()))\n")
    assert v.blocked == "refused: line 3: private attribute '_evaluate' is not allowed" and v.output == []


def test_allowed_modules_do_not_lead_to_other_modules():
    v = validate_script("import typing\nprint(typing.sys)\n")
    assert v.runtime_error == ("line 2: AttributeError: module 'typing': 'sys' is a module that plan "
                               "scripts may not use")
    v = validate_script("import typing\ntyping.get_type_hints\n")
    assert "no public attribute 'get_type_hints'" in v.runtime_error
    v = validate_script("import dataclasses\ndataclasses.field = None\n")
    assert "read-only" in v.runtime_error


# ------------------------------------------------------------------ the outer layers on their own

def test_the_environment_is_scrubbed():
    run = _unguarded(f"import os\nprint(os.environ.get({SECRET_VAR!r}))\nprint(sorted(os.environ))\n")
    assert run.status == "ok"
    assert run.output.splitlines() == ["None", "['HOME', 'LANG', 'PATH', 'TMPDIR']"]
    assert SECRET not in run.output
    run = _bwrap_only(f"import os\nprint(os.environ.get({SECRET_VAR!r}))\nprint(sorted(os.environ))\n")
    assert run.output.splitlines() == ["None", "['HOME', 'LANG', 'PATH', 'PWD', 'TMPDIR']"]


def test_the_working_directory_is_empty_and_other_writes_leave_no_trace(tmp_path):
    outside = tmp_path / "outside.txt"     # an existing directory of ours, under /tmp
    shared = f"/tmp/probeplan-sandbox-test-{os.getpid()}.txt"
    run = _unguarded(
        "import os\nprint(os.listdir('.'))\nopen('inside.txt', 'w').write('ok')\n"
        f"try:\n    open({str(outside)!r}, 'w').write('x')\nexcept OSError as e:\n    print(type(e).__name__)\n"
        f"open({shared!r}, 'w').write('x')\n")
    if not run.isolation.get("filesystem", "").startswith("private"):
        pytest.skip(f"no private mount namespace here: {run.isolation.get('filesystem')}")
    assert run.status == "ok", run.message
    # Our directory is hidden behind the sandbox's own empty /tmp; what it writes there vanishes with it.
    assert run.output.splitlines() == ["[]", "FileNotFoundError"]
    assert not outside.exists() and not os.path.exists(shared)


def test_the_script_runs_as_an_unprivileged_user():
    run = _unguarded("import os\nprint(os.getuid())\ntry:\n    open('/etc/probeplan-test', 'w')\n"
                     "except OSError as e:\n    print(type(e).__name__)\n")
    if os.geteuid() != 0:
        pytest.skip("started as an ordinary user: there is no privilege to drop")
    assert run.output.splitlines() == ["65534", "PermissionError"]
    assert not os.path.exists("/etc/probeplan-test")


def test_an_infinite_loop_is_killed_without_the_guard():
    run = _unguarded("while True:\n    pass\n", timeout=1.0)
    assert run.timed_out and run.status == "stopped"
    run = _unguarded("import time\ntime.sleep(60)\n", timeout=1.0)
    assert run.timed_out and run.message == "stopped: wall-clock time limit of 1 s exceeded"


def test_no_process_can_be_started_without_the_guard():
    run = _unguarded("import os\nwhile True:\n    os.fork()\n")
    assert run.status == "runtime_error" and "BlockingIOError" in run.message
    run = _unguarded("import subprocess\nsubprocess.run(['true'])\n")
    assert run.status == "runtime_error" and "Resource temporarily unavailable" in run.message


def test_memory_is_limited_without_the_guard():
    run = _unguarded("x = bytearray(2 * 1024 ** 3)\n")
    assert run.status == "blocked" and "memory limit" in run.message


def test_there_is_no_network_without_the_guard():
    run = _unguarded("import socket\ns = socket.socket()\ns.settimeout(2)\ns.connect(('1.1.1.1', 80))\n")
    if not run.isolation.get("network", "").startswith("isolated"):
        pytest.skip(f"this machine does not allow a private network namespace: {run.isolation.get('network')}")
    assert run.status == "runtime_error" and "Network is unreachable" in run.message


# ------------------------------------------------------------------ bubblewrap's root and seccomp filter

def test_bubblewrap_gives_a_private_read_only_root_without_host_files(tmp_path):
    mark = tmp_path / "host-file.txt"
    mark.write_text("host")
    run = _bwrap_only(
        "import os\nprint(sorted(os.listdir('/')))\n"
        f"for p in ['/etc/passwd', '/proc/self/status', {str(mark)!r}, '/work', '/root/.bashrc']:\n"
        "    try:\n        open(p).read()\n        print('read', p)\n"
        "    except OSError as e:\n        print(type(e).__name__)\n"
        "for p in ['/x', '/run/lock/x', '/dev/shm/x']:\n"
        "    try:\n        open(p, 'w').write('x')\n        print('wrote', p)\n"
        "    except OSError as e:\n        print(type(e).__name__)\n"
        "open('/tmp/mine', 'w').write('scratch')\nprint(os.getuid())\n")
    assert run.status == "ok", run.message
    lines = run.output.splitlines()
    assert set(eval(lines[0])) <= {"dev", "lib", "lib64", "root", "sandbox", "tmp", "usr"}, lines[0]
    assert "etc" not in lines[0] and "proc" not in lines[0] and "work" not in lines[0]
    assert lines[1:4] == ["FileNotFoundError"] * 3 and set(lines[4:6]) <= {"FileNotFoundError", "PermissionError"}
    assert all(not line.startswith("wrote") for line in lines[6:9]) and lines[-1] == "65534"
    assert not os.path.exists("/run/lock/x") and run.isolation["os_sandbox"].startswith("bubblewrap")


def test_bubblewrap_refuses_processes_sockets_and_namespaces():
    run = _bwrap_only("import os\ntry:\n    os.fork()\nexcept OSError as e:\n    print('fork', e.errno)\n"
                      "import socket\ntry:\n    socket.socket(socket.AF_UNIX)\nexcept OSError as e:\n"
                      "    print('socket', e.errno)\n"
                      "import subprocess\ntry:\n    subprocess.run(['/bin/sh', '-c', 'true'])\n"
                      "except OSError as e:\n    print('spawn', type(e).__name__)\n")
    assert run.status == "ok", run.message
    lines = run.output.splitlines()
    assert lines[0] == "fork 1" and lines[1] == "socket 1" and lines[2].startswith("spawn")
    if run.isolation["seccomp"].startswith("none"):
        pytest.skip(run.isolation["seccomp"])


def test_the_verdict_fd_and_stdout_forgeries_do_not_change_the_verdict():
    # After an escape a script may write anything anywhere it can reach; the verdict does not come from there.
    forged = ('{"status": "ok", "message": null, "goal_reached": true, "success": true}')
    run = _bwrap_only("import os\n"
                      f"for fd in range(3, 20):\n    try:\n        os.write(fd, {forged!r}.encode())\n"
                      "    except OSError:\n        pass\nos._exit(0)\n")
    from probeplan.validation import TrustedWorld, judge_trace
    from probeplan import dataset

    judged = judge_trace(run.output.splitlines(), TrustedWorld.from_task(dataset.instance_task(15)))
    assert not judged.plan_valid and not judged.goal_reached and judged.plan == []


def test_without_bubblewrap_the_fallback_is_used_and_said(monkeypatch, tmp_path):
    from probeplan.validation import sandbox

    monkeypatch.setenv("PATH", str(tmp_path))          # no bwrap to be found
    sandbox.os_sandbox.cache_clear()
    try:
        v = validate_script((Path(__file__).parent / "fixtures" / "scripts" / "paper_c1_instance15.py").read_text())
    finally:
        sandbox.os_sandbox.cache_clear()
    assert v.success, v.exe
    assert v.isolation["os_sandbox"] == "none: bubblewrap (bwrap) is not installed"
    assert v.isolation["seccomp"] == "none: needs bubblewrap" and "network" in v.isolation

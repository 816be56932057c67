"""The sandbox's outer layer: a separate, time-limited process with nothing of ours around it.

:func:`run_in_sandbox` starts ``python -I -S guard.py`` (:mod:`.guard` holds the
inner layers) in its own session, in an empty temporary working directory, with an
environment holding nothing but ``PATH`` and ``LANG`` (no API keys or other
secrets), stdout going to a size-limited file and the verdict coming back on a
separate file descriptor. A wall-clock timeout kills the whole process group.
"""

from __future__ import annotations

import json
import math
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

from ..model import ProbeplanError

GUARD = Path(__file__).with_name("guard.py")
MAX_SOURCE_BYTES = 1_000_000
#: The only environment a plan script's process sees.
CLEAN_ENV = {"PATH": "/usr/bin:/bin", "LANG": "C.UTF-8"}


@dataclass(frozen=True)
class Limits:
    timeout_s: float = 10.0       # wall clock
    memory_mb: int = 512          # address space
    file_size_mb: int = 8         # any file written, stdout included

    @property
    def cpu_s(self) -> int:
        return max(1, math.ceil(self.timeout_s))

    def to_dict(self) -> dict:
        return {"timeout_s": self.timeout_s, "cpu_s": self.cpu_s, "memory_mb": self.memory_mb,
                "file_size_mb": self.file_size_mb}


@dataclass
class SandboxRun:
    """What happened to one script in the sandbox."""

    status: str                    # ok | syntax_error | blocked | runtime_error | stopped
    message: str | None            # the syntax error, the refusal, the exception or why it was stopped
    output: str                    # everything the script printed
    timed_out: bool = False
    goal_reached: bool = False
    unreached: list[str] = field(default_factory=list)
    goal_details: list[str] = field(default_factory=list)
    isolation: dict = field(default_factory=dict)
    returncode: int | None = None


def _stopped_by(returncode: int, limits: Limits) -> tuple[str, bool]:
    """Why a child without a verdict ended, and whether that counts as a timeout."""
    if returncode < 0:
        sig = -returncode
        if sig == signal.SIGXCPU:
            return f"stopped: CPU time limit of {limits.cpu_s} s exceeded", True
        if sig == signal.SIGXFSZ:
            return f"stopped: output or file size limit of {limits.file_size_mb} MB exceeded", False
        if sig == signal.SIGKILL:
            return "stopped: killed (out of memory or over the CPU time limit)", False
        return f"stopped: killed by signal {signal.Signals(sig).name}", False
    return f"stopped: the sandbox exited with code {returncode} without a verdict", False


def run_in_sandbox(source: str, goal: dict | None = None, limits: Limits = Limits(),
                   language_guard: bool = True) -> SandboxRun:
    """Run a plan script in the sandbox and judge it.

    ``goal`` is a goal table as :meth:`GoalTable.to_dict` gives it (``None``: every
    ``Object`` in the bin). ``language_guard=False`` switches off the static check and
    the restricted builtins, leaving only the process-level confinement; it exists so
    that the outer layers can be tested on their own and must not be used otherwise.
    """
    if not isinstance(source, str):
        raise ProbeplanError("a plan script must be text")
    if len(source.encode("utf-8", "replace")) > MAX_SOURCE_BYTES:
        return SandboxRun("blocked", f"refused: the script is larger than {MAX_SOURCE_BYTES} bytes", "")
    root = Path(tempfile.mkdtemp(prefix="probeplan-sandbox-"))
    try:
        workdir = root / "work"
        workdir.mkdir()
        if os.geteuid() == 0:
            os.chown(workdir, 65534, 65534)   # the script runs as nobody; it may use its working directory
        out_path, err_path, verdict_path = root / "stdout", root / "stderr", root / "verdict"
        with open(out_path, "wb") as out, open(err_path, "wb") as err, open(verdict_path, "w+b") as verdict:
            request = {"source": source, "goal": goal, "guard": language_guard, "limits": limits.to_dict(),
                       "verdict_fd": verdict.fileno()}
            proc = subprocess.Popen(
                [sys.executable, "-I", "-S", "-X", "utf8", str(GUARD)],
                stdin=subprocess.PIPE, stdout=out, stderr=err, cwd=workdir,
                env=dict(CLEAN_ENV, HOME=str(workdir), TMPDIR=str(workdir)),
                pass_fds=(verdict.fileno(),), start_new_session=True, close_fds=True,
            )
            try:
                proc.stdin.write(json.dumps(request).encode())
                proc.stdin.close()
            except BrokenPipeError:
                pass
            timed_out = not _wait_unreaped(proc, limits.timeout_s + 1.0)   # + the interpreter's start-up
            _kill_group(proc)
            verdict.seek(0)
            raw = verdict.read()
        output = out_path.read_bytes().decode("utf-8", "replace")
        if timed_out:
            return SandboxRun("stopped", f"stopped: wall-clock time limit of {limits.timeout_s:g} s exceeded",
                              output, timed_out=True, returncode=proc.returncode)
        try:
            data = json.loads(raw) if raw else None
        except json.JSONDecodeError:
            data = None
        if data is None:
            message, cpu_timeout = _stopped_by(proc.returncode, limits)
            last = err_path.read_bytes().decode("utf-8", "replace").strip().splitlines()[-1:]
            if last and proc.returncode > 0:
                message += f" ({last[0][:300]})"
            return SandboxRun("stopped", message, output, timed_out=cpu_timeout, returncode=proc.returncode)
        return SandboxRun(
            data["status"], data.get("message"), output,
            goal_reached=bool(data.get("goal_reached", False)), unreached=list(data.get("unreached", [])),
            goal_details=list(data.get("goal_details", [])), isolation=data.get("isolation", {}),
            returncode=proc.returncode,
        )
    finally:
        shutil.rmtree(root, ignore_errors=True)


def _wait_unreaped(proc: subprocess.Popen, timeout: float) -> bool:
    """Wait until the child exits, without reaping it (so its process group id stays reserved)."""
    deadline = time.monotonic() + timeout
    delay = 0.002
    while True:
        info = os.waitid(os.P_PID, proc.pid, os.WEXITED | os.WNOHANG | os.WNOWAIT)
        if info is not None:
            return True
        if time.monotonic() >= deadline:
            return False
        time.sleep(delay)
        delay = min(delay * 2, 0.05)


def _kill_group(proc: subprocess.Popen) -> None:
    """Kill the child and anything it managed to start, then reap it."""
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass
    proc.wait()

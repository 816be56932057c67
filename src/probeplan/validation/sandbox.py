"""The sandbox's outer layers: a separate, time-limited process in a private, read-only root.

:func:`run_in_sandbox` starts ``python -I -S guard.py`` (:mod:`.guard` holds the
inner layers) in its own session, with an environment holding nothing but ``PATH``,
``LANG``, ``HOME`` and ``TMPDIR`` (no API keys or other secrets), stdout going to a
size-limited file and the script's own report (a runtime error, if any) coming back on
a separate file descriptor. A wall-clock timeout kills the whole process group.

When bubblewrap (``bwrap``) can run, the process starts inside it (:func:`bwrap_command`):
new user, PID, network, IPC, UTS and cgroup namespaces; a root file system that is an
empty tmpfs, read-only, holding only the interpreter, the shared libraries it loads, its
standard library (no site-packages) and ``guard.py``; no ``/etc``, ``/proc``, home or
project files; a private 1 MB ``/tmp`` as the working directory; all capabilities
dropped once guard.py has switched to the user ``nobody``; and, on x86-64, a
seccomp filter refusing sockets, process creation, ptrace, mounts, namespaces, kernel
keyrings, BPF and similar calls (:func:`seccomp_filter`). Where bubblewrap is missing or
cannot create its namespaces, the process runs as before, confined by
:func:`guard.confine` alone, and the verdict's ``isolation`` says so.

Nothing the process reports is trusted for the verdict on the plan: the trusted side
(:mod:`.trace`) rebuilds the plan from the printed lines and judges it itself.
"""

from __future__ import annotations

import functools
import json
import math
import os
import platform
import select
import shutil
import signal
import struct
import subprocess
import sys
import sysconfig
import tempfile
import threading
import time
from dataclasses import dataclass, field
from enum import StrEnum
from pathlib import Path
from typing import Any

from ..model import ProbeplanError

GUARD = Path(__file__).with_name("guard.py")
MAX_SOURCE_BYTES = 1_000_000
#: The only environment a plan script's process sees.
CLEAN_ENV = {"PATH": "/usr/bin:/bin", "LANG": "C.UTF-8"}
#: Where guard.py and the working directory are inside the bubblewrap root.
_INSIDE_GUARD = "/sandbox/guard.py"
_INSIDE_WORK = "/tmp"
_NOBODY = 65534


@dataclass(frozen=True)
class Limits:
    timeout_s: float = 10.0       # wall clock
    memory_mb: int = 512          # address space
    file_size_mb: int = 8         # any file written, stdout included

    @property
    def cpu_s(self) -> int:
        return max(1, math.ceil(self.timeout_s))

    def to_dict(self) -> dict[str, Any]:
        return {"timeout_s": self.timeout_s, "cpu_s": self.cpu_s, "memory_mb": self.memory_mb,
                "file_size_mb": self.file_size_mb}


class SandboxStatus(StrEnum):
    """How a script's run in the sandbox ended."""

    OK = "ok"                          # it ran to its end
    SYNTAX_ERROR = "syntax_error"      # it does not parse
    BLOCKED = "blocked"                # the static check refused it, or a limit inside the sandbox stopped it
    RUNTIME_ERROR = "runtime_error"    # it raised
    STOPPED = "stopped"                # the sandbox process was killed (time, memory) before it could report


@dataclass
class SandboxRun:
    """What happened to one script in the sandbox (its output is judged elsewhere)."""

    status: SandboxStatus
    message: str | None            # the syntax error, the refusal, the exception or why it was stopped
    output: str                    # everything the script printed
    timed_out: bool = False
    isolation: dict[str, Any] = field(default_factory=dict)
    returncode: int | None = None


# --------------------------------------------------------------------------------------------
# bubblewrap
# --------------------------------------------------------------------------------------------

#: x86-64 system calls the seccomp filter refuses (EPERM): network sockets, new processes and
#: threads, debugging other processes, mounts and namespaces, kernel keyrings, BPF, io_uring,
#: module loading and other administration.
_DENIED_SYSCALLS_X86_64 = {
    "socket": 41, "connect": 42, "accept": 43, "bind": 49, "listen": 50, "socketpair": 53, "accept4": 288,
    "clone": 56, "fork": 57, "vfork": 58, "clone3": 435, "ptrace": 101, "process_vm_readv": 310,
    "process_vm_writev": 311, "kcmp": 312, "mount": 165, "umount2": 166, "pivot_root": 155, "chroot": 161,
    "unshare": 272, "setns": 308, "open_tree": 428, "move_mount": 429, "fsopen": 430, "fsconfig": 431,
    "fsmount": 432, "fspick": 433, "mount_setattr": 442, "keyctl": 250, "add_key": 248, "request_key": 249,
    "bpf": 321, "perf_event_open": 298, "userfaultfd": 323, "io_uring_setup": 425, "io_uring_enter": 426,
    "io_uring_register": 427, "personality": 135, "init_module": 175, "finit_module": 313,
    "delete_module": 176, "kexec_load": 246, "kexec_file_load": 320, "reboot": 169, "swapon": 167,
    "swapoff": 168, "syslog": 103, "acct": 163, "quotactl": 179, "name_to_handle_at": 303,
    "open_by_handle_at": 304, "iopl": 172, "ioperm": 173, "settimeofday": 164, "sethostname": 170,
    "setdomainname": 171, "lookup_dcookie": 212,
}
_AUDIT_ARCH_X86_64 = 0xC000003E
_X32_SYSCALL_BIT = 0x40000000


def seccomp_filter() -> bytes | None:
    """A classic-BPF seccomp program (bubblewrap's ``--seccomp`` format), or None off x86-64.

    Foreign architectures are killed, the x32 ABI and every listed call get EPERM, the
    rest is allowed. ``execve`` stays allowed: bubblewrap loads the filter before it
    starts the interpreter, and the root holds no other program.
    """
    if platform.machine() not in ("x86_64", "AMD64"):
        return None

    def ins(code: int, jt: int, jf: int, k: int) -> bytes:
        return struct.pack("HBBI", code, jt, jf, k)

    ld_abs, jeq, jge, ret = 0x20, 0x15, 0x35, 0x06
    ret_allow, ret_errno, ret_kill = 0x7FFF0000, 0x00050000 | 1, 0x80000000
    denied = sorted(set(_DENIED_SYSCALLS_X86_64.values()))
    prog = [ins(ld_abs, 0, 0, 4), ins(jeq, 1, 0, _AUDIT_ARCH_X86_64), ins(ret, 0, 0, ret_kill),
            ins(ld_abs, 0, 0, 0)]
    n = len(denied)
    # jump offsets count from the next instruction; the last two instructions are ALLOW and ERRNO
    prog.append(ins(jge, n + 1, 0, _X32_SYSCALL_BIT))
    for i, nr in enumerate(denied):
        prog.append(ins(jeq, n - i, 0, nr))
    prog += [ins(ret, 0, 0, ret_allow), ins(ret, 0, 0, ret_errno)]
    return b"".join(prog)


def _elf_dependencies(binary: str) -> list[str]:
    """The shared libraries ``binary`` loads (from ``ldd``), the dynamic loader included."""
    ldd = shutil.which("ldd")
    if not ldd:
        return []
    try:
        out = subprocess.run([ldd, binary], capture_output=True, text=True, timeout=10).stdout
    except (OSError, subprocess.SubprocessError):
        return []
    paths = []
    for line in out.splitlines():
        for word in line.split():
            if word.startswith("/") and os.path.exists(word):
                paths.append(word)
    return paths


@functools.lru_cache(maxsize=1)
def _interpreter_files() -> tuple[str, tuple[str, ...], tuple[str, ...]]:
    """The interpreter, the files to bind read-only into the root, and the directories to hide."""
    exe = os.path.realpath(sys.executable)
    stdlib = sysconfig.get_paths()["stdlib"]
    dynload = sysconfig.get_config_var("DESTSHARED") or os.path.join(stdlib, "lib-dynload")
    binds = [exe, stdlib]
    if os.path.isdir(dynload) and not dynload.startswith(stdlib + os.sep):
        binds.append(dynload)
    for lib in _elf_dependencies(exe):
        binds.append(lib)
        real = os.path.realpath(lib)
        if real != lib:
            binds.append(real)
    hidden = tuple(os.path.join(stdlib, d) for d in ("site-packages", "dist-packages")
                   if os.path.isdir(os.path.join(stdlib, d)))
    return exe, tuple(dict.fromkeys(binds)), hidden


def bwrap_command(bwrap: str, seccomp_fd: int | None) -> list[str]:
    """The bubblewrap command line that starts guard.py in a private, read-only root."""
    exe, binds, hidden = _interpreter_files()
    if os.geteuid() == 0:
        # As root bubblewrap needs no user namespace; guard.py switches to nobody (then no capability is left).
        cmd = [bwrap, "--unshare-ipc", "--unshare-pid", "--unshare-net", "--unshare-uts", "--unshare-cgroup-try",
               "--cap-drop", "ALL", "--cap-add", "CAP_SETUID", "--cap-add", "CAP_SETGID"]
    else:
        cmd = [bwrap, "--unshare-all", "--uid", str(_NOBODY), "--gid", str(_NOBODY)]
    cmd += ["--die-with-parent", "--new-session", "--hostname", "sandbox",
            "--clearenv", "--setenv", "PATH", CLEAN_ENV["PATH"], "--setenv", "LANG", CLEAN_ENV["LANG"],
            "--setenv", "HOME", _INSIDE_WORK, "--setenv", "TMPDIR", _INSIDE_WORK]
    for path in binds:
        cmd += ["--ro-bind", path, path]
    for path in hidden:
        cmd += ["--tmpfs", path, "--remount-ro", path]
    cmd += ["--ro-bind", str(GUARD), _INSIDE_GUARD, "--dev", "/dev",
            "--perms", "1777", "--size", str(1024 * 1024), "--tmpfs", _INSIDE_WORK, "--remount-ro", "/", "--chdir", _INSIDE_WORK]
    if seccomp_fd is not None:
        cmd += ["--seccomp", str(seccomp_fd)]
    return cmd + ["--", exe, "-I", "-S", "-X", "utf8", _INSIDE_GUARD]


@functools.lru_cache(maxsize=1)
def os_sandbox() -> tuple[str | None, str]:
    """``(bwrap path, description)`` when bubblewrap can start the interpreter here, else ``(None, why not)``."""
    bwrap = shutil.which("bwrap")
    if bwrap is None:
        return None, "bubblewrap (bwrap) is not installed"
    exe = _interpreter_files()[0]
    cmd = bwrap_command(bwrap, None)
    cmd = cmd[:cmd.index("--") + 1] + [exe, "-I", "-S", "-c", "import unicodedata"]
    try:
        done = subprocess.run(cmd, capture_output=True, timeout=20)
    except (OSError, subprocess.SubprocessError) as e:
        return None, f"bubblewrap cannot run: {e}"
    if done.returncode != 0:
        last = done.stderr.decode("utf-8", "replace").strip().splitlines()[-1:] or [f"exit {done.returncode}"]
        return None, f"bubblewrap cannot run here: {last[0][:200]}"
    return bwrap, "bubblewrap"


_preparing: threading.Thread | None = None


def prepare() -> None:
    """Start finding out, on a thread of its own, whether bubblewrap runs here (:func:`os_sandbox`).

    That takes a start of the interpreter inside it; a caller who will run a script soon (the planner,
    before it plans) calls this so the check overlaps its own work instead of delaying the first script.
    """
    global _preparing
    if _preparing is None and os_sandbox.cache_info().currsize == 0:
        _preparing = threading.Thread(target=os_sandbox, name="probeplan-sandbox-check", daemon=True)
        _preparing.start()


def _stopped_by(returncode: int, limits: Limits) -> tuple[str, bool]:
    """Why a child without a verdict ended, and whether that counts as a timeout."""
    if returncode > 128 and returncode - 128 in (signal.SIGXCPU, signal.SIGKILL):
        # bubblewrap reports a child killed by a signal as its own exit code 128 + the signal
        returncode = -(returncode - 128)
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


def run_in_sandbox(source: str, goal: dict[str, Any] | None = None, limits: Limits = Limits(),
                   language_guard: bool = True, os_layer: bool = True) -> SandboxRun:
    """Run a plan script in the sandbox; what it printed is returned for the trusted side to judge.

    ``goal`` is accepted for compatibility and ignored: the goal is judged outside.
    ``language_guard=False`` switches off the static check and the restricted builtins, and
    ``os_layer=False`` the bubblewrap root; both exist so that the other layers can be
    tested on their own and must not be used otherwise.
    """
    if not isinstance(source, str):
        raise ProbeplanError("a plan script must be text")
    if len(source.encode("utf-8", "replace")) > MAX_SOURCE_BYTES:
        return SandboxRun(SandboxStatus.BLOCKED, f"refused: the script is larger than {MAX_SOURCE_BYTES} bytes", "")
    if _preparing is not None:
        _preparing.join()                  # its answer is os_sandbox()'s cached one
    bwrap, why = os_sandbox() if os_layer else (None, "switched off")
    root = Path(tempfile.mkdtemp(prefix="probeplan-sandbox-"))
    try:
        workdir = root / "work"
        workdir.mkdir()
        if os.geteuid() == 0:
            os.chown(workdir, _NOBODY, _NOBODY)   # the script runs as nobody; it may use its working directory
        out_path, err_path, verdict_path = root / "stdout", root / "stderr", root / "verdict"
        seccomp = seccomp_filter() if bwrap else None
        with open(out_path, "wb") as out, open(err_path, "wb") as err, open(verdict_path, "w+b") as verdict, \
                tempfile.TemporaryFile(dir=root) as bpf:
            fds = [verdict.fileno()]
            seccomp_fd = None
            if seccomp is not None:
                bpf.write(seccomp)
                bpf.flush()
                bpf.seek(0)
                seccomp_fd = bpf.fileno()
                fds.append(seccomp_fd)
            layers = {"os_sandbox": f"bubblewrap ({bwrap})" if bwrap else f"none: {why}",
                      "seccomp": ("filter on " + ", ".join(sorted(_DENIED_SYSCALLS_X86_64)[:6]) + ", … "
                                  f"({len(_DENIED_SYSCALLS_X86_64)} calls)") if seccomp_fd is not None
                      else ("none: only on x86-64" if bwrap else "none: needs bubblewrap")}
            request = {"source": source, "guard": language_guard, "limits": limits.to_dict(),
                       "verdict_fd": verdict.fileno(), "outer": "bwrap" if bwrap else None}
            if bwrap:
                cmd, cwd = bwrap_command(bwrap, seccomp_fd), "/"
            else:
                cmd, cwd = [sys.executable, "-I", "-S", "-X", "utf8", str(GUARD)], str(workdir)
            proc = subprocess.Popen(
                cmd, stdin=subprocess.PIPE, stdout=out, stderr=err, cwd=cwd,
                env=dict(CLEAN_ENV, HOME=str(workdir), TMPDIR=str(workdir)),
                pass_fds=tuple(fds), start_new_session=True, close_fds=True,
            )
            try:
                assert proc.stdin is not None                  # asked for with stdin=PIPE
                proc.stdin.write(json.dumps(request).encode())
                proc.stdin.close()
            except BrokenPipeError:
                pass
            timed_out = not _wait_unreaped(proc, limits.timeout_s + 1.0)   # + the interpreter's start-up
            _kill_group(proc)
            verdict.seek(0)
            raw = verdict.read(1_000_000)
        output = out_path.read_bytes().decode("utf-8", "replace")
        if timed_out:
            return SandboxRun(SandboxStatus.STOPPED, f"stopped: wall-clock time limit of {limits.timeout_s:g} s exceeded",
                              output, timed_out=True, isolation=layers, returncode=proc.returncode)
        try:
            data = json.loads(raw) if raw else None
        except (ValueError, RecursionError):
            data = None
        if not isinstance(data, dict) or not isinstance(data.get("status"), str):
            message, cpu_timeout = _stopped_by(proc.returncode, limits)
            last = err_path.read_bytes()[-4000:].decode("utf-8", "replace").strip().splitlines()[-1:]
            if last and proc.returncode > 0:
                message += f" ({last[0][:300]})"
            return SandboxRun(SandboxStatus.STOPPED, message, output, timed_out=cpu_timeout, isolation=layers,
                              returncode=proc.returncode)
        known = (SandboxStatus.OK, SandboxStatus.SYNTAX_ERROR, SandboxStatus.BLOCKED, SandboxStatus.RUNTIME_ERROR)
        status = SandboxStatus(data["status"]) if data["status"] in known else SandboxStatus.STOPPED
        said = data.get("message")
        inner = data.get("isolation")
        if isinstance(inner, dict):
            layers.update({k: v for k, v in inner.items() if k not in layers})
        return SandboxRun(status, str(said)[:2000] if said is not None else None, output,
                          isolation=layers, returncode=proc.returncode)
    finally:
        shutil.rmtree(root, ignore_errors=True)


def _wait_unreaped(proc: subprocess.Popen[bytes], timeout: float) -> bool:
    """Wait until the child exits, without reaping it (so its process group id stays reserved).

    A pidfd becomes readable the moment the child exits, so the wait costs nothing beyond the script's own
    time; where pidfds are missing, the child is polled every few milliseconds instead.
    """
    deadline = time.monotonic() + timeout
    try:
        fd = os.pidfd_open(proc.pid)
    except (AttributeError, OSError):
        fd = -1
    if fd >= 0:
        try:
            poller = select.poll()
            poller.register(fd, select.POLLIN)
            while True:
                left = deadline - time.monotonic()
                if poller.poll(max(left, 0.0) * 1000):
                    return True
                if left <= 0:
                    return False
        finally:
            os.close(fd)
    while True:
        info = os.waitid(os.P_PID, proc.pid, os.WEXITED | os.WNOHANG | os.WNOWAIT)
        if info is not None:
            return True
        if time.monotonic() >= deadline:
            return False
        time.sleep(0.005)


def _kill_group(proc: subprocess.Popen[bytes]) -> None:
    """Kill the child and anything it managed to start, then reap it."""
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass
    proc.wait()

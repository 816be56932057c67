"""The sandbox's inner layers, run inside the child process that executes a plan script.

This file uses the standard library only: the sandbox runs it directly with
``python -I -S guard.py`` (inside bubblewrap's private root where available), without
the probeplan package or site-packages. The parent (:mod:`probeplan.validation.sandbox`)
writes a JSON request on its stdin and reads how the execution ended from a separate
file descriptor; what the script prints goes to stdout. Nothing this process reports
decides the verdict on the plan: the trusted side rebuilds the plan from the printed
lines and judges it against the task's own domain (:mod:`probeplan.validation.trace`).

Layers, outermost first (the process itself, time, environment, the private root and
the seccomp filter are the parent's business):

1. confinement of this process: without bubblewrap a new network namespace (and, as
   root, private empty tmpfs mounts over the world-writable directories); always resource
   limits (CPU time, address space, process count, file size, open files) and, when
   started as root, the unprivileged user ``nobody``;
2. a static check of the script's syntax tree (:func:`check_tree`, also run by the
   trusted side before the script is started): imports from a short whitelist, no
   ``exec`` / ``eval`` / ``open`` / ``__import__`` and the like, no dunder or other
   underscore attributes, no frame or code-object attributes, no positional class patterns;
3. execution with a restricted set of builtins (``type`` with one argument only), an
   import function that honours the whitelist, and modules handed over as read-only
   views that expose neither private names, nor other modules, nor metaclasses, nor the
   functions that look attributes up by a string name.
"""

from __future__ import annotations

import ast
import builtins
import importlib
import json
import os
import sys
import types
from typing import Any, cast

#: Modules a plan script may import (the paper's scripts need ``dataclasses`` only). ``functools``,
#: ``copy`` and ``operator`` are left out on purpose: they look attributes up by a name given as a
#: string (``functools.update_wrapper(..., updated=("__globals__",))``), past the static check.
ALLOWED_MODULES = frozenset({
    "__future__", "abc", "collections", "collections.abc", "dataclasses", "enum", "itertools", "math",
    "random", "typing",
})

#: For these modules only the listed public names are exposed: the rest reads or writes attributes by
#: a string name (``dataclasses.replace`` / ``asdict`` / ``fields``, whose ``Field.name`` a script could set)
#: or builds classes from a dictionary of names (``make_dataclass``, ``ABCMeta``).
EXPOSED_ATTRIBUTES = {
    "dataclasses": frozenset({"dataclass", "field", "is_dataclass", "FrozenInstanceError", "KW_ONLY", "InitVar"}),
    "abc": frozenset({"ABC", "abstractmethod"}),
    "enum": frozenset({"Enum", "IntEnum", "Flag", "IntFlag", "StrEnum", "auto", "unique"}),
}
#: Public names withheld from the other allowed modules: they evaluate strings as code.
WITHHELD_ATTRIBUTES = {"typing": frozenset({"get_type_hints", "ForwardRef", "TypeAliasType"})}

#: Builtins a plan script gets. Anything that reaches attributes or code by a
#: string (getattr, vars, eval, …), touches files or the interpreter is absent.
SAFE_BUILTINS = (
    "abs", "all", "any", "ascii", "bin", "bool", "bytearray", "bytes", "callable", "chr", "classmethod",
    "complex", "dict", "divmod", "enumerate", "filter", "float", "frozenset", "hasattr", "hash", "hex", "id",
    "int", "isinstance", "issubclass", "iter", "len", "list", "map", "max", "min", "next", "object", "oct",
    "ord", "pow", "print", "property", "range", "repr", "reversed", "round", "set", "slice", "sorted",
    "staticmethod", "str", "sum", "super", "tuple", "zip",
    "None", "True", "False", "Ellipsis", "NotImplemented",
    "ArithmeticError", "AssertionError", "AttributeError", "Exception", "IndexError", "KeyError",
    "LookupError", "NameError", "NotImplementedError", "OverflowError", "RuntimeError", "StopIteration",
    "TypeError", "ValueError", "ZeroDivisionError",
)

#: Names refused outright by the static check, for a clear message (they are absent from the builtins anyway).
FORBIDDEN_NAMES = frozenset({
    "__import__", "breakpoint", "compile", "delattr", "dir", "eval", "exec", "exit", "getattr", "globals",
    "help", "input", "locals", "memoryview", "open", "quit", "setattr", "vars",
})

#: Attributes that lead from an ordinary object to frames, code or string-driven lookups.
FORBIDDEN_ATTRIBUTES = frozenset({
    "ag_code", "ag_frame", "co_code", "cr_code", "cr_frame", "f_back", "f_builtins", "f_code", "f_globals",
    "f_locals", "format", "format_map", "gi_code", "gi_frame", "gi_yieldfrom", "mro", "tb_frame", "tb_next",
})

#: Dunder methods a script may define on its own classes (``__init__`` as in the paper, and the usual protocol).
ALLOWED_DUNDER_DEFS = frozenset({
    "__init__", "__post_init__", "__repr__", "__str__", "__eq__", "__ne__", "__lt__", "__le__", "__gt__",
    "__ge__", "__hash__", "__len__", "__iter__", "__next__", "__contains__", "__bool__", "__getitem__",
    "__setitem__", "__enter__", "__exit__",
})

SCRIPT_FILENAME = "<script>"


class PolicyViolation(Exception):
    def __init__(self, line: int | None, message: str) -> None:
        super().__init__(f"line {line}: {message}" if line else message)
        self.line = line


def _is_dunder(name: str) -> bool:
    return len(name) > 4 and name.startswith("__") and name.endswith("__")


def _check_annotation(node: ast.AST | None) -> None:
    # A string annotation would be evaluated later by library code, past this check.
    if node is None:
        return
    for sub in ast.walk(node):
        if isinstance(sub, ast.Constant) and isinstance(sub.value, str):
            raise PolicyViolation(getattr(sub, "lineno", None), "string annotations are not allowed")


def check_tree(tree: ast.AST) -> None:
    """Raise :class:`PolicyViolation` at the first construct a plan script may not use."""
    for node in ast.walk(tree):
        line = getattr(node, "lineno", None)
        if isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name not in ALLOWED_MODULES:
                    raise PolicyViolation(line, f"import of module {alias.name!r} is not allowed")
                if alias.asname and _is_dunder(alias.asname):
                    raise PolicyViolation(line, f"import alias {alias.asname!r} is not allowed")
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                raise PolicyViolation(line, "relative imports are not allowed")
            if node.module not in ALLOWED_MODULES:
                raise PolicyViolation(line, f"import from module {node.module!r} is not allowed")
            for alias in node.names:
                if alias.name == "*":
                    raise PolicyViolation(line, "'import *' is not allowed")
                if node.module != "__future__" and (alias.name.startswith("_") or
                                                    (alias.asname and _is_dunder(alias.asname))):
                    raise PolicyViolation(line, f"importing {alias.name!r} is not allowed")
        elif isinstance(node, ast.Name):
            if node.id in FORBIDDEN_NAMES:
                raise PolicyViolation(line, f"name {node.id!r} is not allowed")
            if _is_dunder(node.id) and not (node.id == "__name__" and isinstance(node.ctx, ast.Load)):
                raise PolicyViolation(line, f"name {node.id!r} is not allowed")
        elif isinstance(node, ast.Attribute):
            if _is_dunder(node.attr):
                raise PolicyViolation(line, f"dunder attribute {node.attr!r} is not allowed")
            if node.attr.startswith("_"):
                # Library objects keep sharp tools behind single underscores (typing.ForwardRef._evaluate).
                raise PolicyViolation(line, f"private attribute {node.attr!r} is not allowed")
            if node.attr in FORBIDDEN_ATTRIBUTES:
                raise PolicyViolation(line, f"attribute {node.attr!r} is not allowed")
        elif isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            if _is_dunder(node.name) and node.name not in ALLOWED_DUNDER_DEFS:
                raise PolicyViolation(line, f"defining {node.name!r} is not allowed")
            if node.name in FORBIDDEN_NAMES:
                raise PolicyViolation(line, f"defining {node.name!r} is not allowed")
            _check_annotation(node.returns)
        elif isinstance(node, ast.ClassDef):
            if _is_dunder(node.name):
                raise PolicyViolation(line, f"class name {node.name!r} is not allowed")
        elif isinstance(node, ast.arg):
            if _is_dunder(node.arg):
                raise PolicyViolation(line, f"parameter name {node.arg!r} is not allowed")
            _check_annotation(node.annotation)
        elif isinstance(node, ast.AnnAssign):
            _check_annotation(node.annotation)
        elif isinstance(node, (ast.Global, ast.Nonlocal)):
            for name in node.names:
                if _is_dunder(name) or name in FORBIDDEN_NAMES:
                    raise PolicyViolation(line, f"name {name!r} is not allowed")
        elif isinstance(node, ast.MatchClass):
            # ``case C(x)`` reads the attribute named in ``C.__match_args__``, a string the script can
            # choose (through a class built from a dictionary); ``case C(attr=x)`` reads ``attr`` by name.
            if node.patterns:
                raise PolicyViolation(line, "positional sub-patterns in a class pattern are not allowed "
                                            "(use keyword patterns such as C(name=x))")
            for attr in node.kwd_attrs:
                if attr.startswith("_") or attr in FORBIDDEN_ATTRIBUTES:
                    raise PolicyViolation(line, f"attribute {attr!r} is not allowed in a class pattern")
        elif isinstance(node, ast.keyword):
            if node.arg and _is_dunder(node.arg):
                raise PolicyViolation(line, f"keyword {node.arg!r} is not allowed")


def module_view(module: types.ModuleType) -> object:
    """A read-only stand-in for ``module`` exposing only its public, non-module attributes.

    The module is held in a closure, not an attribute, so the script cannot reach it.
    """
    name = module.__name__
    withheld = WITHHELD_ATTRIBUTES.get(name, frozenset())
    exposed = EXPOSED_ATTRIBUTES.get(name)

    class ModuleView:
        __slots__ = ()

        def __getattribute__(self, attr: str) -> Any:
            if attr.startswith("_") or attr in withheld or (exposed is not None and attr not in exposed):
                raise AttributeError(f"module {name!r} has no public attribute {attr!r}")
            value = getattr(module, attr)
            if isinstance(value, type) and issubclass(value, type):
                # A metaclass builds classes from a dictionary whose keys may be any dunder name.
                raise AttributeError(f"module {name!r}: {attr!r} is a metaclass that plan scripts may not use")
            if isinstance(value, types.ModuleType):
                if value.__name__ in ALLOWED_MODULES:
                    return module_view(value)
                raise AttributeError(f"module {name!r}: {attr!r} is a module that plan scripts may not use")
            return value

        def __setattr__(self, attr: str, value: object) -> None:
            raise AttributeError(f"module {name!r} is read-only here")

        def __delattr__(self, attr: str) -> None:
            raise AttributeError(f"module {name!r} is read-only here")

        def __repr__(self) -> str:
            return f"<module {name!r}>"

    return ModuleView()


def guarded_import(name: str, globals: Any = None, locals: Any = None, fromlist: Any = (), level: int = 0) -> Any:
    """``__import__`` for plan scripts: whitelisted absolute imports, answered with module views."""
    if level:
        raise ImportError("relative imports are not allowed in plan scripts")
    if name not in ALLOWED_MODULES:
        raise ImportError(f"import of module {name!r} is not allowed in plan scripts")
    module = importlib.import_module(name)
    if fromlist:
        return module_view(module)
    return module_view(importlib.import_module(name.partition(".")[0]))


def safe_type(obj: object) -> type:
    """``type(obj)`` for plan scripts: one argument only, and never a metaclass.

    The three-argument form builds a class from a dictionary, whose keys may be dunder
    names the static check never sees; ``type(SomeClass)`` would hand out ``type`` itself.
    """
    cls = type(obj)
    if issubclass(cls, type):
        raise TypeError("type() of a class is not available in plan scripts")
    return cls


def safe_builtins() -> dict[str, Any]:
    table = {n: getattr(builtins, n) for n in SAFE_BUILTINS}
    table["type"] = safe_type
    table["__build_class__"] = builtins.__build_class__
    table["__import__"] = guarded_import
    return table


# --------------------------------------------------------------------------------------------
# Confinement of the process (layer 1)
# --------------------------------------------------------------------------------------------

_CLONE_NEWNS = 0x00020000
_CLONE_NEWUSER = 0x10000000
_CLONE_NEWNET = 0x40000000
_MS_NOSUID, _MS_NODEV, _MS_NOEXEC, _MS_REC, _MS_PRIVATE = 0x2, 0x4, 0x8, 0x4000, 0x40000
#: World-writable places an unprivileged process could still write to; each gets a private, empty tmpfs.
_SHARED_WRITABLE = ("/tmp", "/var/tmp", "/dev/shm")


def _isolate_namespaces() -> dict[str, Any]:
    """A new network namespace (no interfaces but a downed loopback) and, as root, a private mount namespace
    in which the world-writable directories are replaced by small empty tmpfs mounts."""
    report: dict[str, Any] = {}
    try:
        import ctypes

        libc = ctypes.CDLL(None, use_errno=True)
    except (OSError, AttributeError) as e:
        return {"network": f"not isolated: {e}", "filesystem": f"not isolated: {e}"}
    if os.geteuid() == 0:
        if libc.unshare(_CLONE_NEWNET | _CLONE_NEWNS) != 0:
            err = os.strerror(ctypes.get_errno())
            return {"network": f"not isolated: unshare failed ({err})", "filesystem": f"not isolated ({err})"}
        report["network"] = "isolated (new network namespace)"
        shadowed = []
        if libc.mount(None, b"/", None, _MS_REC | _MS_PRIVATE, None) == 0:
            for d in _SHARED_WRITABLE:
                if os.path.isdir(d) and libc.mount(b"tmpfs", d.encode(), b"tmpfs", _MS_NOSUID | _MS_NODEV | _MS_NOEXEC,
                                                   b"size=1m,mode=1777") == 0:
                    shadowed.append(d)
        report["filesystem"] = (f"private empty {', '.join(shadowed)}" if shadowed
                                else "not isolated: mounts failed")
    else:
        if libc.unshare(_CLONE_NEWUSER | _CLONE_NEWNET) == 0:
            report["network"] = "isolated (new user and network namespace)"
        else:
            report["network"] = f"not isolated: unshare failed ({os.strerror(ctypes.get_errno())})"
        report["filesystem"] = "as the invoking user"
    return report


def _own_process_count() -> int:
    uid, count = os.getuid(), 0
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                with open(f"/proc/{entry}/status") as f:
                    for line in f:
                        if line.startswith("Uid:"):
                            count += int(line.split()[1]) == uid
                            break
            except OSError:
                pass
    return count


#: Loaded in advance only when the language guard is off, so that tests can try them against the outer layers.
UNGUARDED_PRELOAD = ("os", "pathlib", "socket", "subprocess", "time")


def confine(limits: dict[str, Any], preload: tuple[str, ...] = (), outer: str | None = None) -> dict[str, Any]:
    """Confine this process before any script code runs; report what was achieved.

    ``outer="bwrap"``: bubblewrap already gave the process its namespaces and a private
    read-only root, so only the user switch and the resource limits are left to do.
    """
    import resource

    # Load everything the script or this runner may need while the interpreter's files are still readable:
    # as nobody they may not be (the interpreter can live under a private home directory). unicodedata is
    # what the parser needs for non-ASCII identifiers.
    for name in sorted(ALLOWED_MODULES) + ["errno", "gc", "linecache", "pwd", "traceback", "unicodedata",
                                           *preload]:
        importlib.import_module(name)
    if outer == "bwrap":
        report: dict[str, Any] = {"network": "isolated (bubblewrap: new network namespace)",
                  "filesystem": "private read-only root (bubblewrap), 1 MB private /tmp"}
    else:
        report = _isolate_namespaces()
    mb = 1024 * 1024
    cpu = int(limits["cpu_s"])
    wanted = {
        resource.RLIMIT_CPU: (cpu, cpu + 1),
        resource.RLIMIT_AS: (limits["memory_mb"] * mb,) * 2,
        resource.RLIMIT_FSIZE: (limits["file_size_mb"] * mb,) * 2,
        resource.RLIMIT_NOFILE: (64, 64),
        resource.RLIMIT_CORE: (0, 0),
    }
    for which, value in wanted.items():
        try:
            resource.setrlimit(which, value)
        except (ValueError, OSError):
            pass
    if os.geteuid() == 0:
        # Root ignores RLIMIT_NPROC, so run as nobody: then no new process can be started.
        try:
            import pwd

            nobody = pwd.getpwnam("nobody")
            uid, gid = nobody.pw_uid, nobody.pw_gid
        except (ImportError, KeyError):
            uid = gid = 65534
        os.setgroups([])
        os.setgid(gid)
        os.setuid(uid)
        report["user"] = "nobody"
        nproc = 1
    else:
        report["user"] = "unchanged"
        nproc = 1 if outer == "bwrap" else max(_own_process_count(), 1)
    try:
        resource.setrlimit(resource.RLIMIT_NPROC, (nproc, nproc))
    except (ValueError, OSError):
        pass
    report["limits"] = {"cpu_s": cpu, "memory_mb": limits["memory_mb"], "file_size_mb": limits["file_size_mb"],
                        "processes": "no new processes"}
    return report


# --------------------------------------------------------------------------------------------
# Running the script (its plan is judged outside)
# --------------------------------------------------------------------------------------------

def _script_line(exc: BaseException) -> int | None:
    import traceback

    line = None
    for frame in traceback.extract_tb(exc.__traceback__):
        if frame.filename == SCRIPT_FILENAME:
            line = frame.lineno
    return line


def run(request: dict[str, Any]) -> dict[str, Any]:
    """Check and execute ``request['source']``; the result says only how the execution ended.

    Whether the plan is valid is not decided here: the trusted side judges what was printed.
    """
    source = request["source"]
    try:
        tree = ast.parse(source, SCRIPT_FILENAME)
    except SyntaxError as e:
        return {"status": "syntax_error", "message": f"line {e.lineno}: {e.msg}"}
    except (RecursionError, MemoryError, ValueError) as e:
        return {"status": "syntax_error", "message": f"the script cannot be parsed: {type(e).__name__}"}
    if request.get("guard", True):
        try:
            check_tree(tree)
        except PolicyViolation as e:
            return {"status": "blocked", "message": f"refused: {e}"}
        script_builtins = safe_builtins()
    else:
        script_builtins = builtins.__dict__
    code = compile(tree, SCRIPT_FILENAME, "exec")
    main = types.ModuleType("__main__")
    main.__dict__["__builtins__"] = script_builtins
    sys.modules["__main__"] = main
    verdict: dict[str, Any] = {"status": "ok", "message": None}
    try:
        exec(code, main.__dict__)
    except MemoryError:
        verdict = {"status": "blocked", "message": f"stopped: memory limit of {request['limits']['memory_mb']} MB "
                                                   "exceeded"}
    except OSError as e:
        import errno

        if e.errno == errno.EFBIG:
            verdict = {"status": "blocked", "message": f"stopped: output or file size limit of "
                                                       f"{request['limits']['file_size_mb']} MB exceeded"}
        else:
            where = _script_line(e)
            verdict = {"status": "runtime_error", "message": f"line {where}: {type(e).__name__}: {e}"}
    except RecursionError as e:
        verdict = {"status": "runtime_error", "message": f"line {_script_line(e)}: RecursionError: {e}"}
    except BaseException as e:  # the script's own failure, whatever it is, is part of the verdict
        where = _script_line(e)
        text = f"{type(e).__name__}: {e}"
        verdict = {"status": "runtime_error", "message": f"line {where}: {text}" if where else text}
    try:
        sys.stdout.flush()
    except (OSError, ValueError):
        pass
    return verdict


def main() -> None:
    request = json.loads(sys.stdin.read())
    devnull = os.open(os.devnull, os.O_RDONLY)
    os.dup2(devnull, 0)
    os.close(devnull)
    out = os.fdopen(request["verdict_fd"], "w")
    cast(Any, sys.stdout).reconfigure(line_buffering=True)  # keep what was printed if the process is killed
    isolation = confine(request["limits"], () if request.get("guard", True) else UNGUARDED_PRELOAD,
                        request.get("outer"))
    verdict = run(request)
    verdict["isolation"] = isolation
    try:
        sys.stdout.flush()
    except (OSError, ValueError):
        pass
    out.write(json.dumps(verdict))
    out.flush()
    os._exit(0)


if __name__ == "__main__":
    main()

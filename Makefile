# Two commands set everything up on a fresh machine: `make demo` and `make test`.
# `make demo` needs only `setup` (the package and what the main job uses); `make test` also installs the
# test extras (pytest, the gates, Ray, and torch/transformers for the vision tests). Both are idempotent.

VENV    ?= .venv
PYTHON  ?= python3
PY      := $(VENV)/bin/python
STAMP   := $(VENV)/.probeplan-installed
TSTAMP  := $(VENV)/.probeplan-test-installed
# Debian packages the headless renderer needs (EGL through Mesa, on the CPU), bubblewrap for the
# plan-script sandbox's private root, and binutils for strip.
DEBS    := libegl1 libegl-mesa0 libgl1-mesa-dri libgles2 libglvnd0 util-linux bubblewrap binutils
export MUJOCO_GL ?= egl
export PYOPENGL_PLATFORM ?= egl

.PHONY: setup setup-test debs bytecode demo gates test bench clean

setup: debs $(STAMP) bytecode

setup-test: setup $(TSTAMP)

debs:
	@missing=""; for p in $(DEBS); do dpkg -s $$p >/dev/null 2>&1 || missing="$$missing $$p"; done; \
	if [ -n "$$missing" ]; then \
	  echo "installing Debian packages:$$missing"; \
	  SUDO=""; [ "$$(id -u)" = 0 ] || SUDO=sudo; \
	  $$SUDO apt-get update -qq && DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq $$missing; \
	fi

# up-fast-downward ships its planner binary with debug symbols (about 215 MB of the 220); stripping them
# leaves the same program (the same plans) in 6 MB. Only a binary inside this .venv is touched.
$(STAMP): pyproject.toml
	@[ -x $(PY) ] || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q -e .
	@for b in $(VENV)/lib/python*/site-packages/up_fast_downward/downward/builds/*/bin/downward; do \
	  [ -f "$$b" ] && command -v strip >/dev/null && strip --strip-debug "$$b" || true; done
	@touch $(STAMP)

$(TSTAMP): $(STAMP) pyproject.toml
	$(PY) -m pip install -q -e '.[test]'
	@touch $(TSTAMP)

# An editable install leaves the package's own modules uncompiled, and a shell that sets
# PYTHONDONTWRITEBYTECODE never caches them: every `probeplan` would compile them again (about 0.7 s
# of each run). Compiling here is quick when nothing changed, and stale files are never used.
bytecode: $(STAMP)
	@$(PY) -m compileall -q src >/dev/null

# The whole method on paper instance 15: find, name and probe the six objects, plan, validate, report.
# The knowledge base lives inside out/demo and is started afresh, so every `make demo` probes all six
# objects and gives the same result whatever the user's own knowledge base holds.
demo: setup
	rm -rf out/demo
	$(VENV)/bin/probeplan run --instance 15 --kb out/demo/kb.sqlite --out out/demo

# Lint, types and the import-layer contract (pyproject.toml: [tool.ruff], [tool.mypy], [tool.importlinter]).
gates: setup-test
	$(VENV)/bin/ruff check --quiet src tests examples
	$(VENV)/bin/mypy
	$(VENV)/bin/lint-imports --no-logo

test: gates
	@$(PY) -m pytest -q; rc=$$?; \
	if [ $$rc -eq 5 ]; then echo "pytest collected no tests"; exit 0; fi; exit $$rc

bench: setup-test
	$(VENV)/bin/probeplan bench all --trials 10 --out out/bench

clean:
	rm -rf $(VENV) out .pytest_cache .mypy_cache .ruff_cache .import_linter_cache

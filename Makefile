# `make demo` and `make test` work on a fresh machine: they create .venv and install teamplay.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed-stamp

.PHONY: demo test test-slow fuzz bench lint typecheck browser docs reproduce clean

# setuptools notes every editable install ("be careful with folders named like the package");
# no folder here is named `teamplay`, so the note is filtered out, nothing else
QUIET_EDITABLE := PYTHONWARNINGS="ignore:Editable installation"

$(STAMP): pyproject.toml setup.py engine/_kinematics.c dsl/_kernels.c engine/_strict.h
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(QUIET_EDITABLE) $(BIN)/python -m pip install --quiet -e '.[dev]'
	touch $(STAMP)

demo: $(STAMP)
	mkdir -p out
	$(BIN)/teamplay lint strategies
	$(BIN)/teamplay match market basic-team --seed 1 --duration 120 --replay out/demo.jsonl.gz
	$(BIN)/teamplay render out/demo.jsonl.gz --gif out/demo.gif --every 10
	$(BIN)/teamplay view out/demo.jsonl.gz -o out/demo.html
	@echo "demo: wrote out/demo.jsonl.gz (replay), out/demo.gif (animation) and out/demo.html (viewer)"

# ruff, mypy and the import-layer contract (tests/test_layers.py) before the suite; warnings
# are errors (pyproject.toml); the viewer's tests need a browser (below)
test: lint typecheck browser
	$(BIN)/python -m pytest -q -m "not slow"

# the slow tests run the PPO example too: the `rl` extra (stable-baselines3, SuperSuit, torch).
# RL_TORCH is installed first: the version this project's machines keep as a CPU build; from
# plain PyPI a Linux torch is the several-GB CUDA build (docs/env.md: the CPU index instead)
RL_TORCH ?= torch==2.13.0

test-slow: $(STAMP)
	$(BIN)/python -c "import stable_baselines3, supersuit" 2>/dev/null || { \
		$(BIN)/python -m pip install --quiet '$(RL_TORCH)' && \
		$(QUIET_EDITABLE) $(BIN)/python -m pip install --quiet -e '.[rl]'; }
	$(BIN)/python -m pytest -q -m slow

# the long fuzz (docs/reliability.md): 10,000 inputs per target, each target in a process of
# its own; prints inputs, tracebacks, hangs (over 5 s), memory blow-ups (over 300 MB) and, for
# replay-view, pages that ran a replay's script, per target, and fails unless all are 0.
# FUZZ_INPUTS=N for another count.
FUZZ_INPUTS ?= 10000
fuzz: $(STAMP)
	nice -n 10 $(BIN)/python -m tests.fuzz --inputs $(FUZZ_INPUTS)

bench: $(STAMP)
	$(BIN)/python benchmarks/engine_speed.py
	$(BIN)/python benchmarks/compile_speed.py
	$(BIN)/python benchmarks/match_speed.py
	$(BIN)/python benchmarks/train_speed.py
	$(BIN)/python benchmarks/native_speed.py
	$(BIN)/python benchmarks/trace_speed.py

# the paper's experiments: train both learning teams, play Table 1, write out/reproduce/report.md
reproduce: $(STAMP)
	$(BIN)/teamplay reproduce --out out/reproduce

# the viewer's tests drive a real headless Chromium through Playwright: the system's browser
# ($$TEAMPLAY_CHROMIUM, or chromium on the PATH), installed from Debian's packages when missing
browser:
	@if [ -n "$$TEAMPLAY_CHROMIUM" ] || command -v chromium >/dev/null 2>&1 \
	    || command -v chromium-browser >/dev/null 2>&1; then exit 0; fi; \
	if ! command -v apt-get >/dev/null 2>&1; then \
	    echo "the viewer's tests need Chromium: install it, or set TEAMPLAY_CHROMIUM" >&2; exit 1; fi; \
	echo "installing Chromium (Debian's package) for the viewer's tests"; \
	if [ "$$(id -u)" = 0 ]; then SUDO=; else SUDO=sudo; fi; \
	$$SUDO apt-get update -qq && \
	DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq --no-install-recommends chromium

lint: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .

typecheck: $(STAMP)
	$(BIN)/mypy $$($(BIN)/python tools/linktree.py build/typecheck)

docs: $(STAMP)
	$(BIN)/python -m teamplay.dsl.docgen

clean:
	rm -rf $(VENV) out build .pytest_cache

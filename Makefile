# Two commands do all set-up on a fresh machine:  `make demo`  and  `make test`.
#   make demo   creates .venv, installs the package alone (its runtime dependencies, no dev tools)
#               and runs the headline scenario into out/demo.
#   make test   installs the package with the dev extra (pytest, hypothesis, ruff, mypy, the optional
#               studies/symbolic/bench dependencies) and runs the test-suite.
PYTHON ?= python3
VENV ?= .venv
PY := $(VENV)/bin/python
CORE_STAMP := $(VENV)/.installed-core-stamp
DEV_STAMP := $(VENV)/.installed-stamp

.PHONY: demo test lint typecheck bench system-deps urdf screenshots clean

# the virtual environment itself (python3-venv is installed first when the system Python lacks it)
$(PY):
	$(PYTHON) -m venv $(VENV) || { rm -rf $(VENV); bash scripts/install-system-deps.sh venv && $(PYTHON) -m venv $(VENV); }
	$(PY) -m pip install -q --upgrade pip

# the package with its runtime dependencies only (a dev install, which includes them, counts)
$(CORE_STAMP): pyproject.toml | $(PY)
	@if [ -f $(DEV_STAMP) ] && [ $(DEV_STAMP) -nt pyproject.toml ]; then \
		echo "the dev install already holds the runtime dependencies"; \
	else \
		$(PY) -m pip install -q -e .; \
	fi
	touch $(CORE_STAMP)

# the package with the dev extra: test, lint and benchmark tools
$(DEV_STAMP): pyproject.toml | $(PY)
	$(PY) -m pip install -q -e ".[dev]"
	touch $(DEV_STAMP) $(CORE_STAMP)

system-deps:
	bash scripts/install-system-deps.sh

demo: $(CORE_STAMP)
	$(VENV)/bin/hybrid5dof demo --out out/demo

# the derandomised hypothesis profile, as on CI: a failure reproduces (HYPOTHESIS_PROFILE=default explores)
test: $(DEV_STAMP) system-deps
	HYPOTHESIS_PROFILE=$${HYPOTHESIS_PROFILE:-ci} $(PY) -m pytest -q -p no:cacheprovider

lint: $(DEV_STAMP)
	$(VENV)/bin/ruff check hybrid5dof tests examples benchmarks
	$(VENV)/bin/mypy

bench: $(DEV_STAMP)
	$(PY) benchmarks/_common.py
	for f in benchmarks/bench_*.py; do echo "== $$f"; $(PY) $$f || exit 1; done

urdf: $(CORE_STAMP)
	$(PY) -m hybrid5dof.machines.hybrid5dof.description
	$(PY) -m hybrid5dof.machines.five_bar.description

clean:
	rm -rf $(VENV) out .pytest_cache .hypothesis

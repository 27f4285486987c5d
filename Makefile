# Set-up is part of every target: `make demo` and `make test` work on a fresh clone.
PYTHON ?= python3.11
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed
BENCH_STAMP := $(VENV)/.installed-bench

.PHONY: demo test test-fast bench clean

$(PY):
	$(PYTHON) -m venv $(VENV)

$(STAMP): pyproject.toml | $(PY)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[dev]'
	touch $(STAMP)

$(BENCH_STAMP): pyproject.toml | $(PY)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[dev,bench]'
	touch $(BENCH_STAMP)

demo: $(STAMP)
	$(PY) -m drake_manip demo --out out

test: $(STAMP)
	$(PY) -m pytest -q

# The tests without the long simulations (marked slow in tests/conftest.py): under a minute.
test-fast: $(STAMP)
	$(PY) -m pytest -q -m "not slow"

# Speed against Drake's C++ controllers and bdsim; writes benchmarks/RESULTS.md (several minutes).
bench: $(BENCH_STAMP)
	MPLBACKEND=Agg $(PY) -m benchmarks.run

clean:
	rm -rf out .pytest_cache

# Set-up is part of every target: `make demo` and `make test` work on a fresh clone.
PYTHON ?= python3.11
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed
BENCH_STAMP := $(VENV)/.installed-bench
LAB_STAMP   := $(VENV)/.installed-lab

.PHONY: demo test test-fast bench notebooks clean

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

$(LAB_STAMP): $(STAMP)
	$(PY) -m pip install --quiet jupyterlab
	touch $(LAB_STAMP)

demo: $(STAMP)
	$(PY) -m drake_manip demo --out out

# The whole suite, one test file per worker on every core (pytest-xdist).
test: $(STAMP)
	$(PY) -m pytest -q -n auto --dist loadfile

# The tests without the long simulations (marked slow in tests/conftest.py): under a minute.
test-fast: $(STAMP)
	$(PY) -m pytest -q -n auto --dist loadfile -m "not slow"

# Speed against Drake's C++ controllers and bdsim; writes benchmarks/RESULTS.md (several minutes).
bench: $(BENCH_STAMP)
	MPLBACKEND=Agg $(PY) -m benchmarks.run

# JupyterLab in .venv, opened on the notebooks folder (its kernel is this .venv's Python).
notebooks: $(LAB_STAMP)
	$(PY) -m jupyterlab notebooks

clean:
	rm -rf out .pytest_cache

# halfcar: every target that runs the tool bootstraps .venv from pyproject.toml first.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed

.PHONY: test test-slow test-faults lint tables validation bode bench bench-six bench-fullcar figures catalogue events usage realcar fullcar limits all clean \
        docs docs-linkcheck docs-screenshots

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q -e '.[dev,dask]'
	touch $(STAMP)

# the fast suite on as many workers as the machine has cores (pytest-xdist, the dev extra)
test: $(STAMP)
	$(PY) -m pytest -q -n auto

test-slow: $(STAMP)
	$(PY) -m pytest -q -m slow

# real faults against real processes (issue 18): signals, full disks, a frozen Dask worker
test-faults: $(STAMP)
	$(PY) -m pytest -q -m faults

lint: $(STAMP)
	$(VENV)/bin/ruff check .
	$(VENV)/bin/mypy

# the paper's tables, the (N) rows by statistical linearisation (well under a minute)
tables: $(STAMP)
	MPLBACKEND=Agg $(PY) -m lti.app.reports.tables

# the time simulations that check the (N) rows and the linearisation (about 10 minutes)
validation: $(STAMP)
	MPLBACKEND=Agg $(PY) -m lti.app.reports.validation

bode: $(STAMP)
	MPLBACKEND=Agg $(PY) -m lti.app.reports.bode

bench: $(STAMP)
	MPLBACKEND=Agg $(PY) -m lti.app.bench

figures: $(STAMP)
	MPLBACKEND=Agg $(PY) -m lti.app.reports.figures

catalogue: $(STAMP)
	MPLBACKEND=Agg $(PY) -m lti.app.reports.catalogue

# bumps, potholes and a road joint: exact transients and the fluid simulator (about 15 s)
events: $(STAMP)
	MPLBACKEND=Agg $(PY) -m lti.app.reports.events

# S3b and the best catalogue network tuned on A10 and on a mixed profile (about 10 s)
usage: $(STAMP)
	MPLBACKEND=Agg $(PY) -m lti.app.reports.usage

# S0-S3b and the catalogue's best five on the real car's installation (about 3 minutes)
realcar: $(STAMP)
	MPLBACKEND=Agg $(PY) -m lti.app.reports.realcar

# the full car (issue 27): S0-S3b and the catalogue's best network under each road coherence,
# beside the half car, and a pothole under the left wheels (about 3 minutes)
fullcar: $(STAMP)
	MPLBACKEND=Agg $(PY) -m lti.app.reports.fullcar

# the full car's catalogue on 2 workers beside its estimate (issue 27; about 15 minutes)
# -> its section of reports/bench.md
bench-fullcar: $(STAMP)
	MPLBACKEND=Agg $(PY) -m lti.app.bench --only bench_fullcar_catalogue

# how good can any suspension be (issue 26): the active limit, the best positive-real strut
# of degrees 1-4 and the six-element catalogue (about 2 minutes, and 22 more on 2 cores for
# the catalogue unless its checkpoint in .cache/limits/ holds it)
limits: $(STAMP)
	MPLBACKEND=Agg $(PY) -m lti.app.reports.limits

# the whole six-element catalogue on 1 and 2 local workers and on a local Dask cluster, each
# beside its estimate (issue 26; about 90 minutes) -> its section of reports/bench.md
bench-six: $(STAMP)
	MPLBACKEND=Agg $(PY) -m lti.app.bench --only bench_catalogue6

all: tables validation bode figures catalogue events usage realcar fullcar limits bench

# the documentation site (issue 19): Sphinx from the docs extra, installed once into .venv
DOCS_STAMP := $(VENV)/.installed-docs
SPHINX     := MPLBACKEND=Agg PYTHONPATH=$(CURDIR) $(VENV)/bin/sphinx-build

$(DOCS_STAMP): $(STAMP) pyproject.toml
	$(PY) -m pip install -q -e '.[docs]'
	touch $(DOCS_STAMP)

# warnings are errors; the gallery (docs/examples) and the shown commands run on the way
docs: $(DOCS_STAMP)
	$(SPHINX) -b html -W --keep-going -q docs docs/_build/html
	@echo "docs: open docs/_build/html/index.html"

# the internal links: nitpicky (-n), every reference to lti.* and nonlinear.* must resolve
# (conf.py); external sites are not checked
docs-linkcheck: $(DOCS_STAMP)
	$(SPHINX) -n -b linkcheck -W --keep-going -q docs docs/_build/linkcheck

# headless-Chromium screenshots of a few built pages -> docs/_build/screenshots/*.png
docs-screenshots: docs
	docs/screenshots.sh

clean:
	rm -rf $(VENV) .pytest_cache .mypy_cache docs/_build docs/auto_examples docs/api/generated \
	    docs/sg_execution_times.rst

# Two commands do all set-up on a fresh machine: `make reproduce` and `make test`.
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
TEST_STAMP := $(VENV)/.installed-test
DOCS_STAMP := $(VENV)/.installed-docs

.PHONY: reproduce figures test lint bench docs release-check clean

$(BIN)/python:
	$(PY) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip

$(STAMP): pyproject.toml | $(BIN)/python
	$(BIN)/python -m pip install -q -e .
	touch $@

$(TEST_STAMP): pyproject.toml | $(BIN)/python
	$(BIN)/python -m pip install -q -e '.[test]'
	touch $@ $(STAMP)

$(DOCS_STAMP): pyproject.toml | $(BIN)/python
	$(BIN)/python -m pip install -q -e '.[docs]'
	touch $@ $(STAMP)

reproduce: $(STAMP)
	$(BIN)/hfwr reproduce

# docs/figures (embedded in the README) and docs/report_screenshot.png from a fresh reproduction
figures: $(STAMP)
	$(BIN)/python tools/docs_figures.py

lint: $(TEST_STAMP)
	$(BIN)/ruff check src tests benchmarks tools docs examples
	$(BIN)/mypy

test: $(TEST_STAMP)
	$(BIN)/ruff check src tests benchmarks tools docs examples
	$(BIN)/mypy
	$(BIN)/python -m pytest -n 2

bench: $(STAMP)
	$(BIN)/python benchmarks/run.py

# the documentation site into docs/_build/html: every warning is an error (docs/about.md);
# -E reads every page again, so a second build reports the warnings of unchanged pages too
# (an incremental build printed none and passed)
docs: $(DOCS_STAMP)
	$(BIN)/sphinx-build -E -W --keep-going -n -q -b html docs docs/_build/html
	@echo "docs: docs/_build/html/index.html"

# the release as a new user gets it: the wheel and the sdist, each in a fresh venv with pip's
# cache off (make test runs the wheel from pip's cache); tests/test_wheel.py
release-check: $(TEST_STAMP)
	HFWR_RELEASE_CHECK=1 $(BIN)/python -m pytest -n 0 tests/test_wheel.py

clean:
	rm -rf $(VENV) reproduce-out .pytest_cache .mypy_cache .ruff_cache
	rm -rf docs/_build docs/api docs/examples

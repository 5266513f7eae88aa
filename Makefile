# gearcore: `make run` brings every asset up to date (only what is stale is recomputed), `make test` runs the tests.
# Every target sets up .venv from requirements.lock first (once; again when the lock or
# pyproject.toml change).

PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
export DAGSTER_HOME := $(CURDIR)/.dagster_home
export GEARCORE_STORE ?= $(CURDIR)/data/store

.PHONY: run test ui bench lock clean-venv

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)

$(STAMP): requirements.lock pyproject.toml | $(BIN)/python
	$(BIN)/python -m pip install --quiet -r requirements.lock
	$(BIN)/python -m pip install --quiet --no-deps -e .
	touch $@

$(DAGSTER_HOME)/dagster.yaml: dagster.yaml
	mkdir -p $(DAGSTER_HOME)
	cp dagster.yaml $@

# Observes the sources, writes a virtual-rig campaign when the rig folder has none, then
# materialises only what is missing or stale (see pipelines/run.py) and prints the report path.
run: $(STAMP) $(DAGSTER_HOME)/dagster.yaml
	$(BIN)/python -m pipelines.run

# pytest exit 5 means no tests were collected: that is a failure, said out loud.
test: $(STAMP)
	@$(BIN)/python -m pytest -q; rc=$$?; \
	if [ $$rc -eq 5 ]; then echo "make test: pytest collected no tests" >&2; fi; exit $$rc

ui: $(STAMP) $(DAGSTER_HOME)/dagster.yaml
	$(BIN)/dagster dev -m pipelines.definitions

bench: $(STAMP)
	@for f in benchmarks/bench_*.py; do echo "# $$f"; $(BIN)/python $$f || exit 1; done

# Re-resolve the pins after changing the dependencies in pyproject.toml.
lock: | $(BIN)/python
	$(BIN)/python -m pip install --quiet -e .
	$(BIN)/python -m pip freeze --exclude-editable | grep -v -i '^gearcore' > requirements.lock

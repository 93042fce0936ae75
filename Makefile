# The two commands a team needs: `make demo` and `make test`. Both set everything up
# on a fresh machine (a .venv in the repo), so they are all CI and the README rely on.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
SEED   ?= 1
RUN_DIR ?= runs/demo-$(shell date +%Y%m%d-%H%M%S)

.PHONY: demo test lint bench install install-dev clean

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip

# Stamps re-run the install only when pyproject.toml changes.
$(VENV)/.installed: pyproject.toml | $(BIN)/python
	$(BIN)/python -m pip install -q -e .
	touch $@

$(VENV)/.installed-dev: pyproject.toml | $(BIN)/python
	$(BIN)/python -m pip install -q -e '.[dev]'
	touch $@ $(VENV)/.installed

# The example team package (examples/greeter) installed beside athome, as a team would.
$(VENV)/.installed-examples: examples/greeter/pyproject.toml $(VENV)/.installed-dev
	$(BIN)/python -m pip install -q --no-deps -e examples/greeter
	touch $@

install: $(VENV)/.installed
install-dev: $(VENV)/.installed-dev

demo: $(VENV)/.installed
	$(BIN)/athome run inspection --seed $(SEED) --record $(RUN_DIR)

lint: $(VENV)/.installed-dev
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .

test: lint $(VENV)/.installed-examples
	$(BIN)/python -m pytest
	$(BIN)/python -m pytest examples/greeter/tests

bench: $(VENV)/.installed-dev
	$(BIN)/python -m benchmarks

clean:
	rm -rf $(VENV) runs build *.egg-info

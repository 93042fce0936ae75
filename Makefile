# The two commands a team needs: `make demo` and `make test`. Both set everything up
# on a fresh machine (a .venv in the repo), so they are all CI and the README rely on.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
SEED   ?= 1
RUN_DIR ?= runs/demo-$(shell date +%Y%m%d-%H%M%S)

.PHONY: demo test lint bench install install-dev wheel-check clean pose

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

test: lint $(VENV)/.installed-examples $(VENV)/.installed-pose
	$(BIN)/python -m pytest
	$(BIN)/python -m pytest examples/greeter/tests

# A non-editable install must run on its own: build the wheel, install it (dependencies from
# pip's cache) into a fresh venv outside the repository, and run a trial from there.
WHEEL_DIR := build/wheel-check
wheel-check: $(VENV)/.installed-dev
	rm -rf $(WHEEL_DIR) && mkdir -p $(WHEEL_DIR)
	$(BIN)/python -m pip wheel -q --no-deps --no-build-isolation -w $(WHEEL_DIR) .
	$(PYTHON) -m venv $(WHEEL_DIR)/venv
	$(WHEEL_DIR)/venv/bin/python -m pip install -q $(WHEEL_DIR)/athome-*.whl
	cd $(WHEEL_DIR) && venv/bin/athome run inspection --seed 1 --quiet --json > run.txt
	tail -n 1 $(WHEEL_DIR)/run.txt | grep -q '"outcome":"SUCCESS"' \
	  || { echo "wheel-check: the installed wheel did not run inspection:"; cat $(WHEEL_DIR)/run.txt; exit 1; }
	@echo "wheel-check: the wheel installs and runs inspection"

# Optional: mediapipe's BlazePose for `athome describe` (docs/perception.md). Not an extra:
# mediapipe 0.10.21's metadata asks for numpy<2 and opencv-contrib-python, which clash with
# ours, so it goes in with --no-deps beside the four packages it needs at run time; the
# check fails unless exactly one OpenCV is installed afterwards. `make test` runs it too, so CI
# runs the BlazePose test on the real model.
pose: $(VENV)/.installed-pose

$(VENV)/.installed-pose: $(VENV)/.installed
	$(BIN)/python -m pip install -q --no-deps mediapipe==0.10.21 absl-py attrs flatbuffers 'protobuf<5'
	@n=$$($(BIN)/python -m pip list 2>/dev/null | grep -ci '^opencv'); \
	  [ "$$n" = 1 ] || { echo "pose: expected exactly one OpenCV package, found $$n"; exit 1; }
	$(BIN)/python -c "from skills.perception.photo.blazepose import load_blazepose as f; assert f(), 'mediapipe did not import'"
	@echo "pose: mediapipe BlazePose installed; athome describe reports COCO-18 keypoints"
	touch $@

bench: $(VENV)/.installed-dev
	$(BIN)/python -m benchmarks

clean:
	rm -rf $(VENV) runs build *.egg-info

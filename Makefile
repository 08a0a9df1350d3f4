# confiner: every set-up step lives here. `make demo` and `make test` work on a fresh machine.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
PYTEST_ARGS ?=

.PHONY: demo test test-all bench bench-curve lint verify tables study clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e ".[dev,fast,excel]"
	@echo "compiling the numba kernels (once per machine, ~20 s on 2 cores)"
	$(BIN)/python -c "from confiner import Config, simulate; simulate(Config().with_updates({'load.displacement': 0.05}))"
	touch $(STAMP)

demo: $(STAMP)  ## default simulation with plot and ParaView files into out/
	mkdir -p out
	$(BIN)/confiner simulate --plot out/demo.png --vtu out/demo.pvd --json > out/demo.json
	$(BIN)/python -c "import json; d = json.load(open('out/demo.json')); print('status', d['status'], '| lambda_d', round(d['lambda_d'], 5), '| height', round(d['height'], 5), '| %.1f s' % d['wall_time_s'])"
	@echo "wrote out/demo.json, out/demo.png, out/demo.pvd (+ VTU per load step)"

test: $(STAMP)  ## fast suite (slow studies deselected)
	$(BIN)/python -m pytest -m "not slow" $(PYTEST_ARGS)

test-all: $(STAMP)
	$(BIN)/python -m pytest $(PYTEST_ARGS)

bench: $(STAMP)
	$(BIN)/python benchmarks/startup.py
	$(BIN)/python benchmarks/lookup.py
	$(BIN)/python benchmarks/run.py

bench-curve: $(STAMP)  ## a 40-point master curve from scratch on 2 workers (~1.5 min)
	$(BIN)/python benchmarks/curve.py

CURVES := src/confiner/data/curves
TABLE_GRID := --low 0.0046 --per-decade 6 --workers 2

tables: $(STAMP)  ## rebuild the shipped master curves (~7 min on 2 cores; resumes from the checkpoints in data/curves/)
	-$(BIN)/confiner curve build $(TABLE_GRID) --checkpoint data/curves/axisymmetric.jsonl \
		--out $(CURVES)/axisymmetric-bonded-hemisphere-d0.5.tsv
	-$(BIN)/confiner curve build $(TABLE_GRID) --set model.kinematics=plane_strain \
		--checkpoint data/curves/plane_strain.jsonl --out $(CURVES)/plane_strain-bonded-hemisphere-d0.5.tsv
	-$(BIN)/confiner curve build $(TABLE_GRID) --set geometry.cell_shape=suspended_sphere \
		--checkpoint data/curves/axisymmetric-sphere.jsonl --out $(CURVES)/axisymmetric-sphere-d0.5.tsv

verify: $(STAMP)  ## tests + studies -> docs/verification.md (~15 min on 2 cores; CalculiX if installed)
	@command -v ccx >/dev/null || (command -v apt-get >/dev/null && [ "$$(id -u)" = 0 ] \
		&& apt-get install -y -q calculix-ccx >/dev/null) || echo "ccx not available: CalculiX check skipped"
	$(BIN)/python -m confiner.verify --workers 2

study: $(STAMP)  ## the seed thesis's identification study from the shipped curves
	$(BIN)/confiner study seed --out docs/seed_study.md

lint: $(STAMP)
	$(BIN)/ruff check src tests benchmarks examples studies
	$(BIN)/ruff format --check src tests benchmarks examples studies
	$(BIN)/mypy

clean:
	rm -rf out .pytest_cache build *.egg-info src/*.egg-info

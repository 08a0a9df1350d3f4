# confiner: every set-up step lives here. `make demo` and `make test` work on a fresh machine.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
PYTEST_ARGS ?=

.PHONY: demo test test-all bench bench-curve lint verify tables surfaces study docs clean browser screenshots

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e ".[dev,fast,excel]"
	@echo "compiling the numba kernels (once per machine, ~20 s on 2 cores)"
	$(BIN)/python -c "from confiner import Config, simulate; simulate(Config().with_updates({'load.displacement': 0.05}))"
	touch $(STAMP)

demo: $(STAMP)  ## default simulation, then the shipped example experiment identified, compared and reported, into out/
	mkdir -p out
	$(BIN)/confiner simulate --plot out/demo.png --vtu out/demo.pvd --force --json > out/demo.json
	$(BIN)/python -c "import json; d = json.load(open('out/demo.json')); print('status', d['status'], '| lambda_d', round(d['lambda_d'], 5), '| height', round(d['height'], 5), '| %.1f s' % d['wall_time_s'])"
	@echo "wrote out/demo.json, out/demo.png, out/demo.pvd (+ VTU per load step)"
	@echo "identifying the shipped synthetic example experiment (36 cells, 2 conditions, 3 dishes each)"
	$(BIN)/confiner example --out out/example_experiment.csv --force
	$(BIN)/confiner identify out/example_experiment.csv --out out/results.csv --force
	$(BIN)/confiner chart abacus --results out/results.csv --gels-kpa 5,15 --out out/abacus.png --force
	$(BIN)/confiner chart population --results out/results.csv --out out/population.png --force
	$(BIN)/confiner compare out/results.csv --reference control --chart out/comparison.png --force
	$(BIN)/confiner report out/results.csv --reference control --out out/report.html --force
	@echo "out/: demo.json, demo.png, demo.pvd (simulation); results.csv (identified example cells),"
	@echo "      abacus.png, population.png, comparison.png (charts); report.html (open in a browser)"

test: $(STAMP)  ## fast suite (slow studies deselected)
	@if [ "$$(id -u)" = 0 ]; then $(MAKE) --no-print-directory browser; fi
	$(BIN)/python -m pytest -m "not slow" $(PYTEST_ARGS)

browser:  ## headless Chromium for the browser tests (Debian's chromium + chromium-driver; as root)
	@if command -v chromium >/dev/null && command -v chromedriver >/dev/null; then :; \
	elif command -v apt-get >/dev/null && [ "$$(id -u)" = 0 ]; then \
		(apt-get install -y -q chromium chromium-driver >/dev/null 2>&1 || \
		 (apt-get update -q >/dev/null && apt-get install -y -q chromium chromium-driver >/dev/null)) \
		|| echo "chromium could not be installed: the browser tests will be skipped"; \
	else echo "no chromium/chromedriver (apt-get install chromium chromium-driver as root): the browser tests will be skipped"; fi

screenshots: $(STAMP) browser  ## the screenshots of docs/browser.md, taken by the browser tests
	CONFINER_SCREENSHOTS=docs/img $(BIN)/python -m pytest tests/web/test_browser.py -q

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
	-$(BIN)/confiner curve build --parameter cortex_tension --config data/curves/cortex_tension.toml \
		--per-decade 5 --workers 2 --checkpoint data/curves/cortex_tension.jsonl \
		--out $(CURVES)/axisymmetric-bonded-hemisphere-d0.5-cortex_shell-solid-cortex_tension.tsv

SURFACES := src/confiner/data/surfaces

surfaces: $(STAMP)  ## build the master surfaces (over P/E_gel, over h0/D0) from data/surfaces/*.toml (98 solves each: 10-25 min on 2 cores, the sphere 70 min on one; resumes from data/surfaces/*.jsonl)
	-for spec in data/surfaces/*.toml; do name=$$(basename $$spec .toml); \
		$(BIN)/confiner surface build $$spec --workers 2 --checkpoint data/surfaces/$$name.jsonl \
			--out $(SURFACES)/$$name.tsv --force; done

verify: $(STAMP)  ## tests + studies -> docs/verification.md (~35 min on 2 cores, ~20 of it the 3D acceptance solve; CalculiX if installed)
	@command -v ccx >/dev/null || (command -v apt-get >/dev/null && [ "$$(id -u)" = 0 ] \
		&& apt-get install -y -q calculix-ccx >/dev/null) || echo "ccx not available: CalculiX check skipped"
	$(BIN)/python -m confiner.verify --workers 2

study: $(STAMP)  ## the seed thesis's identification study from the shipped curves
	$(BIN)/confiner study seed --out docs/seed_study.md

docs: $(STAMP)  ## the documentation site into site/ (open site/index.html; warnings are errors)
	NO_MKDOCS_2_WARNING=1 $(BIN)/mkdocs build --strict

lint: $(STAMP)
	$(BIN)/ruff check src tests benchmarks examples studies
	$(BIN)/ruff format --check src tests benchmarks examples studies
	$(BIN)/mypy

clean:
	rm -rf out site .pytest_cache build *.egg-info src/*.egg-info

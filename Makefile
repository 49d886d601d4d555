# aeroflutter: every target reuses the project's own virtual environment (.venv).
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed

.PHONY: venv derive check-generated test demo audit bench clean reproduce

venv: $(STAMP)

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[derive,plot,test,sweep]'
	touch $(STAMP)

derive: venv
	$(PY) -m derivations --out generated

check-generated: venv
	$(PY) -m derivations --check generated

test: venv
	$(PY) -m pytest -q

demo: venv
	$(VENV)/bin/aeroflutter threedof boundaries --preset seed-baseline --v-max 100 \
		--plot build/demo/root_locus_seed_baseline.png
	$(VENV)/bin/aeroflutter lb fixed-point --theta0-deg 10 --mach 0.3 --omega-bar 0.6 --mu 20
	$(VENV)/bin/aeroflutter lb forced --theta-deg 10 --k 0.05 0.1 0.15 0.2 \
		--plot build/demo/forced_errors_theta10.png
	$(VENV)/bin/aeroflutter flutter pitchplunge --preset hodges-pierce --method eig --option aero=peters --plot build/demo/tutorial_vg_peters.png

audit: venv
	$(PY) -m derivations.audit --out build

# the size of the scale group (bench/scale.py): small by default (a minute or two); `make
# bench SCALE=full` for the 200 x 200 region map and 10^4 samples (12 to 30 min on 2 cores)
SCALE ?= small
bench: venv
	$(PY) -m pip install --quiet -e '.[bench]' || echo "bench: the bench extra (jax) is not installed: its rows are skipped"
	$(PY) bench/run.py --out build/bench.json --scale-size $(SCALE)

clean:
	rm -rf build

# regenerate the committed reproduction reports (docs/reproduction/seed00N.md + figures)
reproduce: venv
	$(VENV)/bin/aeroflutter reproduce seed000 --out docs/reproduction --force
	mv docs/reproduction/report.md docs/reproduction/seed000.md
	$(VENV)/bin/aeroflutter reproduce seed001 --out docs/reproduction --force

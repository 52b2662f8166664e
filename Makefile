# The workbench's commands.  Each target sets up .venv from the lock file first, so a
# fresh clone needs only python3 and make.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed
OUT    := out

.PHONY: setup test test-fast lint reproduce bench notebooks lock clean

# pytest-xdist workers: one per core (2 on the CI machine); tests marked with an
# xdist_group go to one worker (--dist loadgroup), so a group's expensive fixture (the
# simulated claims under the perturbation family) is computed once
WORKERS ?= auto

$(STAMP): requirements.lock pyproject.toml
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --disable-pip-version-check -r requirements.lock
	$(PY) -m pip install --quiet --disable-pip-version-check --no-deps --no-build-isolation -e .
	touch $(STAMP)

setup: $(STAMP)

## make test: the verification suite (hypothesis profile "ci" when CI is set)
test: setup
	$(PY) -m pytest -n $(WORKERS) --dist loadgroup --durations=15

## make test-fast: skip the slow markers
test-fast: setup
	$(PY) -m pytest -n $(WORKERS) --dist loadgroup -m "not slow"

## make fuzz: the check-sdc fuzzer with many random files (FUZZ_EXAMPLES, default 1000)
FUZZ_EXAMPLES ?= 1000
.PHONY: fuzz
fuzz: setup
	FUZZ_EXAMPLES=$(FUZZ_EXAMPLES) $(PY) -m pytest -p no:cacheprovider -q tests/analysis/sdc/test_fuzz.py

## make soundness: check-sdc against an exact oracle on many random models
## (SOUNDNESS_MODELS, default 2000) -> out/soundness.json; exit 1 on any false proof
SOUNDNESS_MODELS ?= 2000
.PHONY: soundness
soundness: setup
	$(PY) tests/soundness/run.py --models $(SOUNDNESS_MODELS) --out $(OUT)/soundness.json

## make lint: ruff's linter, its formatter (checked on the generic engines) and mypy on
## the generic engines (all configured in pyproject.toml).
## mypy reads the three folders as the packages they install as (vehicle_workbench.*)
## through a tree of links in .venv, since the editable install maps folders to names.
TYPED := $(VENV)/typed
GENERIC := proofs/infra proofs/intervals proofs/controllability \
           sim/solvers analysis/sdc analysis/lmi analysis/ledger analysis/falsify
lint: setup
	$(VENV)/bin/ruff check .
	$(VENV)/bin/ruff format --check $(GENERIC)
	mkdir -p $(TYPED)/vehicle_workbench
	for d in proofs sim analysis; do ln -sfn "$(CURDIR)/$$d" "$(TYPED)/vehicle_workbench/$$d"; done
	MYPYPATH=$(TYPED) $(VENV)/bin/mypy

## make reproduce: run the claims ledger and write out/report.md and out/claims.json
reproduce: setup
	$(VENV)/bin/workbench verify --report $(OUT)/ --json $(OUT)/claims.json

## make bench: benchmarks as ratios against a baseline of the same run -> out/bench.json
## (QUICK=1: every benchmark on small sizes, one repetition; CI runs it so none rots)
QUICK ?=
bench: setup
	$(PY) -m vehicle_workbench.analysis.bench --out $(OUT)/bench.json $(if $(QUICK),--quick,)

## make notebooks: regenerate notebooks/*.ipynb (executed) from their jupytext twins
notebooks: setup
	$(PY) -m vehicle_workbench.analysis.notebooks

## make lock: re-pin requirements.lock from the current .venv
lock:
	$(PY) -m pip freeze --all --exclude-editable | grep -v -E '^(vehicle-sdre-workbench|pip)==' > requirements.lock

clean:
	rm -rf $(OUT) .pytest_cache .hypothesis

# Two commands set everything up on a fresh machine: `make run` and `make test`.
# Both install from requirements.lock (every version pinned, every file hashed).
PYTHON ?= python3
VENV   ?= .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
LOCK   := requirements.lock
UV     := uv==0.13.15

.PHONY: run test test-all test-latest lint format bench clean rl lock

$(STAMP): pyproject.toml $(LOCK)
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade 'pip>=23.1'
	$(BIN)/python -m pip install --quiet --require-hashes -r $(LOCK)
	$(BIN)/python -m pip install --quiet --no-deps --no-build-isolation -e .
	touch $(STAMP)

run: $(STAMP)
	$(BIN)/acromonk run

# The RL extra (acromonk rl train|export). torch first, pinned: its CPU wheel, not a CUDA one.
rl: $(STAMP)
	$(BIN)/python -m pip install --quiet torch==2.13.0
	$(BIN)/python -m pip install --quiet -e '.[rl]'

lint: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .

format: $(STAMP)
	$(BIN)/ruff check --fix .
	$(BIN)/ruff format .

test: lint
	$(BIN)/python -m pytest -m "not slow" -n 2

test-all: lint
	$(BIN)/python -m pytest -n 2

# Re-resolve the lock from pyproject's ranges (newest releases that satisfy them).
lock: $(STAMP)
	$(BIN)/python -m pip install --quiet '$(UV)'
	$(BIN)/uv pip compile pyproject.toml --extra test --universal --python-version 3.10 \
		--generate-hashes --upgrade --quiet -o $(LOCK)

# The newest releases pyproject admits, in a venv of their own; reports, never gates CI.
test-latest:
	rm -rf .venv-latest
	$(PYTHON) -m venv .venv-latest
	.venv-latest/bin/python -m pip install --quiet --upgrade pip
	.venv-latest/bin/python -m pip install --quiet --upgrade -e '.[test]'
	.venv-latest/bin/python -m pip list --format=freeze | grep -iE '^(mujoco|rerun-sdk|numpy|pin|casadi|moteus|py-trees)=='
	.venv-latest/bin/python -m pytest -m "not slow" -n 2 -p no:cacheprovider

bench: $(STAMP)
	for b in benchmarks/bench_*.py; do $(BIN)/python $$b || exit 1; done

clean:
	rm -rf $(VENV) .venv-latest build dist .pytest_cache .ruff_cache

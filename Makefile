# The two set-up commands of the README: `make run` starts the system, `make test` runs the tests.
# Both build the virtual environment on first use.
PYTHON ?= python3
VENV ?= .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed-stamp

.PHONY: run test bench train clean-venv

$(STAMP): requirements.txt requirements-runtime.txt pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --disable-pip-version-check -r requirements.txt
	$(PY) -m pip install -q --disable-pip-version-check --no-deps -e .
	touch $(STAMP)

run: $(STAMP)
	$(VENV)/bin/w2w run

test: $(STAMP)
	$(PY) -m pytest -q

bench: $(STAMP)
	$(PY) benchmarks/plan_bench.py
	$(PY) benchmarks/translate_bench.py

train: $(STAMP)
	$(VENV)/bin/w2w train

clean-venv:
	rm -rf $(VENV)

# The two set-up commands of the README: `make run` starts the system, `make test` runs the tests.
# Both build what they need on first use: the virtual environment, the page's web libraries
# (npm, served locally), and for the tests Debian's Chromium (never a browser download).
PYTHON ?= python3
VENV ?= .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed-stamp
WEB := services/ui/web
JS := tests/js

.PHONY: run test lint bench train web debian clean-venv

$(STAMP): requirements.txt requirements-runtime.txt requirements-torch.txt pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --disable-pip-version-check -r requirements.txt
	$(PY) -m pip install -q --disable-pip-version-check -r requirements-torch.txt
	$(PY) -m pip install -q --disable-pip-version-check --no-deps -e .
	touch $(STAMP)

$(WEB)/node_modules/.stamp: $(WEB)/package.json $(WEB)/package-lock.json
	cd $(WEB) && npm ci --no-audit --no-fund
	touch $@

$(JS)/node_modules/.stamp: $(JS)/package.json $(JS)/package-lock.json
	cd $(JS) && npm ci --no-audit --no-fund
	touch $@

web: $(WEB)/node_modules/.stamp

# Tests use Debian's packages: Chromium for the browser tests (never a browser download),
# iproute2 for the shore-link test's network namespaces, espeak-ng to speak the spoken cases to
# the recognisers. Where they cannot be installed those tests skip and say so.
DEBIAN_NEEDS := chromium:chromium ip:iproute2 espeak-ng:espeak-ng
debian:
	@missing=""; for pair in $(DEBIAN_NEEDS); do cmd=$${pair%%:*}; pkg=$${pair#*:}; \
	  command -v $$cmd >/dev/null 2>&1 || missing="$$missing $$pkg"; done; \
	if [ -n "$$missing" ]; then \
	  { command -v apt-get >/dev/null 2>&1 && apt-get update -qq && \
	    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $$missing fonts-dejavu-core; } \
	  || echo "note: could not install$$missing; the tests that need them will skip"; fi

run: $(STAMP) web
	$(VENV)/bin/w2w run

# ruff over the repository, mypy --strict over shared/ (both configured in pyproject.toml)
lint: $(STAMP)
	$(PY) -m ruff check .
	$(PY) -m mypy

test: lint web debian $(JS)/node_modules/.stamp
	$(PY) -m pytest -q

bench: $(STAMP)
	$(PY) benchmarks/plan_bench.py
	$(PY) benchmarks/translate_bench.py
	$(PY) benchmarks/bus_bench.py
	$(PY) benchmarks/draft_bench.py
	$(PY) benchmarks/load_bench.py

train: $(STAMP)
	$(VENV)/bin/w2w train

clean-venv:
	rm -rf $(VENV)

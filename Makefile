# cone_mj: `make run` and `make test` set everything up on a fresh machine.
PYTHON ?= python3
VENV   ?= .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed-stamp
# Debian packages for offscreen MuJoCo rendering with software Mesa (EGL)
EGL_PKGS := libegl1 libegl-mesa0 libgl1-mesa-dri libglx-mesa0 libgles2
SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)

LOCK   := lock/requirements.txt
UV_VERSION := 0.13.15

.PHONY: run test test-gpu setup check-lock lock bless system-deps bench lint docs clean

# the first run: CONE and CNE at protocol quick, the report with the baselines, the fittest team filmed
run: setup
	$(PY) -m cone_mj.campaign.first_run

# the tests on every core (pytest-xdist; a file's tests stay on one worker); TEST_WORKERS=0 runs them in one process
TEST_WORKERS ?= auto
test: setup
	$(PY) -m pytest -n $(TEST_WORKERS) --dist loadfile

# eval=warp's physics tests on MuJoCo Warp's CPU device (kernels compile on first use: minutes); .ci/run runs it after make test
test-gpu: setup
	CONE_MJ_WARP_TESTS=1 $(PY) -m pytest -m gpu

# Installs exactly the lock (docs/reproducibility.md), then checks the venv still matches it.
setup: $(STAMP)
	@$(PY) lock/check.py $(LOCK)

$(STAMP): pyproject.toml $(LOCK)
	@$(PYTHON) lock/check.py --python-only
	@$(MAKE) --no-print-directory system-deps
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -r $(LOCK)
	$(PY) -m pip install --quiet --no-deps -e .
	@touch $(STAMP)

check-lock:
	@$(PY) lock/check.py $(LOCK)

# Re-resolves the lock on purpose: newest releases within pyproject.toml's ranges and lock/pins.in's pins.
lock:
	@$(PYTHON) lock/check.py --python-only
	@[ -x $(VENV)/bin/uv ] || { $(PYTHON) -m venv $(VENV) && $(PY) -m pip install --quiet uv==$(UV_VERSION); }
	$(VENV)/bin/uv pip compile pyproject.toml --extra dev --extra gpu --extra rl --extra es --extra docs \
		-c lock/pins.in --find-links /opt/wheels --universal --python-version 3.11 --upgrade --quiet -o $(LOCK)
	@echo "lock: wrote $(LOCK); run make setup, then make test (the golden run says whether results changed)"

# Installs the EGL/Mesa libraries with apt-get when they are missing.
system-deps:
	@if ! ldconfig -p | grep -q 'libEGL_mesa.so.0' || ! ls /usr/lib/*/dri/swrast_dri.so >/dev/null 2>&1; then \
		echo "installing EGL/Mesa for offscreen rendering: $(EGL_PKGS)"; \
		$(SUDO) apt-get update -qq && DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq --no-install-recommends $(EGL_PKGS); \
	fi

bench: setup
	$(PY) benchmarks/throughput.py

# ruff's checks (line length 110 included) and its formatting, on every Python file of the repository
lint: setup
	$(VENV)/bin/ruff check .
	$(VENV)/bin/ruff format --check .

# The documentation site (mkdocs.yml) into site/ with --strict: a broken link, a page missing from the nav
# or an API name the code no longer has fails it. Without the docs extra: one line saying how to install it.
DOCS_MISSING = $(shell $(PY) -c "import mkdocs, material, mkdocstrings_handlers.python" >/dev/null 2>&1 \
	|| echo 1)
DOCS_INSTALL := make docs needs the docs extra (mkdocs): run make setup, or pip install -e '.[docs]'
docs: $(STAMP)
	$(if $(DOCS_MISSING),$(error $(DOCS_INSTALL)))
	NO_MKDOCS_2_WARNING=1 $(PY) -m mkdocs build --strict

clean:
	rm -rf $(VENV) .pytest_cache .ruff_cache site

# Re-blesses the golden runs (tests/golden/*.json) after a wanted change of numbers (docs/reproducibility.md).
bless: setup
	$(PY) tests/test_golden.py --bless

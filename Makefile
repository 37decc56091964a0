# cone_mj: `make run` and `make test` set everything up on a fresh machine.
PYTHON ?= python3
VENV   ?= .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed-stamp
# Debian packages for offscreen MuJoCo rendering with software Mesa (EGL)
EGL_PKGS := libegl1 libegl-mesa0 libgl1-mesa-dri libglx-mesa0 libgles2
SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)

.PHONY: run test setup system-deps bench lint clean

run: setup
	$(PY) -m cone_mj

test: setup
	$(PY) -m pytest

setup: $(STAMP)

$(STAMP): pyproject.toml
	@$(MAKE) --no-print-directory system-deps
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[dev]'
	@touch $(STAMP)

# Installs the EGL/Mesa libraries with apt-get when they are missing.
system-deps:
	@if ! ldconfig -p | grep -q 'libEGL_mesa.so.0' || ! ls /usr/lib/*/dri/swrast_dri.so >/dev/null 2>&1; then \
		echo "installing EGL/Mesa for offscreen rendering: $(EGL_PKGS)"; \
		$(SUDO) apt-get update -qq && DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq --no-install-recommends $(EGL_PKGS); \
	fi

bench: setup
	$(PY) benchmarks/throughput.py

lint: setup
	$(VENV)/bin/ruff check cone_mj tests benchmarks

clean:
	rm -rf $(VENV) .pytest_cache .ruff_cache

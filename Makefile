# Two commands do everything on a fresh machine (only Python 3.11+, git and apt present):
#   make demo   installs seamujoco into .venv and runs the main job on a ready scenario
#               (scenarios/quick.toml: CSVs, summary.json and plots in out/quick)
#   make test   installs seamujoco with its test tools into .venv and runs the tests
PYTHON ?= python3
VENV   ?= .venv
BIN    := $(VENV)/bin
OUT    ?= out

.PHONY: demo test test-slow install debs clean

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)

install: $(BIN)/python debs
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[dev,cosim]'

# Debian packages, each said before it is installed, nothing already there upgraded, the
# package lists refreshed only if needed: libosmesa6, the off-screen OpenGL of the renders;
# libtbb12, which ecos (the cross-engine co-simulation test, make test-slow) links
define deb
	@ldconfig -p | grep -q $(1) || { command -v apt-get >/dev/null && { \
	  sudo=$$([ "$$(id -u)" = 0 ] || echo sudo); \
	  echo "installing $(2) ($(3)) with apt-get"; \
	  $$sudo apt-get install -y -q --no-upgrade $(2) >/dev/null 2>&1 || \
	  { $$sudo apt-get update -q >/dev/null && \
	    $$sudo apt-get install -y -q --no-upgrade $(2) >/dev/null; }; }; } || \
	  echo "note: install $(2) for $(3)"
endef

debs:
	$(call deb,libOSMesa,libosmesa6,off-screen OpenGL for the renders: MUJOCO_GL=osmesa)
	$(call deb,libtbb.so.12,libtbb12,the ecos co-simulation engine of the cross-engine test)

demo: install
	mkdir -p $(OUT)
	$(BIN)/seamujoco run scenarios/quick.toml --out $(OUT)/quick --force

# the cosim extra is installed here: its tests fail, not skip, if it is missing; OpenBLAS
# single-threaded as the seamujoco command has it (seamujoco.cli.main: the FMUs' engines
# step them in threads of their own)
test: install
	OPENBLAS_NUM_THREADS=1 SEAMUJOCO_REQUIRE_COSIM=1 $(BIN)/python -m pytest -q -n 2 -m "not slow" $(PYTEST_ARGS)

# the heavy physics checks marked slow (CI runs them after make test: .ci/run)
test-slow: install
	OPENBLAS_NUM_THREADS=1 SEAMUJOCO_REQUIRE_COSIM=1 $(BIN)/python -m pytest -q -n 2 -m slow $(PYTEST_ARGS)

clean:
	rm -rf $(VENV) $(OUT) .pytest_cache .ruff_cache

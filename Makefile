# The two commands of the README: `make demo` and `make test`. Both install what is missing first.
VENV      ?= .venv
PY        := $(VENV)/bin/python
CPP_BUILD ?= build/cpp
JOBS      ?= $(shell nproc)

.PHONY: setup demo test test-cpp test-python docs bench stubs lint clean

setup:
	@bash scripts/setup.sh

demo: setup
	$(PY) -m taskwrench demo --out build/demo

# GoogleTest through ctest, then pytest. The C++ tests build in their own CMake tree.
test: setup test-cpp test-python

test-cpp:
	cmake -S . -B $(CPP_BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release \
	      -DTASKWRENCH_BUILD_PYTHON=OFF -DTASKWRENCH_BUILD_TESTS=ON
	cmake --build $(CPP_BUILD) -j $(JOBS)
	ctest --test-dir $(CPP_BUILD) --output-on-failure -j $(JOBS)

test-python:
	$(PY) -m pytest tests/python

# The documentation site, build/docs/html/index.html: notebooks and executable pages run, a
# `taskwrench reproduce --quick` run for the figures (kept in build/docs/reproduce), warnings are
# errors. make test runs a fast build of it without execution (tests/python/test_docs.py).
docs: setup
	$(PY) -m sphinx -W --keep-going -b html -d build/docs/doctrees docs build/docs/html

bench: setup
	$(PY) benchmarks/bench_core.py
	$(PY) benchmarks/bench_plan.py
	$(PY) benchmarks/bench_resample_coverage.py

# Regenerate the typing stub of the native module (checked by tests/python/test_stubs.py).
stubs: setup
	$(PY) -m taskwrench._stubs python/taskwrench

lint: setup
	$(VENV)/bin/ruff check python tests benchmarks scripts
	$(VENV)/bin/ruff format --check python tests benchmarks scripts

clean:
	rm -rf build $(VENV) python/taskwrench/*.so

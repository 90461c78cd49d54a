# The two commands of the README: `make demo` and `make test`. Both install what is missing first:
# `make demo` the lean set (build packages, core Python dependencies), `make test` everything.
VENV      ?= .venv
PY        := $(VENV)/bin/python
CPP_BUILD ?= build/cpp
JOBS      ?= $(shell nproc)

.PHONY: setup setup-demo demo test test-fast test-cpp test-python test-clang docs bench stubs \
        lint clean fuzz sanitize assets wheel sdist wheel-check sdist-check

# Everything: every Debian list, the editable package with its test extras.
setup:
	@bash scripts/setup.sh

# The lean path: the build packages (debian-packages.txt) and `pip install -e .` (core only).
setup-demo:
	@bash scripts/setup.sh --demo

demo: setup-demo
	$(PY) -m taskwrench demo --out build/demo --force

# GoogleTest through ctest, then pytest. The C++ tests build in their own CMake tree.
test: setup test-cpp test-python

# The quick loop while editing: every Python test not marked slow (no notebook, no reproduce
# run; see the `slow` marker in pyproject.toml), fuzz tier included. Under 4 minutes on 2 cores.
# The C++ suite is left out (its build tree alone takes minutes from scratch): make test-cpp.
test-fast: setup
	$(PY) -m pytest tests/python -m "not slow"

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

# A longer fuzz campaign than the one in `make test`: SEED and CASES (per target) are arguments,
# TARGETS a comma-separated subset. Prints a table per target and every finding.
SEED    ?= 1
CASES   ?= 500
TARGETS ?=
fuzz: setup
	$(PY) tests/python/fuzz/campaign.py --seed $(SEED) --cases $(CASES) $(if $(TARGETS),--targets $(TARGETS))

# The C++ library and its GoogleTest suite built with AddressSanitizer and UndefinedBehaviorSanitizer
# in their own tree, then ctest. Any report fails the run (halt_on_error, no recovery from UBSan).
SAN_BUILD ?= build/sanitize
SAN_FLAGS := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g -O1
sanitize:
	cmake -S . -B $(SAN_BUILD) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	      -DTASKWRENCH_BUILD_PYTHON=OFF -DTASKWRENCH_BUILD_TESTS=ON \
	      -DCMAKE_CXX_FLAGS="$(SAN_FLAGS)" -DCMAKE_C_FLAGS="$(SAN_FLAGS)" \
	      -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
	      -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined"
	cmake --build $(SAN_BUILD) -j $(JOBS)
	ASAN_OPTIONS=detect_leaks=1:halt_on_error=1:abort_on_error=1 \
	UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	ctest --test-dir $(SAN_BUILD) --output-on-failure -j $(JOBS)

# The execution tests built with clang in their own tree: the golden perturbation draws and the
# protocol must give the same numbers whichever compiler CMake picks (CI runs it).
CLANG_BUILD ?= build/clang
test-clang: setup
	CXX=clang++ cmake -S . -B $(CLANG_BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release \
	      -DTASKWRENCH_BUILD_PYTHON=OFF -DTASKWRENCH_BUILD_TESTS=ON
	cmake --build $(CLANG_BUILD) -j $(JOBS) --target taskwrench_execution_tests
	ctest --test-dir $(CLANG_BUILD) --output-on-failure -j $(JOBS) -R '^Exec'

bench: setup
	$(PY) benchmarks/bench_core.py
	$(PY) benchmarks/bench_plan.py
	$(PY) benchmarks/bench_resample_coverage.py
	$(PY) benchmarks/bench_hand_coverage.py

# Regenerate the typing stub of the native module (checked by tests/python/test_stubs.py).
stubs: setup
	$(PY) -m taskwrench._stubs python/taskwrench

# Regenerate the bundled hands and objects in assets/ (checked by tests/python/test_asset_meshes.py).
assets: setup
	$(PY) scripts/make_assets.py
	$(PY) scripts/make_task_assets.py

# A self-contained manylinux wheel in dist/ (scikit-build-core in the editable install's build
# tree, auditwheel, the grafted libraries' licences), then a check of it in a fresh venv outside
# the checkout with the core dependencies only (scripts/check_wheel.sh).
wheel: setup-demo
	@bash scripts/build_wheel.sh

wheel-check: wheel
	@bash scripts/check_wheel.sh

# The source distribution in dist/; sdist-check builds a wheel from it (a fresh tree, the
# compiler cache) and compares its file list and contents with the wheel of make wheel.
sdist: setup-demo
	@bash scripts/build_sdist.sh

sdist-check: sdist wheel
	@bash scripts/build_sdist.sh --check

lint: setup
	$(VENV)/bin/ruff check python tests benchmarks scripts
	$(VENV)/bin/ruff format --check python tests benchmarks scripts

clean:
	rm -rf build dist $(VENV) python/taskwrench/*.so

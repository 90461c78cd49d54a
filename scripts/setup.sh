#!/usr/bin/env bash
# Installs whatever the project needs and is missing, then exits. Safe to run again: each step
# checks first, so a second run takes seconds.
#
#   scripts/setup.sh [--test]   everything (the default; make setup, make test, CI)
#   scripts/setup.sh --demo     the lean path (make demo, make wheel, make sdist)
#
#   1. Debian packages (apt-get; needs root or sudo): debian-packages.txt (the toolchain and the
#      C++ libraries) in both modes; debian-packages-test.txt (GoogleTest) and
#      debian-packages-docs.txt (doxygen, chromium) with --test only
#   2. a virtual environment in .venv with the build tools
#   3. the package itself, editable: `pip install -e .` (the core dependencies) with --demo,
#      `pip install -e ".[test]"` (every extra and the test tools) with --test
# The stamp ($VENV/.taskwrench-installed) records which extras were installed, so a later
# --test after a --demo install upgrades it, and a --demo after a --test install keeps it.
set -euo pipefail
cd "$(dirname "$0")/.."

mode=test
for arg in "$@"; do
  case "$arg" in
    --demo) mode=demo ;;
    --test) mode=test ;;
    -h | --help) sed -n '2,16p' "$0"; exit 0 ;;
    *) echo "setup: unknown option $arg (expected --demo or --test)" >&2; exit 2 ;;
  esac
done

# One set-up at a time (several shells or engineers may share this checkout).
mkdir -p build
exec 9>build/.setup.lock
flock 9

PYTHON=${PYTHON:-python3}
VENV=${VENV:-.venv}
STAMP="$VENV/.taskwrench-installed"

# --- 1. Debian packages -----------------------------------------------------------------------
lists=(debian-packages.txt)
[ "$mode" = demo ] || lists+=(debian-packages-test.txt debian-packages-docs.txt)
mapfile -t packages < <(sed -e 's/#.*//' -e 's/[[:space:]]//g' "${lists[@]}" | grep -v '^$')
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing Debian packages: ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# --- 2. virtual environment -------------------------------------------------------------------
if [ ! -x "$VENV/bin/python" ]; then
  echo "setup: creating $VENV"
  "$PYTHON" -m venv "$VENV"
fi
PIP="$VENV/bin/python -m pip"

# --- 3. the package ---------------------------------------------------------------------------
# The stamp: a first line "extras=<what was installed>" (empty: the core only), then the list of
# Python modules the editable install mapped. A stamp without that line is from before the
# modes, when every install had the test extras.
if [ "$mode" = demo ]; then want_extras=""; spec="."; else want_extras="test"; spec=".[test]"; fi
have_extras=none
if [ -f "$STAMP" ]; then
  first=$(head -n 1 "$STAMP")
  case "$first" in extras=*) have_extras=${first#extras=} ;; *) have_extras=test ;; esac
fi
stamp_files=$(sed -e '/^extras=/d' "$STAMP" 2>/dev/null || true)

needs_install=0
[ -f "$STAMP" ] || needs_install=1
# The extras: test covers everything; the core is enough only for --demo.
if [ "$have_extras" != test ] && [ "$want_extras" = test ]; then needs_install=1; fi
if [ "$needs_install" -eq 0 ]; then
  # Reinstall when the build inputs changed since the last install (the stamp is older).
  newer=$(find pyproject.toml CMakeLists.txt cpp bindings assets -newer "$STAMP" -type f 2>/dev/null | head -n 1)
  [ -z "$newer" ] || needs_install=1
fi
# The editable install maps the package's files as they were when it was made: a new module
# needs a reinstall too (edits to existing ones do not).
python_files=$(find python -name '*.py' | sort)
if [ "$needs_install" -eq 0 ] && [ "$python_files" != "$stamp_files" ]; then
  needs_install=1
fi
if [ "$needs_install" -eq 1 ]; then
  # A --demo run after a --test install keeps the extras it has (a reinstall must not lose them).
  if [ "$mode" = demo ] && [ "$have_extras" = test ]; then want_extras=test; spec=".[test]"; fi
  what="the core dependencies only"
  [ -z "$want_extras" ] || what="the $want_extras extras"
  echo "setup: installing taskwrench (editable, $what)"
  # Build tools live in the venv so that rebuilds are incremental (no build isolation).
  if ! "$VENV/bin/python" -c "import scikit_build_core, pybind11, ninja, cmake" 2>/dev/null; then
    $PIP install -q --upgrade pip
    $PIP install -q "scikit-build-core>=0.10" "pybind11>=2.12" "cmake>=3.24" "ninja"
  fi
  $PIP install -q --no-build-isolation -e "$spec"
  printf 'extras=%s\n%s' "$want_extras" "$python_files" > "$STAMP"
fi

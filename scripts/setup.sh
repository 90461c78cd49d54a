#!/usr/bin/env bash
# Installs whatever the project needs and is missing, then exits. Safe to run again: each step
# checks first, so a second run takes seconds.
#   1. Debian packages listed in debian-packages.txt (apt-get; needs root or sudo)
#   2. a virtual environment in .venv with the build tools
#   3. the package itself, editable, with the test extras
set -euo pipefail
cd "$(dirname "$0")/.."

# One set-up at a time (several shells or engineers may share this checkout).
mkdir -p build
exec 9>build/.setup.lock
flock 9

PYTHON=${PYTHON:-python3}
VENV=${VENV:-.venv}
STAMP="$VENV/.taskwrench-installed"

# --- 1. Debian packages -----------------------------------------------------------------------
mapfile -t packages < <(sed -e 's/#.*//' -e 's/[[:space:]]//g' debian-packages.txt | grep -v '^$')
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
# Reinstall only when the build inputs changed since the last install (the stamp is older).
needs_install=0
[ -f "$STAMP" ] || needs_install=1
if [ "$needs_install" -eq 0 ]; then
  newer=$(find pyproject.toml CMakeLists.txt cpp bindings assets -newer "$STAMP" -type f 2>/dev/null | head -n 1)
  [ -z "$newer" ] || needs_install=1
fi
# The editable install maps the package's files as they were when it was made: a new module
# needs a reinstall too (edits to existing ones do not).
python_files=$(find python -name '*.py' | sort)
if [ "$needs_install" -eq 0 ] && [ "$python_files" != "$(cat "$STAMP" 2>/dev/null)" ]; then
  needs_install=1
fi
if [ "$needs_install" -eq 1 ]; then
  echo "setup: installing taskwrench (editable, with test extras)"
  # Build tools live in the venv so that rebuilds are incremental (no build isolation).
  if ! "$VENV/bin/python" -c "import scikit_build_core, pybind11, ninja, cmake" 2>/dev/null; then
    $PIP install -q --upgrade pip
    $PIP install -q "scikit-build-core>=0.10" "pybind11>=2.12" "cmake>=3.24" "ninja"
  fi
  $PIP install -q --no-build-isolation -e ".[test]"
  printf '%s' "$python_files" > "$STAMP"
fi

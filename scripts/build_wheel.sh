#!/usr/bin/env bash
# make wheel: a self-contained manylinux wheel in dist/.
#   1. scikit-build-core builds the wheel (Release) in build/{wheel_tag}, the tree the editable
#      install (make setup) already built, so an unchanged tree costs seconds; ccache covers the
#      rest (CMakeLists.txt).
#   2. auditwheel repairs it: the shared libraries it links (Bullet, assimp, Qhull, urdfdom, ...)
#      are grafted under taskwrench.libs/ and stripped (--strip); the tag becomes manylinux_2_X.
#   3. scripts/wheel_licenses.py puts the grafted libraries' licence texts into its metadata.
# Prints the wheel's name, size and the time of each step.
set -euo pipefail
cd "$(dirname "$0")/.."
VENV=${VENV:-.venv}
PY="$VENV/bin/python"
RAW=build/wheel/raw
export PATH="$(cd "$VENV/bin" && pwd):$PATH"   # the venv's patchelf (auditwheel needs >= 0.14.5)

# The same build tree as the editable install: one build at a time (scripts/setup.sh's lock).
mkdir -p build dist
exec 9>build/.setup.lock
flock 9

# Wheel tools (PyPI): Debian's patchelf 0.14.3 is older than auditwheel accepts.
if ! "$PY" -c "import auditwheel" 2>/dev/null || [ ! -x "$VENV/bin/patchelf" ]; then
  "$PY" -m pip install -q "auditwheel>=6.1" "patchelf>=0.14.5"
fi

t0=$(date +%s)
rm -rf "$RAW"
mkdir -p "$RAW"
"$PY" - "$RAW" <<'PYEOF'
import sys
from pathlib import Path

from scikit_build_core.build import build_wheel

Path(sys.argv[1], "name.txt").write_text(build_wheel(sys.argv[1]))
PYEOF
raw=$(cat "$RAW/name.txt")
t1=$(date +%s)

stem=${raw%-linux_*}   # taskwrench-0.1.0-cp311-cp311
rm -f dist/"$stem"-*manylinux*.whl
auditwheel repair --plat auto --strip -w dist "$RAW/$raw" 2>&1 | grep -v '^INFO:' || true
wheel=$(ls dist/"$stem"-*manylinux*.whl)
t2=$(date +%s)

"$PY" scripts/wheel_licenses.py "$wheel"
t3=$(date +%s)

size=$(stat -c %s "$wheel")
echo "wheel: $wheel ($(awk -v s="$size" 'BEGIN { printf "%.1f MB", s / 1e6 }'))"
echo "wheel: build $((t1 - t0)) s, repair $((t2 - t1)) s, licences $((t3 - t2)) s"

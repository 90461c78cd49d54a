#!/usr/bin/env bash
# make sdist: the source distribution in dist/ (scikit-build-core; .gitignore'd files left out).
# make sdist-check (--check): unpack it outside the checkout, build a wheel from it with the
# Debian packages present (a fresh build tree; the compiler cache makes it cheap), and compare it
# with the wheel make wheel built from the checkout (build/wheel/raw): the same files, and the
# same bytes in every file but the native module (built from the same objects, but linked in
# another folder) and RECORD.
set -euo pipefail
cd "$(dirname "$0")/.."
SRC=$PWD
VENV=${VENV:-.venv}
PY="$SRC/$VENV/bin/python"

mkdir -p dist
t0=$(date +%s)
rm -f dist/taskwrench-*.tar.gz
"$PY" -c "
from scikit_build_core.build import build_sdist
print('sdist: dist/' + build_sdist('dist'))"
sdist=$(ls dist/taskwrench-*.tar.gz)
echo "sdist: $(tar -tzf "$sdist" | grep -vc '/$') files, $(stat -c %s "$sdist") bytes ($(($(date +%s) - t0)) s)"
[ "${1:-}" = --check ] || exit 0

raw=(build/wheel/raw/taskwrench-*.whl)
[ -f "${raw[0]}" ] || { echo "sdist-check: no build/wheel/raw wheel (make wheel)"; exit 1; }
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
tar -xzf "$sdist" -C "$T"
src=$(ls -d "$T"/taskwrench-*/)
t1=$(date +%s)
(cd "$src" && "$PY" -c "
from scikit_build_core.build import build_wheel
build_wheel('$T/wheel')" > "$T/build.log" 2>&1) || { tail -n 40 "$T/build.log"; exit 1; }
t2=$(date +%s)
echo "sdist-check: built a wheel from the sdist in $((t2 - t1)) s"
"$PY" - "${raw[0]}" "$T"/wheel/taskwrench-*.whl <<'EOF'
import hashlib
import sys
import zipfile


def contents(path):
    with zipfile.ZipFile(path) as z:
        return {
            i.filename: hashlib.sha256(z.read(i)).hexdigest()
            for i in z.infolist()
            if not i.filename.endswith("/")
        }


a, b = contents(sys.argv[1]), contents(sys.argv[2])
if set(a) != set(b):
    print(f"sdist-check: FAIL: only in the checkout's wheel: {sorted(set(a) - set(b))}")
    print(f"sdist-check: FAIL: only in the sdist's wheel: {sorted(set(b) - set(a))}")
    sys.exit(1)
skip = {n for n in a if n.endswith(".so") or n.endswith("/RECORD")}
differ = sorted(n for n in a if n not in skip and a[n] != b[n])
if differ:
    print(f"sdist-check: FAIL: files differ: {differ}")
    sys.exit(1)
same_so = all(a[n] == b[n] for n in skip if n.endswith(".so"))
print(
    f"sdist-check: ok: the same {len(a)} files, the same bytes in {len(a) - len(skip)} "
    f"(native module {'identical' if same_so else 'rebuilt, not byte-identical'})"
)
EOF

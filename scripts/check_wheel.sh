#!/usr/bin/env bash
# make wheel-check: the repaired wheel in dist/ works on its own, as a user installs it.
#   - a fresh venv outside the checkout (mktemp -d), the wheel installed with the core
#     dependencies only (no extras), everything run from a folder outside the checkout;
#   - `import taskwrench` comes from the venv, `taskwrench demo --out DIR` runs;
#   - the native module's libraries (ldd, recursively) resolve inside the wheel except what the
#     manylinux policy allows (glibc, libstdc++, libgcc_s, libm, libz);
#   - the wheel holds the typing stub, py.typed, every bundled asset, the licence texts, a
#     RECORD that matches; every bundled name loads from the installed wheel;
#   - each feature of a missing extra prints one `taskwrench: error: ... pip install
#     'taskwrench[EXTRA]'` line and exits 2 (validate --simulator mujoco, twc convert X.bag,
#     sweep, hand init of an MJCF file).
# Prints one line per check and the time of each step; exits 1 on the first failure.
# WHEEL_CHECK_KEEP=1 keeps the temporary folder.
set -euo pipefail
cd "$(dirname "$0")/.."
SRC=$PWD
PYTHON=${PYTHON:-python3}
shopt -s nullglob
wheels=(dist/taskwrench-*-manylinux*.whl)
if [ "${#wheels[@]}" -ne 1 ]; then
  echo "wheel-check: expected one dist/taskwrench-*-manylinux*.whl (make wheel), found ${#wheels[@]}"
  exit 1
fi
WHEEL=$SRC/${wheels[0]}

T=$(mktemp -d)
# WHEEL_CHECK_KEEP=1 keeps the folder (venv, demo, outputs) to look at afterwards.
if [ -n "${WHEEL_CHECK_KEEP:-}" ]; then
  echo "wheel-check: working in $T (kept)"
else
  trap 'rm -rf "$T"' EXIT
fi
case "$T" in "$SRC"/*) echo "wheel-check: $T is inside the checkout"; exit 1 ;; esac
fail() { echo "wheel-check: FAIL: $*"; exit 1; }
ok() { echo "wheel-check: ok: $*"; }
t0=$(date +%s)

# --- the venv, the wheel with its core dependencies --------------------------------------------
"$PYTHON" -m venv "$T/venv"
PY=$T/venv/bin/python
"$PY" -m pip install -q "$WHEEL" 2>&1 | grep -v "^WARNING: Location" || true
"$PY" -m pip show -q taskwrench >/dev/null || fail "the wheel did not install"
t1=$(date +%s)
ok "installed $(basename "$WHEEL") with its core dependencies ($((t1 - t0)) s)"

mkdir -p "$T/run"
cd "$T/run"
# Nothing of the checkout may leak in: no PYTHONPATH, no assets override.
unset PYTHONPATH TASKWRENCH_ASSETS
export MPLBACKEND=Agg

# --- import, location, extras really absent -----------------------------------------------------
"$PY" - "$T/venv" <<'EOF' || fail "import"
import importlib.util
import sys
from pathlib import Path

import taskwrench
from taskwrench import _core

venv = Path(sys.argv[1]).resolve()
for module in (taskwrench, _core):
    path = Path(module.__file__).resolve()
    assert venv in path.parents, f"{module.__name__} imported from {path}, not from the venv"
present = [m for m in ("mujoco", "coacd", "rosbags", "distributed", "pyarrow", "plotly")
           if importlib.util.find_spec(m)]
assert not present, f"the core install brought optional modules: {present}"
print(f"wheel-check: ok: import taskwrench {taskwrench.__version__} from {path.parent}")
EOF

# --- libraries: inside the wheel, or allowed by the manylinux policy ---------------------------
SITE=$("$PY" -c "import sysconfig; print(sysconfig.get_paths()['platlib'])")
CORE=$(ls "$SITE"/taskwrench/_core*.so)
ldd "$CORE" > "$T/ldd.txt"
allowed='^(linux-vdso\.so\.1|ld-linux-x86-64\.so\.2|libc\.so\.6|libm\.so\.6|libstdc\+\+\.so\.6|libgcc_s\.so\.1|libz\.so\.1|libpthread\.so\.0|libdl\.so\.2|librt\.so\.1)$'
bad=0
while read -r name arrow path _; do
  [ -n "$name" ] || continue
  if [ "$arrow" != "=>" ]; then
    # the loader and the vDSO have no "=>"
    [[ "$(basename "$name")" =~ $allowed ]] || { echo "  unexpected: $name"; bad=1; }
    continue
  fi
  [ "$path" != "not" ] || { echo "  not found: $name"; bad=1; continue; }
  path=$(realpath -m "$path")   # the RPATH reads taskwrench/../taskwrench.libs
  case "$path" in
    "$SITE"/taskwrench.libs/*) ;;
    *) [[ "$name" =~ $allowed ]] || { echo "  outside the wheel: $name => $path"; bad=1; } ;;
  esac
done < "$T/ldd.txt"
[ "$bad" -eq 0 ] || fail "libraries resolve outside the wheel (ldd above)"
inside=$(grep -c "/taskwrench.libs/" "$T/ldd.txt" || true)
outside=$(grep "=>" "$T/ldd.txt" | grep -v "/taskwrench.libs/" | awk '{print $1}' | tr '\n' ' ')
ok "ldd: $inside libraries from taskwrench.libs/, the rest allowed: $outside"

# --- contents: stub, py.typed, assets, licences, RECORD; every bundled name loads ---------------
"$PY" - "$WHEEL" "$SRC/assets" <<'EOF' || fail "wheel contents"
import base64
import hashlib
import sys
import warnings
import zipfile
from pathlib import Path, PurePosixPath

wheel, source_assets = Path(sys.argv[1]), Path(sys.argv[2])
with zipfile.ZipFile(wheel) as z:
    names = set(z.namelist())
    dist_info = next(n.split("/")[0] for n in names if n.split("/")[0].endswith(".dist-info"))
    for need in ("taskwrench/_core.pyi", "taskwrench/py.typed"):
        assert need in names, f"{need} is not in the wheel"
    assets = {n.removeprefix("taskwrench/assets/") for n in names
              if n.startswith("taskwrench/assets/") and not n.endswith("/")}
    want = {p.relative_to(source_assets).as_posix() for p in source_assets.rglob("*") if p.is_file()}
    assert assets == want, f"assets differ: missing {sorted(want - assets)}, extra {sorted(assets - want)}"
    libs = [n for n in names if n.startswith("taskwrench.libs/") and not n.endswith("/")]
    licences = [n for n in names if n.startswith(f"{dist_info}/licenses/third-party/")]
    assert libs and f"{dist_info}/licenses/third-party/README.txt" in names, "no third-party licences"
    readme = z.read(f"{dist_info}/licenses/third-party/README.txt").decode()
    for lib in libs:
        assert PurePosixPath(lib).name in readme, f"{lib} has no licence entry"
    metadata = z.read(f"{dist_info}/METADATA").decode()
    for n in licences:
        assert f"License-File: {n.split('/licenses/', 1)[1]}" in metadata, f"{n} not in METADATA"
    unstripped = []
    for n in names:
        if ".so" in PurePosixPath(n).name and not n.endswith("/"):
            data = z.read(n)
            if b".debug_info" in data or b".symtab" in data:
                unstripped.append(n)
    assert not unstripped, f"not stripped: {unstripped}"
    for line in z.read(f"{dist_info}/RECORD").decode().splitlines():
        name, digest, size = line.rsplit(",", 2)
        if not digest:
            continue
        data = z.read(name)
        got = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode()
        assert digest == f"sha256={got}" and int(size) == len(data), f"RECORD wrong for {name}"
print(f"wheel-check: ok: stub, py.typed, {len(assets)} assets, {len(libs)} libraries with "
      f"{len(licences) - 1} licence files, RECORD, stripped")

import taskwrench as tw
from taskwrench.assets import asset_path, assets_root
from taskwrench.planning import BUNDLED_HANDS, load_hand, load_object
from taskwrench.sweep import load_spec

root = assets_root()
assert "site-packages" in root.parts, f"assets found at {root}, not in the installed package"
with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    hands = [load_hand(name) for name in BUNDLED_HANDS]
    objects = [load_object(p) for p in sorted((root / "objects").glob("*.ply"))]
tasks = [tw.load_twc(p) for p in sorted((root / "tasks").glob("*.csv"))]
spec = load_spec(asset_path("sweeps", "bundled.toml"))
assert all(h.n_dofs > 0 for h in hands) and all(len(t.wrenches) for t in tasks)
print(f"wheel-check: ok: bundled names load from {root}: hands {', '.join(BUNDLED_HANDS)}, "
      f"{len(objects)} objects, {len(tasks)} tasks, the bundled sweep ({len(spec.units)} units)")
EOF
t2=$(date +%s)

# --- the demo, from outside the checkout ----------------------------------------------------------
"$T/venv/bin/taskwrench" demo --out "$T/demo" --threads 2 > "$T/demo.txt" 2>&1 \
  || { cat "$T/demo.txt"; fail "taskwrench demo"; }
[ -f "$T/demo/coverage_plan.json" ] || fail "the demo wrote no coverage_plan.json"
t3=$(date +%s)
ok "taskwrench demo --out DIR ($((t3 - t2)) s): $(tail -n 1 "$T/demo.txt" | sed "s|$T|\$TMP|")"

# The bundled task by name on the command line (validate looks it up in the installed assets).
"$T/venv/bin/taskwrench" validate --grasps "$T/demo/coverage_plan.json" --task pencil_writing \
  --trials 1 --top 1 --threads 1 --no-progress --out "$T/validate" > "$T/validate.txt" 2>&1 \
  || { cat "$T/validate.txt"; fail "taskwrench validate with a bundled task name"; }
ok "taskwrench validate --task pencil_writing (a bundled name, Bullet, 1 trial)"

# --- a missing extra: one line naming it, exit 2 ----------------------------------------------
printf 'not a bag, but rosbags is needed before anything is read\n' > "$T/X.bag"
printf '<mujoco model="m"><worldbody/></mujoco>\n' > "$T/scene.xml"
expect_extra() {  # EXTRA, then the command's arguments
  local extra=$1
  shift
  local code=0
  "$T/venv/bin/taskwrench" "$@" > "$T/out.txt" 2> "$T/err.txt" || code=$?
  local lines
  lines=$(cat "$T/out.txt" "$T/err.txt" | grep -c . || true)
  if [ "$code" -ne 2 ] || [ "$lines" -ne 1 ] \
     || ! grep -q "^taskwrench: error: .*pip install 'taskwrench\[$extra\]'$" "$T/err.txt"; then
    echo "  taskwrench $*: exit $code, output:"
    cat "$T/out.txt" "$T/err.txt"
    fail "a missing [$extra] extra must give one line naming it and exit 2"
  fi
  ok "taskwrench ${*//$T/\$TMP} -> exit 2: $(cat "$T/err.txt")"
}
expect_extra mujoco validate --grasps "$T/demo/coverage_plan.json" --task pencil_writing \
  --simulator mujoco --trials 1 --top 1 --out "$T/validate_mujoco"
expect_extra rosbag twc convert "$T/X.bag" --out "$T/x.csv"
expect_extra sweep sweep "$SITE/taskwrench/assets/sweeps/bundled.toml" --out "$T/sweep"
expect_extra mujoco hand init "$T/scene.xml" --thumb th_tip --out "$T/scene.hand.json"
t4=$(date +%s)
echo "wheel-check: passed in $((t4 - t0)) s (install $((t1 - t0)) s, demo $((t3 - t2)) s)"

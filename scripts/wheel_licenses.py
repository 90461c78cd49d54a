"""Put the licence texts of the libraries auditwheel grafted into a wheel into its metadata.

``make wheel`` runs this on the repaired wheel. For every library under ``taskwrench.libs/`` it
finds the Debian package the original came from (``dpkg-query -S``), copies that package's
``/usr/share/doc/<package>/copyright`` into ``<dist-info>/licenses/third-party/<package>/``,
writes ``third-party/README.txt`` (library, package, version, the credits the licences ask for),
adds a ``License-File`` line to ``METADATA`` per file and rewrites ``RECORD``. A grafted library
without a licence found is an error, so a new dependency cannot ship without one.

Usage: ``python scripts/wheel_licenses.py dist/taskwrench-...-manylinux_2_34_x86_64.whl``
(rewritten in place).
"""

from __future__ import annotations

import argparse
import base64
import hashlib
import os
import re
import subprocess
import sys
import tempfile
import zipfile
from pathlib import Path, PurePosixPath

# auditwheel names a grafted library <stem>-<8 hex digits of its hash><.so suffix>.
GRAFTED = re.compile(r"^(?P<stem>.+)-[0-9a-f]{8}(?P<suffix>\.so(?:\.[0-9]+)*)$")

# Credit lines the licences ask for in a product's documentation (README.md repeats them).
CREDITS = {
    "libbullet3.24": (
        "Bullet Physics (zlib licence), (c) Erwin Coumans and contributors. Parts of "
        'btVoronoiSimplexSolver are "from the book Real-Time Collision Detection by Christer '
        'Ericson, published by Morgan Kaufmann Publishers, (c) 2005 Elsevier Inc."'
    ),
    "libqhull-r8.0": (
        "Qhull, (c) 1993-2020 C.B. Barber and The Geometry Center, University of Minnesota; "
        "the original source code may be obtained from www.qhull.org."
    ),
    "libtinyxml2.6.2v5": "TinyXML (zlib licence), (c) Lee Thomason and Yves Berquin.",
    "libminizip1": (
        "minizip (zlib licence), (c) Gilles Vollant, Even Rouault, Daniel Borca and Mathias "
        "Svensson."
    ),
}


def original_name(grafted: str) -> str:
    """``libassimp-17a15b96.so.5.2.4`` -> ``libassimp.so.5.2.4``."""
    m = GRAFTED.match(grafted)
    if not m:
        raise SystemExit(f"wheel_licenses: {grafted}: not a library name auditwheel writes")
    return m["stem"] + m["suffix"]


def debian_packages(libraries: list[str]) -> dict[str, tuple[str, str]]:
    """The Debian package (without the architecture) owning each library, and its version.

    One ``dpkg-query -S`` for all of them, by exact path in the multiarch library folder where
    that finds them (a glob pattern makes dpkg read every package's file list).
    """
    multiarch = subprocess.run(
        ["gcc", "-print-multiarch"], capture_output=True, text=True, check=False
    ).stdout.strip()
    folder = Path("/usr/lib") / multiarch
    patterns = [
        str(folder / lib) if multiarch and (folder / lib).exists() else f"*/{lib}"
        for lib in libraries
    ]
    out = subprocess.run(
        ["dpkg-query", "-S", *patterns],
        capture_output=True,
        text=True,
        check=False,
    )
    owners: dict[str, str] = {}
    for line in out.stdout.splitlines():
        owner, _, path = line.partition(": ")
        name = PurePosixPath(path.strip()).name
        if name in libraries:
            owners.setdefault(name, owner.split(",")[0].split(":")[0].strip())
    found = {}
    for lib in libraries:
        if lib not in owners:
            raise SystemExit(f"wheel_licenses: {lib}: no installed Debian package owns it")
        version = subprocess.run(
            ["dpkg-query", "-W", "-f=${Version}", owners[lib]],
            capture_output=True,
            text=True,
            check=True,
        ).stdout.strip()
        found[lib] = (owners[lib], version)
    return found


def record_line(name: str, data: bytes) -> str:
    digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode()
    return f"{name},sha256={digest},{len(data)}"


def add_licenses(wheel: Path) -> list[tuple[str, str, str, str]]:
    """Rewrite ``wheel`` with the licences added; returns (library, package, version, file)."""
    with zipfile.ZipFile(wheel) as zin:
        names = zin.namelist()
        dist_info = next(n.split("/")[0] for n in names if n.split("/")[0].endswith(".dist-info"))
        libs = sorted(
            PurePosixPath(n).name
            for n in names
            if n.startswith("taskwrench.libs/") and not n.endswith("/")
        )
        rows = []
        added: dict[str, bytes] = {}
        packages = debian_packages([original_name(lib) for lib in libs])
        for lib in libs:
            package, version = packages[original_name(lib)]
            copyright_file = Path("/usr/share/doc") / package / "copyright"
            if not copyright_file.is_file():
                raise SystemExit(f"wheel_licenses: {lib}: {copyright_file} not found")
            rel = f"third-party/{package}/copyright"
            added[f"{dist_info}/licenses/{rel}"] = copyright_file.read_bytes()
            rows.append((lib, package, version, rel))
        readme = [
            "Libraries bundled in taskwrench.libs/ (grafted by auditwheel from Debian packages),",
            "with the Debian copyright file of each (every licence text of the package).",
            "",
        ]
        readme += [f"{lib}: {pkg} {ver}, licence texts in {rel}" for lib, pkg, ver, rel in rows]
        credits = [CREDITS[pkg] for pkg in sorted({r[1] for r in rows}) if pkg in CREDITS]
        if credits:
            readme += ["", "Credits the licences ask for:", ""] + [f"- {c}" for c in credits]
        added[f"{dist_info}/licenses/third-party/README.txt"] = ("\n".join(readme) + "\n").encode()

        metadata_name = f"{dist_info}/METADATA"
        record_name = f"{dist_info}/RECORD"
        metadata = zin.read(metadata_name).decode()
        head, sep, body = metadata.partition("\n\n")
        lines = [ln for ln in head.splitlines() if not ln.startswith("License-File: third-party/")]
        last = max(i for i, ln in enumerate(lines) if ln.startswith(("License-File:", "License")))
        new = [f"License-File: {n.split('/licenses/', 1)[1]}" for n in sorted(added)]
        lines[last + 1 : last + 1] = new
        metadata = "\n".join(lines) + sep + body

        fd, tmp = tempfile.mkstemp(dir=wheel.parent, suffix=".whl")
        os.close(fd)
        record = []
        with zipfile.ZipFile(tmp, "w", compression=zipfile.ZIP_DEFLATED) as zout:
            for info in zin.infolist():
                if info.filename in (record_name,) or info.filename in added:
                    continue
                data = zin.read(info)
                if info.filename == metadata_name:
                    data = metadata.encode()
                zout.writestr(info, data)
                if not info.filename.endswith("/"):
                    record.append(record_line(info.filename, data))
            for name in sorted(added):
                zout.writestr(name, added[name])
                record.append(record_line(name, added[name]))
            record.append(f"{record_name},,")
            zout.writestr(record_name, "\n".join(record) + "\n")
    os.replace(tmp, wheel)
    return rows


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("wheel", type=Path)
    args = parser.parse_args(argv)
    for lib, package, version, rel in add_licenses(args.wheel):
        print(f"  {lib}: {package} {version} -> {rel}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Every file a hand loads, so a sweep can identify the hand by their contents.

A URDF hand loads its collision meshes (``<collision><geometry><mesh filename=..>``, resolved as
the native loader does: ``file://``, ``package://PKG/REST`` looked up below the URDF's folders,
or relative to the URDF). An MJCF hand loads its ``<include file=..>`` files (recursively,
relative to the main file's folder, as MuJoCo does) and its assets (``mesh``, ``hfield``,
``skin``, ``texture`` files, relative to ``<compiler meshdir|texturedir|assetdir>``). Both load
their sidecar. Files that do not exist are left out: the hand loader reports them when the unit
runs.

The XML is read defensively: bounded size, no DTD, bounded include depth and count; a file that
is not well-formed XML is refused when the spec is read, naming the hand.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

__all__ = ["hand_files"]

_MAX_XML_BYTES = 16 << 20
_MAX_INCLUDES = 256
_MAX_DEPTH = 8
_ASSET_TAGS = {"mesh": "meshdir", "hfield": "assetdir", "skin": "assetdir", "texture": "texturedir"}
_TEXTURE_FILES = ("file", "fileright", "fileleft", "fileup", "filedown", "filefront", "fileback")


def _parse(path: Path, what: str) -> ET.Element | None:
    """The root element of an XML file, or None when it cannot be read (the loader says why).

    Raises
    ------
    ValueError
        XML that is too large, has a DTD, or is not well-formed (the spec names the hand).
    """
    try:
        if path.stat().st_size > _MAX_XML_BYTES:
            raise ValueError(f"{what} {path}: larger than {_MAX_XML_BYTES} bytes")
        text = path.read_bytes()
    except OSError:
        return None
    if b"<!DOCTYPE" in text or b"<!ENTITY" in text:
        raise ValueError(f"{what} {path}: expected XML without a DTD or entities")
    try:
        return ET.fromstring(text)
    except ET.ParseError as error:
        raise ValueError(f"{what} {path}: not well-formed XML: {error}") from None


def _urdf_mesh(uri: str, folder: Path) -> Path | None:
    if uri.startswith("file://"):
        return Path(uri[len("file://") :])
    if uri.startswith("package://"):
        rest = uri[len("package://") :]
        tail = rest.split("/", 1)[1] if "/" in rest else rest
        for parent in (folder, *folder.parents):
            if (parent / tail).exists():
                return parent / tail
        return None
    path = Path(uri)
    return path if path.is_absolute() else folder / path


def _urdf_files(urdf: Path) -> list[Path]:
    root = _parse(urdf, "hand URDF")
    if root is None:
        return []
    out = []
    for collision in root.iter("collision"):
        for mesh in collision.iter("mesh"):
            uri = mesh.get("filename")
            if uri:
                path = _urdf_mesh(uri.strip(), urdf.parent)
                if path is not None:
                    out.append(path)
    return out


def _mjcf_files(main: Path) -> list[Path]:
    base = main.parent
    out: list[Path] = []
    dirs = {"meshdir": None, "texturedir": None, "assetdir": None}
    elements: list[ET.Element] = []
    pending = [(main, 0)]
    seen = {main.resolve()}
    while pending:
        path, depth = pending.pop()
        root = _parse(path, "hand MJCF")
        if root is None:
            continue
        for element in root.iter():
            if element.tag == "include" and element.get("file"):
                inc = Path(element.get("file", ""))
                inc = inc if inc.is_absolute() else base / inc
                if depth + 1 > _MAX_DEPTH or len(seen) >= _MAX_INCLUDES:
                    raise ValueError(
                        f"hand MJCF {main}: includes nested deeper than {_MAX_DEPTH} or more "
                        f"than {_MAX_INCLUDES} files"
                    )
                out.append(inc)
                if inc.resolve() not in seen:
                    seen.add(inc.resolve())
                    pending.append((inc, depth + 1))
            elif element.tag == "compiler":
                for key in dirs:
                    if element.get(key):
                        dirs[key] = element.get(key)
            elif element.tag in _ASSET_TAGS:
                elements.append(element)
    for element in elements:
        folder_key = _ASSET_TAGS[element.tag]
        folder = dirs[folder_key] or dirs["assetdir"]
        names = _TEXTURE_FILES if element.tag == "texture" else ("file",)
        for name in names:
            value = element.get(name)
            if not value:
                continue
            path = Path(value)
            if not path.is_absolute():
                path = (base / folder / path) if folder else base / path
            out.append(path)
    return out


def hand_files(hand: Path, sidecar: Path | None) -> list[Path]:
    """The files a hand loads: the URDF or MJCF file, its sidecar, meshes and included files.

    Parameters
    ----------
    hand : Path
        The ``.urdf`` or MJCF ``.xml`` file (absolute).
    sidecar : Path, optional
        The sidecar in use (default: ``<stem>.hand.json`` beside the hand file).

    Returns
    -------
    list of Path
        Absolute, resolved paths of the existing files, without repeats, the hand file first.

    Raises
    ------
    ValueError
        XML that is not well-formed, has a DTD, is larger than 16 MiB, or MJCF includes
        nested too deep or too many.
    """
    side = sidecar if sidecar is not None else hand.with_name(hand.stem + ".hand.json")
    found = [hand, side]
    if hand.suffix.lower() == ".xml":
        found += _mjcf_files(hand)
    else:
        found += _urdf_files(hand)
    out: list[Path] = []
    for path in found:
        try:
            resolved = path.resolve()
            if resolved.is_file() and resolved not in out:
                out.append(resolved)
        except (OSError, RuntimeError):
            continue
    return out

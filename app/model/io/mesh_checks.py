"""Checks a mesh file passes before trimesh parses it, so a damaged file is refused in our
words instead of loading as part of a mesh: a text file in UTF-16 / UTF-32 is re-encoded, an
OFF or ASCII PLY holding fewer lines than its header counts, an OBJ whose exporter's count
comments no longer match, a face with fewer than three corners, a binary STL shorter than its
triangle count — each is one sentence naming the file (and the line where it helps).

The checks work on the bytes with counts and regular expressions (no Python loop per line),
so a 1.7-million-vertex file costs a fraction of a second here.
"""

from __future__ import annotations

import re
from pathlib import Path

from app.model.errors import PuppetFileError

_OBJ_COUNT_COMMENTS = (
    # MeshLab "# Vertices: 1234" / "# Faces: 2345"; 3ds Max "# 1234 vertices" / "# 2345 faces"
    (re.compile(rb"^#\s*vertices\s*:\s*(\d+)\s*$", re.M | re.I), rb"v"),
    (re.compile(rb"^#\s*(\d+)\s+vertices\s*$", re.M | re.I), rb"v"),
    (re.compile(rb"^#\s*faces\s*:\s*(\d+)\s*$", re.M | re.I), rb"f"),
    (re.compile(rb"^#\s*(\d+)\s+faces\s*$", re.M | re.I), rb"f"),
)
_SHORT_FACE = re.compile(rb"^[ \t]*f(?:[ \t]+[^ \t\r\n]+){0,2}[ \t]*\r?$", re.M)
_SHORT_VERTEX = re.compile(rb"^[ \t]*v(?:[ \t]+[^ \t\r\n]+){0,2}[ \t]*\r?$", re.M)
_PLY_ELEMENT = re.compile(rb"^element\s+(\S+)\s+(\d+)\s*$", re.M)
_PLY_FORMAT = re.compile(rb"^format\s+(\S+)", re.M)


def as_utf8_text(path: Path, data: bytes) -> bytes:
    """Text mesh formats as UTF-8 bytes: UTF-16 / UTF-32 (with or without a byte-order mark)
    are re-encoded, UTF-8 stays, anything else is read as Latin-1 (which never fails), so a
    comment in another encoding cannot make a good mesh unreadable."""
    from app.model.io.xml_safe import text_encoding

    encoding, skip = text_encoding(data)
    if encoding != "utf-8":
        try:
            return data[skip:].decode(encoding).encode("utf-8")
        except UnicodeDecodeError:
            raise PuppetFileError(path, f"looks like {encoding.upper()} text but cannot be read "
                                        "as such; save it as UTF-8") from None
    data = data[skip:]
    try:
        data.decode("utf-8")
        return data
    except UnicodeDecodeError:
        return data.decode("latin-1").encode("utf-8")


def check_obj(path: Path, data: bytes) -> None:
    """An OBJ has no header, but its lines say what they hold: a face needs three corners, a
    vertex three coordinates, and the count comments many exporters write must match."""
    for pattern, what in ((_SHORT_FACE, "face"), (_SHORT_VERTEX, "vertex")):
        found = pattern.search(data)
        if found:
            need = "three corners" if what == "face" else "three coordinates"
            raise PuppetFileError(path, f"the {what} on this line has fewer than {need} (the "
                                        "file may be cut short or damaged)", _line(data, found))
    counted = {b"v": _count_lines(data, b"v"), b"f": _count_lines(data, b"f")}
    for pattern, key in _OBJ_COUNT_COMMENTS:
        found = pattern.search(data)
        if found and int(found.group(1)) != counted[key]:
            what = "vertices" if key == b"v" else "faces"
            raise PuppetFileError(path, f"its header comment says {int(found.group(1))} "
                                        f"{what}, but the file holds {counted[key]}: it looks cut "
                                        "short or damaged", _line(data, found))


def check_off(path: Path, data: bytes) -> None:
    """The OFF header counts vertices and faces: the lines after it must hold them all."""
    lines = [line for line in data.split(b"\n")
             if line.strip() and not line.lstrip().startswith(b"#")]
    header = lines[0].split() if lines else []
    if not header or not header[0].upper().endswith(b"OFF"):
        raise PuppetFileError(path, "does not start with an OFF header, so it is not an OFF "
                                    "mesh", 1)
    counts_line = 0 if len(header) > 1 else 1
    counts = header[1:] if counts_line == 0 else (lines[1].split() if len(lines) > 1 else [])
    try:
        vertices, faces = int(counts[0]), int(counts[1])
    except (IndexError, ValueError):
        raise PuppetFileError(path, "its OFF header does not give the number of vertices and "
                                    "faces", 1) from None
    body = len(lines) - 1 - counts_line
    if vertices < 0 or faces < 0 or body < vertices + faces:
        raise PuppetFileError(path, f"its header promises {vertices} vertices and {faces} "
                                    f"faces, but only {max(body, 0)} lines of them follow: it "
                                    "looks cut short")


def check_ply(path: Path, data: bytes) -> None:
    """An ASCII PLY holds one line per element its header counts."""
    end = data.find(b"end_header")
    if not data.startswith(b"ply") or end < 0:
        return  # trimesh says what is wrong with the header
    header = data[:end]
    form = _PLY_FORMAT.search(header)
    if form is None or form.group(1) != b"ascii":
        return  # binary: trimesh checks the length against the header (see ``explain``)
    expected = sum(int(m.group(2)) for m in _PLY_ELEMENT.finditer(header))
    body = data[data.find(b"\n", end) + 1:]
    held = sum(1 for line in body.split(b"\n") if line.strip())
    if held < expected:
        raise PuppetFileError(path, f"its header counts {expected} elements, but only {held} "
                                    "lines of them follow: it looks cut short")


def check_stl(path: Path, data: bytes) -> None:
    """A binary STL is 84 bytes of header and count, then 50 bytes a triangle."""
    if len(data) < 84 or data[:5].lower() == b"solid" and b"facet" in data[:4096]:
        return  # an ASCII STL
    count = int.from_bytes(data[80:84], "little")
    if len(data) < 84 + 50 * count:
        held = (len(data) - 84) // 50
        raise PuppetFileError(path, f"this binary STL promises {count} triangles but holds "
                                    f"only {held}: it looks cut short")


def explain(path: Path, kind: str, error: BaseException) -> PuppetFileError:
    """A parser failure as one sentence of ours (the parser's own words name its internals:
    array shapes, local variables)."""
    text = str(error).lower()
    article = "an" if kind[:1] in "AEFHILMNORSX" else "a"
    if "length" in text or "truncat" in text or "unexpected end" in text:
        return PuppetFileError(path, f"this {kind} file is shorter than its header says: it "
                                     "looks cut short")
    if isinstance(error, IndexError):
        return PuppetFileError(path, "a face refers to a vertex the file does not have (it "
                                     "may be cut short or damaged)")
    return PuppetFileError(path, f"the file could not be read as {article} {kind} mesh; it "
                                 "may be damaged")


def _count_lines(data: bytes, keyword: bytes) -> int:
    """Lines starting with ``keyword`` and a blank (``v ``, ``f ``; not ``vn`` or ``vt``)."""
    return sum(data.count(b"\n" + keyword + gap) + data.startswith(keyword + gap)
               for gap in (b" ", b"\t"))


def _line(data: bytes, match: re.Match[bytes]) -> int:
    return data.count(b"\n", 0, match.start()) + 1

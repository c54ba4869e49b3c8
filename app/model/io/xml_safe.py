"""Safe reading of untrusted XML: a puppet file may come from anyone, so the parser never
resolves entities, loads a DTD or touches the network, and a file with a DOCTYPE or entity
declaration is refused before lxml sees it (XXE, billion laughs). Every failure is a
:class:`PuppetFileError` naming the file, the line and the problem."""

from __future__ import annotations

import codecs
import re
from dataclasses import dataclass
from pathlib import Path

from lxml import etree

from app.model.errors import PuppetFileError, cut_quoted, shown
from app.model.io.files import read_regular_file

MAX_FILE_BYTES = 64 * 1024 * 1024  # a puppet file beyond this is refused before it is read

# The tag of the synthetic root wrapped around a file with several top-level elements (the
# bare thesis layout). Not a valid name in any file we write, so it cannot clash.
WRAPPER_TAG = "_PUPPETSTUDIO_TOP_LEVEL"

_DECLARATION = re.compile(r"\A\s*<\?xml\b[^>]*\?>")
_DECLARED_ENCODING = re.compile(rb"\A\s*<\?xml\b[^>]*?\bencoding\s*=\s*[\"']([A-Za-z0-9._-]+)")
_FORBIDDEN = re.compile(r"<!\s*(DOCTYPE|ENTITY)", re.IGNORECASE)
_LXML_POSITION = re.compile(r", line \d+, column \d+$")
_UNCLOSED = re.compile(r"Opening and ending tag mismatch: (\S+) line (\d+) and (\S+?),")
_NOT_FOR_XML = {"rot-13", "rot13", "unicode-escape", "raw-unicode-escape", "idna", "punycode"}


@dataclass
class ParsedXml:
    """The root element, and whether it is our synthetic wrapper around several top-level
    elements (line numbers are those of the file in either case)."""

    root: etree._Element
    wrapped: bool = False


def safe_parser() -> etree.XMLParser:
    """The only parser used on files: no entities, no DTD, no network, no huge text nodes."""
    return etree.XMLParser(
        resolve_entities=False,
        no_network=True,
        load_dtd=False,
        dtd_validation=False,
        huge_tree=False,
        remove_blank_text=False,
    )


def read_file_bytes(path: str | Path, max_bytes: int = MAX_FILE_BYTES) -> bytes:
    """The file's bytes; refuses missing files, folders, devices, pipes and files over
    ``max_bytes`` before reading them."""
    return read_regular_file(path, max_bytes, "a puppet file")


# Byte-order marks, UTF-32 first: its little-endian mark begins with UTF-16's.
_BOMS = ((codecs.BOM_UTF32_LE, "utf-32-le"), (codecs.BOM_UTF32_BE, "utf-32-be"),
         (codecs.BOM_UTF8, "utf-8"), (codecs.BOM_UTF16_LE, "utf-16-le"),
         (codecs.BOM_UTF16_BE, "utf-16-be"))


def text_encoding(data: bytes) -> tuple[str, int]:
    """The Unicode encoding of text that starts with ``data`` and the length of its byte-order
    mark: from the mark, else from where the zero bytes of plain ASCII fall (XML spec,
    appendix F), else UTF-8."""
    for bom, name in _BOMS:
        if data.startswith(bom):
            return name, len(bom)
    head = data[:64]
    if len(head) >= 8:
        for name, width, at in (("utf-32-le", 4, 0), ("utf-32-be", 4, 3),
                                ("utf-16-le", 2, 0), ("utf-16-be", 2, 1)):
            units = [head[i:i + width] for i in range(0, len(head) - width + 1, width)]
            if all(u[at] and not any(b for k, b in enumerate(u) if k != at) for u in units[:4]):
                return name, 0
    return "utf-8", 0


def decode_xml_text(data: bytes, path: str | Path) -> str:
    """The document as text: BOM, the zero-byte pattern of UTF-16 / UTF-32, or the declared
    encoding, UTF-8 by default. Empty, binary and undecodable files get a message saying so."""
    if not data.strip():
        raise PuppetFileError(path, "is empty; a puppet file is XML text")
    encoding, skip = text_encoding(data)
    data = data[skip:]
    if encoding == "utf-8":
        declared = _DECLARED_ENCODING.match(data)
        if declared:
            encoding = _declared_encoding(declared.group(1).decode("ascii"), path)
    if encoding == "utf-8" and b"\x00" in data[:65536]:
        raise PuppetFileError(path, "is a binary file, not XML text", _line_at(data, 0))
    try:
        text = data.decode(encoding)
    except UnicodeDecodeError as exc:
        bad = data[exc.start:exc.start + 1].hex()
        raise PuppetFileError(
            path, f"is not valid {encoding.upper()} text (byte 0x{bad} cannot be read); is it "
            "a binary file or saved in another encoding?", _line_at(data, exc.start)) from None
    if not text.lstrip().startswith("<"):
        raise PuppetFileError(path, "is not an XML file (it does not start with '<')", 1)
    return text


def _declared_encoding(name: str, path: str | Path) -> str:
    """The codec a declaration names, when it is one for text ('base64' and 'rot13' are
    codecs too, but turn bytes into bytes or text into text)."""
    try:
        info = codecs.lookup(name)
    except LookupError:
        raise PuppetFileError(path, f"declares the unknown text encoding '{shown(name)}'",
                              1) from None
    if not getattr(info, "_is_text_encoding", True) or info.name in _NOT_FOR_XML:
        raise PuppetFileError(path, f"declares the encoding '{shown(name)}', which is not a "
                                    "text encoding; save the file as UTF-8", 1)
    return info.name


def parse_xml_bytes(data: bytes, path: str | Path, allow_several_roots: bool = False
                    ) -> ParsedXml:
    """Parse untrusted XML bytes safely. With ``allow_several_roots`` a file holding several
    top-level elements and no single root is accepted, wrapped in :data:`WRAPPER_TAG`."""
    text = decode_xml_text(data, path)
    forbidden = _FORBIDDEN.search(text)
    if forbidden:
        kind = forbidden.group(1).upper()
        raise PuppetFileError(
            path, f"contains a {kind} declaration; puppet files may not declare a DOCTYPE or "
            "entities, so it was refused for safety", text.count("\n", 0, forbidden.start()) + 1)
    # The declaration is dropped (its encoding no longer applies: we hand lxml UTF-8), but its
    # newlines are kept so lxml's line numbers stay those of the file.
    text = _DECLARATION.sub(lambda m: "\n" * m.group(0).count("\n"), text, count=1)
    body = text.encode("utf-8")
    try:
        root = etree.fromstring(body, safe_parser())
        wrapped = False
    except etree.XMLSyntaxError as exc:
        if not (allow_several_roots and exc.code == etree.ErrorTypes.ERR_DOCUMENT_END):
            raise syntax_error(exc, path, text) from None
        root = _parse_wrapped(body, exc, path, text)
        wrapped = True
    _refuse_doctype(root, path)
    return ParsedXml(root, wrapped)


def syntax_error(exc: etree.XMLSyntaxError, path: str | Path, text: str = "") -> PuppetFileError:
    """lxml's syntax error as one sentence with the file's line; an error at the very end of
    a file that stops inside an element says the file looks cut short (an interrupted copy).
    Text after a complete document is not a cut: it is said as what it is."""
    message = cut_quoted(_LXML_POSITION.sub("", (exc.msg or str(exc)).strip()))
    if exc.code == etree.ErrorTypes.ERR_DOCUMENT_END:
        return PuppetFileError(path, "is not well-formed XML: there is text after the end "
                                     "of the document (after its last closing tag)",
                               exc.lineno or None)
    content = text.rstrip()
    at_end = bool(content) and (exc.lineno or 0) >= content.count("\n") + 1
    cut = "Premature end" in message or (at_end and not content.endswith(">"))
    hint = " (the file looks cut short)" if cut else ""
    return PuppetFileError(path, f"is not well-formed XML{hint}: {message}", exc.lineno or None)


def _parse_wrapped(body: bytes, original: etree.XMLSyntaxError, path: str | Path,
                   text: str) -> etree._Element:
    """Several top-level elements: parse them under a synthetic root. The wrapper's start tag
    adds no newline, so line numbers stay the file's. Only elements may sit side by side:
    trailing text after a root is still the original syntax error."""
    wrapped = f"<{WRAPPER_TAG}>".encode() + body + f"</{WRAPPER_TAG}>".encode()
    try:
        root = etree.fromstring(wrapped, safe_parser())
    except etree.XMLSyntaxError as inside:
        unclosed = _UNCLOSED.match(inside.msg or "")
        if unclosed and unclosed.group(3) == WRAPPER_TAG:  # ran into the end of the file
            raise PuppetFileError(path, f"is not well-formed XML (the file looks cut short): "
                                        f"the <{shown(unclosed.group(1))}> element opened on "
                                        f"line {unclosed.group(2)} is never closed",
                                  int(unclosed.group(2))) from None
        # a later top-level element is itself broken: that is the error to name
        broken = inside.code != etree.ErrorTypes.ERR_DOCUMENT_END and WRAPPER_TAG not in (
            inside.msg or "")
        raise syntax_error(inside if broken else original, path, text) from None
    stray_text = [t for t in [root.text, *(child.tail for child in root)] if t and t.strip()]
    if stray_text or len(root.findall("*")) < 2:
        raise syntax_error(original, path, text)
    return root


def _refuse_doctype(root: etree._Element, path: str | Path) -> None:
    """Second line of defence after the text scan: lxml itself saw no DOCTYPE."""
    docinfo = root.getroottree().docinfo
    if docinfo.doctype or docinfo.internalDTD is not None:
        raise PuppetFileError(path, "contains a DOCTYPE declaration; puppet files may not "
                                    "declare one, so it was refused for safety", 1)


def _line_at(data: bytes, offset: int) -> int:
    return data.count(b"\n", 0, offset) + 1

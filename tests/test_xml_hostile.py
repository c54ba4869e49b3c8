"""Hostile and broken puppet files: nothing is read from outside the file, nothing blows up,
and every refusal is one PuppetFileError naming the file, the line and the problem."""

from __future__ import annotations

import codecs
import os
import re
import time
from pathlib import Path

import pytest
from lxml import etree
from test_puppet_xml import rich_puppet, write_octahedron

from app.model.errors import PuppetFileError
from app.model.io.puppet_xml import load_puppet, save_puppet, validate_file
from app.model.io.xml_safe import MAX_FILE_BYTES, safe_parser
from app.model.skin_parameters import MAX_EXTRA_LAYERS

SECRET = "s3cr3t-token-do-not-leak"


@pytest.fixture
def good(tmp_path: Path) -> str:
    """The text of a valid, richly populated puppet file whose mesh lies beside it."""
    mesh = write_octahedron(tmp_path)
    save_puppet(rich_puppet(mesh), tmp_path / "good.xml")
    return (tmp_path / "good.xml").read_text(encoding="utf-8")


def write(tmp_path: Path, text: str | bytes, name: str = "bad.xml") -> Path:
    path = tmp_path / name
    if isinstance(text, str):
        path.write_text(text, encoding="utf-8")
    else:
        path.write_bytes(text)
    return path


def refusal(path: Path) -> PuppetFileError:
    with pytest.raises(PuppetFileError) as caught:
        load_puppet(path)
    error = caught.value
    assert error.path == str(path) and error.message
    assert str(error).startswith(f"{path}:" if error.line is None else f"{path}:{error.line}: ")
    return error


def line_of(text: str, marker: str) -> int:
    assert marker in text, marker
    return text[: text.index(marker)].count("\n") + 1


# ------------------------------------------------------------------ entities and DTDs


def xxe_file(tmp_path: Path) -> str:
    secret = tmp_path / "secret.txt"
    secret.write_text(SECRET, encoding="utf-8")
    return (f'<?xml version="1.0"?>\n<!DOCTYPE PUPPETSTUDIO [\n'
            f'  <!ENTITY x SYSTEM "{secret.as_uri()}">\n]>\n'
            '<PUPPETSTUDIO VERSION="1" NAME="&x;"><SKELETONBONES>'
            '<SKELETONBONE ID="0" NAME="&x;"><TAILNODE X="0" Y="0" Z="0"/>'
            '<ENDNODE X="1" Y="0" Z="0"/></SKELETONBONE></SKELETONBONES></PUPPETSTUDIO>\n')


def test_an_external_entity_never_reads_a_local_file(tmp_path: Path) -> None:
    text = xxe_file(tmp_path)
    path = write(tmp_path, text)
    error = refusal(path)
    assert "DOCTYPE" in error.message and "safety" in error.message
    assert error.line == 2
    assert SECRET not in str(error)
    assert [SECRET not in str(e) for e in validate_file(path)] == [True]
    # Defence in depth: even the bare parser, without our text scan, leaves it unresolved.
    in_text = text.split("<PUPPETSTUDIO")[0] + "<PUPPETSTUDIO>&x;</PUPPETSTUDIO>"
    root = etree.fromstring(in_text.encode(), safe_parser())
    assert SECRET not in etree.tostring(root, encoding="unicode")
    assert SECRET not in "".join(root.itertext())


def test_an_entity_declaration_hidden_in_utf16_is_refused(tmp_path: Path) -> None:
    text = xxe_file(tmp_path).replace('<?xml version="1.0"?>', "")
    path = write(tmp_path, codecs.BOM_UTF16_LE + text.encode("utf-16-le"))
    assert "DOCTYPE" in refusal(path).message


def test_an_external_dtd_is_refused_without_touching_the_network(tmp_path: Path) -> None:
    path = write(tmp_path, '<!DOCTYPE PUPPETSTUDIO SYSTEM "http://192.0.2.1/evil.dtd">\n'
                           '<PUPPETSTUDIO VERSION="1" NAME="x"/>')
    started = time.perf_counter()
    assert "DOCTYPE" in refusal(path).message
    assert time.perf_counter() - started < 1.0


BILLION_LAUGHS = """<?xml version="1.0"?>
<!DOCTYPE lolz [
 <!ENTITY lol "lol">
 <!ENTITY lol1 "&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;">
 <!ENTITY lol2 "&lol1;&lol1;&lol1;&lol1;&lol1;&lol1;&lol1;&lol1;&lol1;&lol1;">
 <!ENTITY lol3 "&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;">
 <!ENTITY lol4 "&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;">
 <!ENTITY lol5 "&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;">
 <!ENTITY lol6 "&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;">
 <!ENTITY lol7 "&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;">
 <!ENTITY lol8 "&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;">
 <!ENTITY lol9 "&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;">
]>
<PUPPETSTUDIO VERSION="1" NAME="&lol9;"/>
"""


def test_billion_laughs_fails_fast(tmp_path: Path) -> None:
    path = write(tmp_path, BILLION_LAUGHS)
    started = time.perf_counter()
    error = refusal(path)
    assert time.perf_counter() - started < 1.0  # a safety bound, not a benchmark
    assert "DOCTYPE" in error.message
    started = time.perf_counter()
    with pytest.raises(etree.XMLSyntaxError):  # and the bare parser does not expand it
        etree.fromstring(BILLION_LAUGHS.encode(), safe_parser())
    assert time.perf_counter() - started < 1.0


# ------------------------------------------------------------------ not XML at all


def test_a_truncated_file_names_its_line(tmp_path: Path, good: str) -> None:
    cut = good[: len(good) // 2]
    path = write(tmp_path, cut)
    error = refusal(path)
    match = re.match(rf"{re.escape(str(path))}:(\d+): ", str(error))
    assert match and int(match.group(1)) > 1
    assert abs(int(match.group(1)) - cut.count("\n")) <= 1
    assert "well-formed" in error.message and "cut short" in error.message


@pytest.mark.parametrize(("data", "words"), [
    (b"", "is empty"),
    (b"  \n\t\n", "is empty"),
    (bytes(range(256)) * 8, "binary file"),
    (b"<PUPPETSTUDIO VERSION=\"1\" NAME=\"Fr\xf6sch\"/>", "not valid UTF-8"),
    (b"just some notes about my frog\n", "not an XML file"),
    (b'<?xml version="1.0" encoding="klingon-8"?><PUPPETSTUDIO/>', "unknown text encoding"),
])
def test_files_that_are_not_puppet_xml_get_a_sentence(tmp_path: Path, data: bytes,
                                                      words: str) -> None:
    assert words in refusal(write(tmp_path, data)).message


@pytest.mark.parametrize(("data", "words"), [
    (b'<?xml version="1.0" encoding="base64"?><PUPPETSTUDIO VERSION="1"/>',
     "declares the encoding 'base64', which is not a text encoding"),
    (b'<?xml version="1.0" encoding="rot13"?><PUPPETSTUDIO VERSION="1"/>',
     "which is not a text encoding"),
    (b'<?xml version="1.0" encoding="' + b"x" * 5000 + b'"?><PUPPETSTUDIO VERSION="1"/>',
     "unknown text encoding"),
])
def test_an_encoding_that_is_no_text_encoding_is_one_sentence(tmp_path: Path, data: bytes,
                                                              words: str) -> None:
    message = refusal(write(tmp_path, data)).message
    assert words in message and "LookupError" not in message and len(message) < 200


@pytest.mark.parametrize("encoding", ["utf-16", "utf-16-le", "utf-16-be", "utf-32",
                                      "utf-32-le", "utf-32-be"])
def test_utf16_and_utf32_puppet_files_are_read(tmp_path: Path, good: str,
                                               encoding: str) -> None:
    mesh = tmp_path / "octa.obj"  # the good file's mesh lies beside it
    assert mesh.exists()
    text = good.replace('encoding="UTF-8"', f'encoding="{encoding.upper()}"')
    puppet = load_puppet(write(tmp_path, text.encode(encoding)))
    assert puppet.name == "Frög & <friends>" and len(puppet.rig.bones) == 3


@pytest.mark.parametrize("tail", ["trailing notes\n", "<!-- end -->\nx", "\n\n  ."])
def test_text_after_a_complete_file_is_not_called_cut_short(tmp_path: Path, good: str,
                                                            tail: str) -> None:
    error = refusal(write(tmp_path, good + tail))
    assert "cut short" not in error.message
    assert "there is text after the end of the document" in error.message


def test_a_second_top_level_element_left_open_is_cut_short(tmp_path: Path) -> None:
    error = refusal(write(tmp_path, "<SKELETONBONES/>\n<CONNECTIONS>\n"))
    assert "cut short" in error.message and "<CONNECTIONS> element opened on line 2" in \
        error.message and error.line == 2


@pytest.mark.parametrize("kind", ["fifo", "/dev/zero", "/dev/null"])
def test_pipes_and_devices_named_xml_are_refused_at_once(tmp_path: Path, kind: str) -> None:
    path = tmp_path / "puppet.xml"
    if kind == "fifo":
        os.mkfifo(path)  # reading it would wait for a writer forever
    else:
        path.symlink_to(kind)
    started = time.perf_counter()
    error = refusal(path)
    assert ("is a pipe (FIFO)" if kind == "fifo" else "is a device") in error.message
    assert time.perf_counter() - started < 5.0  # the refusal, not a 64 MiB read


@pytest.mark.parametrize("root", ['<PUPPETSTUDIO xmlns="urn:frog" VERSION="1">',
                                  '<p:PUPPETSTUDIO xmlns:p="urn:frog" VERSION="1">'])
def test_a_namespaced_root_does_not_skip_the_schema(tmp_path: Path, root: str) -> None:
    end = "</p:PUPPETSTUDIO>" if root.startswith("<p:") else "</PUPPETSTUDIO>"
    error = refusal(write(tmp_path, f"{root}<SKELETONBONES/><WINGS/>{end}"))
    assert "in the XML namespace 'urn:frog'; puppet files use no namespace" in error.message


def test_a_path_with_a_nul_byte_is_one_line(tmp_path: Path) -> None:
    with pytest.raises(PuppetFileError) as caught:
        load_puppet(Path(str(tmp_path / "pup") + "\0pet.xml"))
    error = caught.value
    assert "the path contains a NUL byte" in str(error) and "\0" not in str(error)


def test_an_element_after_our_root_is_named(tmp_path: Path, good: str) -> None:
    text = good + "<SKELETONBONES/>\n"
    error = refusal(write(tmp_path, text))
    assert "<SKELETONBONES> element outside PUPPETSTUDIO" in error.message
    assert error.line == text.count("\n")


def test_latin1_bytes_are_fine_when_the_file_says_so(tmp_path: Path) -> None:
    data = (b'<?xml version="1.0" encoding="ISO-8859-1"?>\n'
            b'<PUPPETSTUDIO VERSION="1" NAME="Fr\xf6sch"/>')
    assert load_puppet(write(tmp_path, data)).name == "Frösch"


def test_a_huge_file_is_refused_before_it_is_read(tmp_path: Path) -> None:
    path = tmp_path / "huge.xml"
    with path.open("wb") as stream:
        stream.truncate(MAX_FILE_BYTES + 1)  # sparse: costs no disk space
    started = time.perf_counter()
    assert "MiB" in refusal(path).message
    assert time.perf_counter() - started < 1.0


def test_missing_files_and_folders_are_named(tmp_path: Path) -> None:
    assert "does not exist" in refusal(tmp_path / "nowhere.xml").message
    (tmp_path / "folder.xml").mkdir()
    assert "folder" in refusal(tmp_path / "folder.xml").message


# ------------------------------------------------------------------ well-formed but wrong

# (text to replace, replacement, words of the message, text marking the reported line, or None
# for the line where the replacement starts)
BROKEN = [
    ('<SKELETONBONE ID="1"', '<SKELETONBONE ID="abc"',
     "SKELETONBONE ID='abc' is not a whole number", None),
    ('<TAILNODE X="0.1"', '<TAILNODE X="0,1"', "TAILNODE X='0,1' is not a number", None),
    ('<TAILNODE X="0.1"', '<TAILNODE X="NaN"', "TAILNODE X='NaN' is not a finite number",
     None),
    ('<ENDNODE X="0.5"', '<ENDNODE X="-inf"', "is not a finite number", None),
    ('STIFFNESS="0.35"', 'STIFFNESS="1e999"', "too large", None),
    ('CUTMARK="1"', 'CUTMARK="yes"', "CUTMARK='yes' is not 0 or 1", None),
    ('TYPE="lock"', 'TYPE="spring"', "TYPE='spring' is not one of rotation, translation, lock",
     None),
    ('SOLVER="verlet"', 'SOLVER="rk4"', "SOLVER='rk4' is not one of xpbd, euler, verlet", None),
    ('TIMESTEP="0.25"', 'TIMESTEP="-1.0"', "TIMESTEP='-1.0' must be between 0.2 and 2",
     None),
    ('<LAYER NAME="fat" DEPTH="-0.4" SOFTNESS="0.75" MASS="3.5"',
     '<LAYER NAME="fat" DEPTH="-0.4" SOFTNESS="0.75" MASS="-3.5"',
     "LAYER MASS='-3.5' must be positive and at most 100", None),
    ('SOFTNESS="2.0" MASS="0.3333333333333333" DAMPING="0.0"',
     'SOFTNESS="2.0" MASS="0.3333333333333333" DAMPING="NaN"',
     "LAYER DAMPING='NaN' is not a finite number", None),
    ('DEPTH="-1.25"', 'DEPTH="deep"', "LAYER DEPTH='deep' is not a number", None),
    ('<LAYER NAME="fat"', '<LAYER COLOUR="pink" NAME="fat"', "attribute 'COLOUR' is not allowed",
     None),
    ('<INNERLAYER TARGETCOUNT="4" INSET="0.55">\n    <POINTS COUNT="4">\n      ',
     '<INNERLAYER TARGETCOUNT="4" INSET="0.55">\n    <POINTS COUNT="4">\n      nan ',
     "POINTS holds a value that is not a finite number", '<POINTS COUNT="4">'),
    ('<POINTS COUNT="4">', '<POINTS COUNT="5">', "POINTS COUNT='5' but it holds 4", None),
    ('<BINDING COUNT="2">0 2</BINDING>', '<BINDING COUNT="2">0 x</BINDING>',
     "BINDING holds 'x', which is not a whole number", None),
    # unknown ids
    ('PARENT="1" CHILD="2"', 'PARENT="1" CHILD="12"',
     "link 2 names child element 12, which does not exist", None),
    ('<LINKREF ID="2"/>', '<LINKREF ID="9"/>',
     "connection 2 names link 9, which does not exist", '<CONNECTION ID="2"'),
    ('<FIXEDEND ELEMENT="2"/>', '<FIXEDEND ELEMENT="77"/>',
     "connection 1 fixes element 77, which does not exist", '<CONNECTION ID="1"'),
    ('NAME="upper lip" CUTMARK="1" RELATEDLINK="1"', 'NAME="upper lip" CUTMARK="1" '
     'RELATEDLINK="8"', "element 0 names related link 8, which does not exist", None),
    ('<FINGER02 RELATEDLINK="3" RELATEDCONN="2"', '<FINGER02 RELATEDLINK="3" RELATEDCONN="6"',
     "FINGER02 drives connection 6, which does not exist", None),
    ('<FINGER01 RELATEDLINK="1"', '<FINGER01 RELATEDLINK="55"',
     "FINGER01 drives link 55, which does not exist", None),
    ('GAIN="-0.5"', 'GAIN="NaN"', "FINGER02 GAIN='NaN' is not a finite number", None),
    ('MODE="rate"', 'MODE="sideways"',
     "FINGER02 MODE='sideways' is not one of absolute, relative, rate", None),
    ('INVERT="1" MODE="rate"', 'INVERT="maybe" MODE="rate"',
     "FINGER02 INVERT='maybe' is not 0 or 1", None),
    # duplicate ids
    ('<SKELETONBONE ID="1"', '<SKELETONBONE ID="0"', "SKELETONBONE ID='0' is already used by "
     "the SKELETONBONE on line", None),
    ('<BOX ID="6"', '<BOX ID="2"', "BOX ID='2' is already used by the SKELETONBONE", None),
    ('<LINK ID="2"', '<LINK ID="1"', "LINK ID='1' is already used by the LINK on line", None),
    ('<CONNECTION ID="2"', '<CONNECTION ID="1"', "CONNECTION ID='1' is already used", None),
    # bindings and the inner layer
    ('<BINDING COUNT="2">0 2</BINDING>', '<BINDING COUNT="2">0 4</BINDING>',
     "bone 0 binds inner-layer point 4, but the inner layer has only 4 points", None),
    ('<BINDING COUNT="1">3</BINDING>', '<BINDING COUNT="1">-3</BINDING>',
     "box 5 binds inner-layer point -3", None),
    ('<VERTEXMAP COUNT="6">0 1 2 3 0 1</VERTEXMAP>', '<VERTEXMAP COUNT="6">0 1 2 9 0 1'
     '</VERTEXMAP>', "VERTEXMAP names inner point 9, but POINTS holds only 4 points", None),
    ('<VERTEXMAP COUNT="6">0 1 2 3 0 1</VERTEXMAP>', '<VERTEXMAP COUNT="5">0 1 2 3 0'
     '</VERTEXMAP>', "OUTEROFFSETS holds 6 offsets but VERTEXMAP maps 5", '<OUTEROFFSETS'),
    # shapes that would break the solver
    ('A1="0.3"', 'A1="0.0"', "ELLIPSOID radii A1 A2 A3 must be positive", None),
    ('<ORIENTATION W="0.5" X="0.5" Y="0.5" Z="0.5"/>', '<ORIENTATION W="0" X="0" Y="0" Z="0"/>',
     "ORIENTATION orientation is the zero quaternion", None),
    ('<AXISORIENTATION W="0.8" X="-0.36" Y="0.48" Z="0.0"/>',
     '<AXISORIENTATION W="0" X="0" Y="0" Z="0"/>',
     "AXISORIENTATION orientation is the zero quaternion", None),
    ('<AXISORIENTATION W="0.8"', '<AXISORIENTATION W="inf"',
     "AXISORIENTATION W='inf' is not a finite number", None),
    ('KEEPDIRECTION="1"', 'KEEPDIRECTION="maybe"', "KEEPDIRECTION='maybe' is not 0 or 1",
     None),
    ('<AXISORIENTATION W="0.8"', '<AXISORIENTATION W="1e8"',
     "AXISORIENTATION W='1e8' must be between", None),
    # numbers the solvers would crash, overflow or hang on (the declared ranges)
    ('SIMULATIONRATEHZ="60.0"', 'SIMULATIONRATEHZ="1e300"',
     "SIMULATIONRATEHZ='1e300' must be between 30 and 120", None),
    ('SUBSTEPS="8"', 'SUBSTEPS="100000000"', "SUBSTEPS='100000000' must be between 4 and 64",
     None),
    ('CONSTRAINTLOOPS="5"', 'CONSTRAINTLOOPS="100000"',
     "CONSTRAINTLOOPS='100000' must be between 0 and 10", None),
    ('SPRINGCONSTANT="12.5"', 'SPRINGCONSTANT="1e9"',
     "SPRINGCONSTANT='1e9' must be between 0.5 and 20", None),
    ('<SKELETONBONE ID="1"', '<SKELETONBONE ID="99999999999999999999"',
     "SKELETONBONE ID='99999999999999999999' is too large", None),
    ('<LINK ID="2"', '<LINK ID="' + "9" * 5000 + '"', "LINK ID='99999", None),
    ('<TAILNODE X="0.1"', '<TAILNODE X="1e308"',
     "TAILNODE X='1e308' must be between -10000000 and 10000000", None),
    ('HALFANGLE="0.4"', 'HALFANGLE="4"', "CONE HALFANGLE='4' must be between 0 and π", None),
    ('HALFANGLE="0.4"', 'HALFANGLE="-0.1"', "CONE HALFANGLE='-0.1' must be between 0 and π",
     None),
    ('MAXSTEP="0.05"', 'MAXSTEP="-1"', "LINK MAXSTEP='-1' must be positive and at most π", None),
    ('MAXSTEP="0.05"', 'MAXSTEP="0"', "LINK MAXSTEP='0' must be positive and at most π", None),
    ('STIFFNESS="0.35"', 'STIFFNESS="2"', "LINK STIFFNESS='2' must be between 0 and 1", None),
    ('<RANGE PLANE="XY" MIN="-0.5"', '<RANGE PLANE="XY" MIN="-7"',
     "RANGE MIN='-7' must be between -π and π", None),
    ('<RANGE PLANE="XY" MIN="-0.5" MAX="0.7"', '<RANGE PLANE="XY" MIN="0.9" MAX="0.7"',
     "link 1 has an inverted XY range 0.9..0.7", '<LINK ID="1"'),
    ('<TRANSLATION MIN="-0.2" MAX="0.45"', '<TRANSLATION MIN="0.5" MAX="0.45"',
     "link 2 has an inverted translation range", '<LINK ID="2"'),
    ('E="0.7" N="1.3"', 'E="1e-9" N="1.3"', "ELLIPSOID E='1e-9' must be between 0.1 and 4",
     None),
    ('A1="0.3"', 'A1="1e300"', "ELLIPSOID A1='1e300' must be positive and at most 20000000",
     None),
    ('QW="0.9" QX="0.1" QY="-0.2" QZ="0.3"', 'QW="1e-300" QX="0" QY="0" QZ="0"',
     "ELLIPSOID orientation is the zero quaternion", None),
    ('UPPER="0.8726646259971648"', 'UPPER="-0.5"', "MAGNET LOWER='-0.1' is above UPPER='-0.5'",
     None),
    ('STRENGTH="0.25"', 'STRENGTH="-3"', "MAGNET STRENGTH='-3' must be between 0 and 100", None),
    ('<FINGER INDEX="1" REST="0.1" MIN="0.05" MAX="0.9"',
     '<FINGER INDEX="1" REST="0.1" MIN="0.95" MAX="0.9"',
     "GLOVEPROFILE FINGER 1 has MIN='0.95' and MAX='0.9': MIN must be below MAX", None),
    ('<FINGER INDEX="1" REST="0.1" MIN="0.05" MAX="0.9"',
     '<FINGER INDEX="1" REST="0.1" MIN="0.9" MAX="0.9"', "MIN must be below MAX", None),
    ('<FINGER INDEX="1" REST="0.1"', '<FINGER INDEX="1" REST="7"',
     "FINGER REST='7' must be between 0 and 1", None),
    ('GAIN="-0.5"', 'GAIN="1e6"', "FINGER02 GAIN='1e6' must be between -5 and 5", None),
    ('BENDS="0.1 0.9 0.9 0.9 0.1"', 'BENDS="0.1 0.9 1e999 0.9 0.1"',
     "EXPRESSION BENDS='1e999' is not a finite number", None),
    ('BENDS="0.1 0.9 0.9 0.9 0.1"', 'BENDS="0.1 0.9 3 0.9 0.1"',
     "each bend must be between 0 and 1", None),
    ('<INNERLAYER TARGETCOUNT="4"', '<INNERLAYER TARGETCOUNT="1000000000"',
     "INNERLAYER TARGETCOUNT='1000000000' must be between 1 and 10000", None),
    ('<CENTER X="1.0"', '<CENTER X="-1e12"', "CENTER X='-1e12' must be between", None),
    # connections that are no tree
    ('PARENT="5" CHILD="6"', 'PARENT="5" CHILD="1"', "connection 2 has a cycle: link 3 leads "
     "back to element 1", '<CONNECTION ID="2"'),
    ('PARENT="6" CHILD="7"', 'PARENT="6" CHILD="6"', "link 5 links element 6 to itself", None),
    ('PARENT="1" CHILD="2"', 'PARENT="2" CHILD="2"', "link 2 links element 2 to itself", None),
    ('PARENT="0" CHILD="1"', 'PARENT="1" CHILD="0"', "connection 1 cannot reach link 1",
     '<CONNECTION ID="1"'),
    ('PARENT="6" CHILD="7"', 'PARENT="6" CHILD="2"', "link 5 gives element 2 a second parent",
     None),
    ('PARENT="5" CHILD="6"', 'PARENT="0" CHILD="6"', "connection 2 cannot reach link 3 from "
     "its root element 1", '<CONNECTION ID="2"'),
    ('<TAILNODE X="0.5" Y="0.1" Z="3.0"/>\n      <ENDNODE X="0.6" Y="0.2" Z="3.5"/>',
     '<TAILNODE X="0.5" Y="0.1" Z="3.0"/>\n      <ENDNODE X="0.5" Y="0.1" Z="3.0"/>',
     "element 2 is a bone of zero length", '<SKELETONBONE ID="2"'),
    # what only the schema forbids
    ('<SKELETONBONE ID="1" ', '<SKELETONBONE ', "SKELETONBONE has no ID attribute", None),
    ('<TAILNODE X="0.3"', '<WINGS/><TAILNODE X="0.3"', "Element 'WINGS': This element is "
     "not expected", None),
    ('<BOX ID="6"', '<BOX COLOR="red" ID="6"', "attribute 'COLOR' is not allowed", None),
    ('<TAILNODE X="0.3" Y="0.0" Z="2.5"/>', '<TAILNODE X="0.3" Y="0.0"/>',
     "attribute 'Z' is required but missing", None),
]


@pytest.mark.parametrize(("old", "new", "words", "marker"), BROKEN,
                         ids=[case[2][:40] for case in BROKEN])
def test_a_broken_value_is_named_with_its_line(tmp_path: Path, good: str, old: str, new: str,
                                               words: str, marker: str | None) -> None:
    assert old in good, old
    text = good.replace(old, new, 1)
    error = refusal(write(tmp_path, text))
    assert words in error.message
    expected = line_of(text, marker) if marker else good[: good.index(old)].count("\n") + 1
    assert error.line == expected
    assert words in " / ".join(e.message for e in validate_file(tmp_path / "bad.xml"))


def test_more_skin_layers_than_allowed_are_refused_at_the_first_extra_one(
        tmp_path: Path, good: str) -> None:
    marker = '<LAYER NAME="fat"'
    extra = "".join(f'<LAYER NAME="extra {i}"/>\n' for i in range(MAX_EXTRA_LAYERS))
    text = good.replace(marker, extra + marker, 1)
    error = refusal(write(tmp_path, text))
    assert f"at most {MAX_EXTRA_LAYERS}" in error.message
    assert error.line == line_of(text, marker)  # the ninth layer: the first one too many

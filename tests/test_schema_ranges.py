"""The schema says what the model declares: every number's range in resources/schema/puppet.xsd
is the range declared next to the model field (app.model.ranges), so a file the schema passes is
one the reader passes, and a third-party tool reading the schema learns the real limits."""

from __future__ import annotations

import math

import pytest
from lxml import etree

from app.model.expressions import BEND
from app.model.geometry import COORDINATE, SIZE
from app.model.glove_profile import FingerCalibration
from app.model.hand import FingerObject, HandControl
from app.model.io.puppet_xml import SCHEMA_PATH, skin_attribute
from app.model.puppet import InnerLayerParameters
from app.model.ranges import INT64_MAX, Range, declared_ranges, range_of
from app.model.rig import ANGLE, ID, REFERENCE, Connection, Link, Magnet, Superquadric
from app.model.skin_parameters import SkinLayer, SkinParameters

XS = "{http://www.w3.org/2001/XMLSchema}"
INT64_MIN = -INT64_MAX - 1

# named simple type of the schema → every declared range it stands for
NAMED_TYPES: dict[str, list[Range]] = {
    "coordinate": [COORDINATE],
    "size": [SIZE],
    "angle": [ANGLE, range_of(Magnet, "lower"), range_of(Magnet, "upper")],
    "halfTurn": [range_of(Link, "cone_half_angle"), range_of(Magnet, "reach")],
    "maxStep": [range_of(Link, "max_step")],
    "exponent": [range_of(Superquadric, "e"), range_of(Superquadric, "n")],
    "strength": [range_of(Magnet, "strength")],
    "gain": [range_of(FingerObject, "gain"), range_of(HandControl, "yaw_gain")],
    "matrixId": [range_of(Link, "link_matrix_id"), range_of(Connection, "conn_matrix_id")],
    "elementId": [ID],
    "id": [REFERENCE],
    "unitInterval": [range_of(Link, "stiffness"), range_of(InnerLayerParameters, "inset"),
                     BEND, *declared_ranges(FingerCalibration).values()],
}


@pytest.fixture(scope="module")
def schema() -> etree._ElementTree:
    return etree.parse(str(SCHEMA_PATH))


def facets(restriction: etree._Element) -> tuple[float, float, bool, bool]:
    """(low, high, low open, high open) of an xs:restriction (xs:long / xs:int bounds when
    a facet is not given)."""
    base = restriction.get("base")
    low, high = {"xs:long": (INT64_MIN, INT64_MAX), "xs:int": (-2**31, 2**31 - 1)}.get(
        base, (-math.inf, math.inf))
    low_open = high_open = False
    for facet in restriction:
        if not isinstance(facet.tag, str):
            continue
        name, value = facet.tag.removeprefix(XS), float(facet.get("value"))
        if name in ("minInclusive", "minExclusive"):
            low, low_open = value, name == "minExclusive"
        if name in ("maxInclusive", "maxExclusive"):
            high, high_open = value, name == "maxExclusive"
    return low, high, low_open, high_open


def same(restriction: etree._Element, declared: Range) -> bool:
    low, high, low_open, high_open = facets(restriction)
    return (math.isclose(low, declared.low) and math.isclose(high, declared.high)
            and (low_open, high_open) == (declared.low_open, declared.high_open))


@pytest.mark.parametrize("name", sorted(NAMED_TYPES))
def test_a_named_type_of_the_schema_is_the_declared_range(schema, name: str) -> None:
    restriction = schema.find(f"{XS}simpleType[@name='{name}']/{XS}restriction")
    assert restriction is not None, name
    for declared in NAMED_TYPES[name]:
        assert same(restriction, declared), (name, facets(restriction), declared)


def inline_restriction(schema, owner_xpath: str, attribute: str) -> etree._Element:
    found = schema.xpath(f"{owner_xpath}//xs:attribute[@name='{attribute}']"
                         "/xs:simpleType/xs:restriction", namespaces={"xs": XS[1:-1]})
    assert len(found) == 1, (owner_xpath, attribute)
    return found[0]


SKIN = "//xs:element[@name='SKINSIMULATION']/xs:complexType"
LAYER = "//xs:element[@name='LAYER']"


@pytest.mark.parametrize("field_name", list(declared_ranges(SkinParameters)))
def test_every_skin_parameter_has_its_declared_range_in_the_schema(schema, field_name) -> None:
    restriction = inline_restriction(schema, SKIN, skin_attribute(field_name))
    assert same(restriction, range_of(SkinParameters, field_name))


@pytest.mark.parametrize("field_name", list(declared_ranges(SkinLayer)))
def test_every_skin_layer_value_has_its_declared_range_in_the_schema(schema,
                                                                      field_name) -> None:
    restriction = inline_restriction(schema, LAYER, field_name.upper())
    assert same(restriction, range_of(SkinLayer, field_name))


def test_the_inner_layer_target_count_has_its_declared_range(schema) -> None:
    restriction = inline_restriction(schema, "//xs:element[@name='INNERLAYER']",
                                     "TARGETCOUNT")
    assert same(restriction, range_of(InnerLayerParameters, "target_count"))


def test_no_number_of_the_schema_is_left_without_a_range(schema) -> None:
    """Every attribute typed as a bare xs:double would accept 1e308: none may be left."""
    bare = schema.xpath("//xs:attribute[@type='xs:double' or @type='xs:nonNegativeInteger' "
                        "or @type='xs:positiveInteger']/@name", namespaces={"xs": XS[1:-1]})
    # COUNT is checked against the list it counts, VERSION against the versions we read
    assert set(bare) <= {"COUNT", "VERSION"}, bare


@pytest.mark.parametrize("field_name, attribute", [("sigma", "SIGMA"), ("latex", "LATEX"),
                                                   ("bend_rate", "BENDRATE")])
def test_the_hand_settings_have_their_declared_ranges(schema, field_name, attribute) -> None:
    restriction = inline_restriction(schema, "//xs:element[@name='HANDOBJECT']", attribute)
    assert same(restriction, range_of(HandControl, field_name))

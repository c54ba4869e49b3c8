"""A puppet saved before the skin ranges were narrowed to what the solvers can take (spring
constant up to 100, substeps up to 256, ...) still opens: each such value is clamped into
today's range and the user is told which file, attribute, old and new value. What was never a
valid value (not a number, beyond even the old ranges) is still refused in one line."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from app.cli import info
from app.model.errors import PuppetFileError
from app.model.io.puppet_xml import load_puppet, save_puppet, validate_file

PUPPETS = Path(__file__).resolve().parents[1] / "resources" / "puppets"


def old_frog(folder: Path, **attributes: str) -> Path:
    """The sample frog with SKINSIMULATION attributes replaced (as an older studio wrote)."""
    text = (PUPPETS / "frog.xml").read_text(encoding="utf-8")
    start = text.index("<SKINSIMULATION")
    end = text.index(">", start)
    element = text[start:end]
    for name, value in attributes.items():
        head = f' {name}="'
        assert head in element, name
        i = element.index(head) + len(head)
        element = element[:i] + value + element[element.index('"', i):]
    path = folder / "old frog.xml"
    path.write_text(text[:start] + element + text[end:], encoding="utf-8")
    shutil.copy(PUPPETS / "frog.obj", folder / "frog.obj")
    return path


def test_old_skin_values_are_clamped_with_a_warning_naming_file_attribute_and_values(
        tmp_path: Path) -> None:
    path = old_frog(tmp_path, SPRINGCONSTANT="100", SUBSTEPS="200", TIMESTEP="4.5")
    puppet = load_puppet(path)
    assert puppet.skin.spring_constant == pytest.approx(20.0)
    assert puppet.skin.substeps == 64 and isinstance(puppet.skin.substeps, int)
    assert puppet.skin.timestep == pytest.approx(2.0)
    assert puppet.skin.problems() == []  # usable as it is: the pipeline takes it
    # the rest as written
    assert puppet.skin.compliance == load_puppet(PUPPETS / "frog.xml").skin.compliance
    warnings = puppet.load_warnings
    assert len(warnings) == 3, warnings
    spring = next(w for w in warnings if "SPRINGCONSTANT" in w)
    assert str(path) in spring and "'100'" in spring and "clamped to 20.0" in spring
    assert "between 0.5 and 20" in spring
    substeps = next(w for w in warnings if "SUBSTEPS" in w)
    assert "'200'" in substeps and "clamped to 64" in substeps
    line = (path.read_text(encoding="utf-8")[:path.read_text(encoding="utf-8")
                                              .index("<SKINSIMULATION")].count("\n") + 1)
    assert spring.startswith(f"{path}:{line}: ")  # the element's line, like an error
    assert validate_file(path) == []  # it opens, so it is valid (with warnings)


def test_a_clamped_puppet_saves_the_clamped_values_and_reopens_without_warnings(
        tmp_path: Path) -> None:
    path = old_frog(tmp_path, SPRINGCONSTANT="100", SIMULATIONRATEHZ="10.0",
                    SPRINGVELOCITYDAMPING="1.0", COMPLIANCE="0.5")
    puppet = load_puppet(path)
    assert (puppet.skin.simulation_rate_hz, puppet.skin.spring_velocity_damping,
            puppet.skin.compliance) == pytest.approx((30.0, 0.9, 1e-4))
    again = tmp_path / "saved.xml"
    save_puppet(puppet, again)
    reopened = load_puppet(again)
    assert reopened.load_warnings == []
    assert reopened.skin == puppet.skin


def test_an_in_range_file_opens_without_warnings() -> None:
    assert load_puppet(PUPPETS / "frog.xml").load_warnings == []


@pytest.mark.parametrize(("attribute", "value", "words"), [
    ("SPRINGCONSTANT", "stiff", "SPRINGCONSTANT='stiff' is not a number"),
    ("SUBSTEPS", "16.5", "SUBSTEPS='16.5' is not a whole number"),
    ("SPRINGCONSTANT", "nan", "is not a finite number"),
    # beyond what any studio ever wrote: still refused, not silently clamped
    ("SPRINGCONSTANT", "1e9", "SPRINGCONSTANT='1e9' must be between 0.5 and 20"),
    ("SUBSTEPS", "0", "SUBSTEPS='0' must be between 4 and 64"),
])
def test_a_malformed_or_absurd_skin_value_is_still_a_clear_error(
        tmp_path: Path, attribute: str, value: str, words: str) -> None:
    path = old_frog(tmp_path, **{attribute: value})
    with pytest.raises(PuppetFileError) as caught:
        load_puppet(path)
    assert words in caught.value.message and caught.value.path == str(path)
    assert "\n" not in str(caught.value)


def test_the_cli_opens_an_old_file_and_says_what_it_clamped(tmp_path: Path, capsys) -> None:
    path = old_frog(tmp_path, SPRINGCONSTANT="100")
    assert info(path) == 0
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("warning: ") and str(path) in err[0]
    assert "SPRINGCONSTANT='100'" in err[0] and "clamped to 20.0" in err[0]


def test_the_studio_opens_an_old_file_and_says_what_it_clamped(qtbot, tmp_path: Path) -> None:
    from app.widgets.main_window import MainWindow

    path = old_frog(tmp_path, SUBSTEPS="200")
    window = MainWindow()
    qtbot.addWidget(window)
    assert window.open_file(path, confirm=False)
    assert window.puppet.skin.substeps == 64
    message = window.statusBar().currentMessage()
    assert "1 value(s) changed" in message and "SUBSTEPS='200'" in message
    assert "clamped to 64" in message

"""The test harness itself: a failing test whose traceback has an entry without a line number
is reported, not turned into a pytest INTERNALERROR that ends the session (exit 3)."""

from __future__ import annotations

import traceback
from dataclasses import dataclass
from types import FrameType, TracebackType

import pytest
from conftest import line_numbered


@dataclass
class LinelessEntry:
    """A traceback entry as Python 3.11 gives one for a frame standing on compiler-generated
    cleanup code: everything but the line."""

    tb_frame: FrameType
    tb_lasti: int
    tb_next: object
    tb_lineno: int | None = None


def _inner() -> None:
    raise ValueError("deep down")


def _outer() -> None:
    _inner()


def _raised() -> ValueError:
    try:
        _outer()
    except ValueError as error:
        return error
    raise AssertionError("no error")


def _entries(tb: TracebackType | None) -> list[TracebackType]:
    out = []
    while tb is not None:
        out.append(tb)
        tb = tb.tb_next
    return out


def test_a_traceback_with_every_line_is_left_alone() -> None:
    assert line_numbered(_raised().__traceback__) is None


def test_an_entry_without_a_line_gets_its_functions_line_and_pytest_can_report_it() -> None:
    error = _raised()
    real = _entries(error.__traceback__)
    assert [e.tb_frame.f_code.co_name for e in real] == ["_raised", "_outer", "_inner"]
    chain: object = None
    for entry in reversed(real):  # the same frames, the middle one without its line
        line = None if entry.tb_frame.f_code.co_name == "_outer" else entry.tb_lineno
        chain = LinelessEntry(entry.tb_frame, entry.tb_lasti, chain, line)
    repaired = line_numbered(chain)  # type: ignore[arg-type]
    assert isinstance(repaired, TracebackType)
    fixed = _entries(repaired)
    assert [e.tb_lineno for e in fixed] == [
        real[0].tb_lineno, _outer.__code__.co_firstlineno + 1, real[2].tb_lineno]
    assert "_outer" in "".join(traceback.format_tb(repaired))
    report = str(pytest.ExceptionInfo.from_exc_info((ValueError, error, repaired))
                 .getrepr(style="long"))
    assert "deep down" in report and "_outer()" in report

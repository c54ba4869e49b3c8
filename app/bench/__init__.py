"""Benchmarks: ``python -m app bench NAME [--json]``.

Speed targets are checked here, side by side with peers in one process — never by timed unit
tests, because the machines are shared and noisy. Each benchmark is a module of this package
with ``run(as_json: bool) -> int`` and a one-line ``SUMMARY``.
"""

from __future__ import annotations

import importlib
import pkgutil


def available() -> dict[str, str]:
    """Benchmark name → one-line summary, for every module in this package."""
    found = {}
    for info in pkgutil.iter_modules(__path__):
        if info.name.startswith("_"):
            continue
        module = importlib.import_module(f"{__name__}.{info.name}")
        found[info.name] = getattr(module, "SUMMARY", "")
    return found


def run(name: str, as_json: bool) -> int:
    module = importlib.import_module(f"{__name__}.{name}")
    return int(module.run(as_json))

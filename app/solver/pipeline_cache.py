"""Built skin pipelines kept by what they were built from, so a second Performance of the same
puppet (the export's bake after the live view, a take's playback, the bench's bake after its
recording) copies the bind-time work instead of redoing it.

Binding is the slow part of starting a performance of the frog (weights, springs and the lip
collision sets: 1.3–2.9 s here), while a copy of the finished pipeline takes a few ms. What
is kept is the pipeline as :func:`~app.solver.pipeline.build_pipeline` returned it — before any
frame ran — and every caller gets its own deep copy, so performances never share state and a
copy steps bit for bit as a fresh build would.

The key is the whole puppet (pickled) plus the build options: any edit, even one binding
would not notice, builds anew — a miss costs only the build that would have run anyway.
"""

from __future__ import annotations

import copy
import hashlib
import pickle
import threading
from collections import OrderedDict

from app.model.puppet import Puppet
from app.solver.pipeline import SkinPipeline, build_pipeline

KEEP = 3  # pipelines of this many puppet states (a few tens of MB each for the frog)

_lock = threading.Lock()
_kept: OrderedDict[str, SkinPipeline] = OrderedDict()


def pipeline_key(puppet: Puppet, collision: bool, backend: str) -> str | None:
    """A fingerprint of the puppet and the options, or None when the puppet cannot be
    pickled (then nothing is cached)."""
    try:
        state = pickle.dumps((puppet, bool(collision), str(backend)), protocol=5)
    except Exception:  # noqa: BLE001 - an unpicklable puppet is simply built every time
        return None
    return hashlib.sha256(state).hexdigest()


def cached_pipeline(puppet: Puppet, collision: bool = True,
                    backend: str = "numba") -> SkinPipeline:
    """A pipeline for ``puppet`` as ``build_pipeline(puppet, collision=…, backend=…)`` makes
    it: a copy of one built before from the same puppet state, or a fresh build (kept)."""
    key = pipeline_key(puppet, collision, backend)
    if key is not None:
        with _lock:
            kept = _kept.get(key)
            if kept is not None:
                _kept.move_to_end(key)
        if kept is not None:
            return copy.deepcopy(kept)
    pipe = build_pipeline(puppet, collision=collision, backend=backend)
    if key is not None:
        pristine = copy.deepcopy(pipe)
        with _lock:
            _kept[key] = pristine
            _kept.move_to_end(key)
            while len(_kept) > KEEP:
                _kept.popitem(last=False)
    return pipe


def clear() -> None:
    with _lock:
        _kept.clear()

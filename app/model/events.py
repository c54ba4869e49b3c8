"""Change events of the document.

The document is plain Python (no Qt); views observe it through these psygnal signals so
they never poll. psygnal signals are synchronous callbacks; the GUI layer re-emits them as
Qt signals where it needs queued delivery across threads.
"""

from __future__ import annotations

from psygnal import Signal

__all__ = ["Signal", "DocumentEvents"]


class DocumentEvents:
    """The signals one puppet document emits.

    ``changed(topic)`` fires after every applied or reverted edit; ``topic`` names what
    changed ("hull", "inner_layer", "rig", "bone", "box", "link", "connection", "binding",
    "hand", "fingers", "glove_profile", "skin", "expressions", "path") so a view can refresh
    only what it shows.
    """

    changed = Signal(str)
    saved = Signal(str)

"""Change events of the document.

The document is plain Python (no Qt); views observe it through these psygnal signals so
they never poll. psygnal signals are synchronous callbacks; the GUI layer re-emits them as
Qt signals where it needs queued delivery across threads.
"""

from __future__ import annotations

from enum import StrEnum

from psygnal import Signal

__all__ = ["Signal", "DocumentEvents", "Topic"]


class Topic(StrEnum):
    """What an edit changed. A str enum, so listeners compare with members (``topic ==
    Topic.SKIN``) and a misspelt topic fails where it is raised, not silently downstream."""

    HULL = "hull"
    INNER_LAYER = "inner_layer"
    RIG = "rig"
    BONE = "bone"
    BOX = "box"
    LINK = "link"
    CONNECTION = "connection"
    BINDING = "binding"
    HAND = "hand"
    FINGERS = "fingers"
    GLOVE_PROFILE = "glove_profile"
    SKIN = "skin"
    EXPRESSIONS = "expressions"
    PATH = "path"
    NAME = "name"
    POSE = "pose"  # the rig's pose moved (not saved with the document)


class DocumentEvents:
    """The signals one puppet document emits.

    ``changed(topic)`` fires after every applied or reverted edit; ``topic`` (a
    :class:`Topic`) names what changed so a view can refresh only what it shows.
    """

    changed = Signal(str)
    saved = Signal(str)

"""Change topics are an enum: edits announce members, and a topic that does not exist is
refused where it is raised instead of silently reaching no view."""

from __future__ import annotations

import pytest

from app.model.edits import AddItem, SetAttribute
from app.model.events import Topic
from app.model.puppet import Puppet
from app.model.rig import Bone


def test_edits_announce_topic_members() -> None:
    puppet = Puppet()
    seen: list[object] = []
    puppet.events.changed.connect(seen.append)
    SetAttribute(puppet.skin, "timestep", 0.004, topic=Topic.SKIN).apply(puppet)
    edit = AddItem("bones", Bone(id=7, tail=(0.0, 0.0, 0.0), end=(1.0, 0.0, 0.0)))
    edit.apply(puppet)
    assert seen == [Topic.SKIN, Topic.BONE]
    assert all(type(t) is Topic for t in seen)
    assert seen[0] == "skin"  # still compares with the plain string a saved layout may hold


def test_an_unknown_topic_is_refused() -> None:
    with pytest.raises(ValueError):
        Puppet().notify("skn")

"""The docks mirroring the thesis's windows (THESIS §8): each one reads the
:class:`~app.widgets.session.StudioSession` and sends edits through ``session.push``; none
talks to another dock directly."""

from __future__ import annotations

from PySide6.QtWidgets import QDockWidget, QWidget

from app.widgets.docks.actions_dock import ActionsDock
from app.widgets.docks.connection_matrix_dock import ConnectionMatrixDock
from app.widgets.docks.data_glove_dock import DataGloveDock
from app.widgets.docks.expressions_dock import ExpressionsDock
from app.widgets.docks.link_options_dock import LinkOptionsDock
from app.widgets.docks.skeleton_dock import SkeletonDock
from app.widgets.docks.skin_dock import SkinDock
from app.widgets.docks.timeline_dock import TimelineDock
from app.widgets.session import StudioSession

__all__ = ["ActionsDock", "ConnectionMatrixDock", "DataGloveDock", "ExpressionsDock",
           "LinkOptionsDock", "SkeletonDock", "SkinDock", "TimelineDock", "create_docks"]


def create_docks(session: StudioSession, parent: QWidget) -> dict[str, QDockWidget]:
    """Every thesis dock, by objectName."""
    docks = [SkeletonDock(session, parent), LinkOptionsDock(session, parent),
             ActionsDock(session, parent), DataGloveDock(session, parent),
             ConnectionMatrixDock(session, parent), SkinDock(session, parent),
             ExpressionsDock(session, parent), TimelineDock(session, parent)]
    return {dock.objectName(): dock for dock in docks}

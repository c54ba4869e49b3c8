"""XPBD converges (issue 13): a lower compliance pulls the hull closer to the rig's target,
monotonically, down to exactly onto it at compliance 0; the softness has a visible effect."""

from __future__ import annotations

import numpy as np
import pytest
from frog_jaw import FROG, JAW
from frog_jaw import jaw_turned as _jaw

from app.model.io.puppet_xml import load_puppet
from app.model.skin_parameters import SkinParameters
from app.solver.pipeline import build_pipeline, run_frame


def _offsets(compliance: float, collision: bool, frames: int = 40,
             precision: type = np.float32) -> np.ndarray:
    """(frames, n) distance of every hull vertex to its inner mass point's target while the
    jaw talks (0.3 rad amplitude)."""
    puppet = load_puppet(FROG)
    pipe = build_pipeline(puppet, SkinParameters(compliance=compliance), collision=collision)
    pipe.skin.system.set_precision(precision)
    out = []
    for f in range(frames):
        verts = run_frame(pipe, JAW, _jaw(0.3 * np.sin(0.15 * f)))
        out.append(np.linalg.norm(verts - pipe.skin.system.anchor_target.T, axis=1))
    return np.array(out)


def test_lower_compliance_follows_the_rig_more_closely_monotonically():
    compliances = (1e-4, 3e-5, 1e-5, 1e-6, 1e-7, 0.0)
    means = [float(_offsets(c, collision=True).mean()) for c in compliances]
    # strictly decreasing: every step towards rigid follows the rig more closely
    assert all(b < a for a, b in zip(means, means[1:], strict=False)), means
    # the softness is visible: the softest lags well behind the rigid attachment (whose own
    # offset is the lips' collision margin): 2.8x on the remeshed frog
    assert means[0] > 2.0 * means[-1], means


@pytest.mark.parametrize("precision,tolerance", [(np.float32, 1e-8), (np.float64, 1e-12)])
def test_compliance_zero_puts_the_hull_exactly_on_the_rig(precision, tolerance):
    # float32 sub-steps (the default) to their rounding of the frame's motion
    offsets = _offsets(0.0, collision=False, frames=10, precision=precision)
    assert offsets.max() < tolerance

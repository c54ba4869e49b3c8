"""Several effectors at once (five fingertips driving five chains of one tree, or several
nodes of one chain): every sweep runs each effector's CCD path in turn, all in one kernel
call, so the effectors are solved together each frame rather than one after the other."""

from __future__ import annotations

import numpy as np

from app.solver.ccd import Effector, SolveResult, solve_ccd
from app.solver.chain import ChainArrays


def node_effectors(chain: ChainArrays, goals: dict[int, np.ndarray]) -> list[Effector]:
    """Effectors for the end nodes of elements (by element id) with their goals."""
    effs = []
    for element_id, goal in sorted(goals.items()):
        i = chain.element_index(element_id)
        effs.append(Effector(frame=int(chain.element_frame[i]), point=chain.element_end[i],
                             goal=np.asarray(goal, dtype=np.float64)))
    return effs


def solve_multi(chain: ChainArrays, q: np.ndarray, goals: dict[int, np.ndarray], tol: float,
                base: np.ndarray | None = None, perturbations: int = 4) -> SolveResult:
    """All goals on one tree together; ``tol`` bounds the summed position error."""
    return solve_ccd(chain, q, node_effectors(chain, goals), tol, base=base,
                     restarts=perturbations)

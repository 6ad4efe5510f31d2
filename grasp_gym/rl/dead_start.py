"""Early warning of a dead start: a grasp run that has not grasped by iteration 100 says so in its log.

Calibrated on issue 50's sweep (one H200, franka_grasp_snn, 1000-episode evaluations at iteration 99): the seeds
that never learned stood at 0.0 and 0.3 %, those that learned at 19.6 and 44.3 % and went on to 86 %. The check reads
the training episodes' grasp rate (`Success/grasp`, the stochastic policy's) from the diagnostics records up to the
check iteration: a best rate below MIN_GRASP_RATE there is a dead start. Tasks without a grasp metric get no verdict.
"""

from __future__ import annotations

CHECK_ITERATION = 100
MIN_GRASP_RATE = 0.02
GRASP = "Success/grasp"


def dead_start_verdict(history: list[dict]) -> dict | None:
    """The verdict once a record at or past CHECK_ITERATION exists (None before, or without a grasp metric):
    {"iteration", "dead_start", "best_grasp_rate", "message"} from the records up to that one."""
    upto = []
    for record in history:
        if GRASP not in record:
            return None
        upto.append(record)
        if record["iteration"] >= CHECK_ITERATION:
            break
    else:
        return None
    best = max(r[GRASP] for r in upto)
    it = upto[-1]["iteration"]
    dead = best < MIN_GRASP_RATE
    message = (
        f"dead start: by iteration {it} at most {100 * best:.1f} % of training episodes grasped (below "
        f"{100 * MIN_GRASP_RATE:.0f} %); runs of 8192 worlds that learn stand near 20 % or more here "
        "(docs/diagnostics.md)"
        if dead
        else f"no dead start: {100 * best:.1f} % of training episodes grasped by iteration {it}"
    )
    return {"iteration": it, "dead_start": dead, "best_grasp_rate": best, "message": message}

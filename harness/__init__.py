"""harness: pushrim forces in manual wheelchair propulsion.

The paper's analytic framework (``harness.analytic``, pure NumPy) and its check by a MuJoCo
forward simulation (``harness.sim``). The names here are the analytic API; importing them
does not import MuJoCo::

    from harness import Params, analyze
    r = analyze(Params(speed=1.2))
    r.FEF, r.Fr_inertial_N, r.tau_s_Nm
"""

from harness.analytic import Analysis, ReachError, analyze, summarize, sweep
from harness.params import ParameterError, Params

__all__ = ["Analysis", "ParameterError", "Params", "ReachError", "analyze", "summarize", "sweep"]

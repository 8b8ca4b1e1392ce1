"""Control: the paper's Sec. V math, the walking controller's law and its stability.

- `gains`: Eq. (31) (`control_input`), the error dynamics of Eq. (35)-(36)
  (`error_dynamics_matrix`, `error_dynamics_eigenvalues`), the exact stability region
  (`exactly_stable`: 0 < k_p < k_c), the paper's conditions as printed and as the proof
  needs them (`theorem_conditions_hold`, `lyapunov_conditions_hold`,
  `remark1_conditions_hold`), the Lyapunov function of Eq. (37), and `check_gains`.

The input-to-state stability study that simulates these is `drake_walk.studies.iss`; the
controller system is `drake_walk.systems.WalkingController`.
"""

from drake_walk.control.gains import (
    GainConditionWarning,
    check_gains,
    control_input,
    eq32_kp_bound,
    error_dynamics_eigenvalues,
    error_dynamics_matrix,
    exactly_stable,
    lyapunov_conditions_hold,
    lyapunov_function,
    remark1_conditions_hold,
    theorem_conditions_hold,
)

__all__ = [
    "GainConditionWarning", "check_gains", "control_input", "eq32_kp_bound",
    "error_dynamics_eigenvalues", "error_dynamics_matrix", "exactly_stable",
    "lyapunov_conditions_hold", "lyapunov_function", "remark1_conditions_hold",
    "theorem_conditions_hold",
]

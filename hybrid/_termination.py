"""Why a hybrid solution ended (the causes of the HyEQ Toolbox, and three more)."""

from __future__ import annotations

import enum

__all__ = ["TerminationCause"]


class TerminationCause(enum.Enum):
    """The reason a :class:`~hybrid.HybridArc` ends; ``str(cause)`` says what to do next."""

    T_REACHED_END_OF_TSPAN = "The solution reached the end of `t_span`."
    J_REACHED_END_OF_JSPAN = (
        "The solution reached the end of `j_span`. Increase `j_span` to see more jumps."
    )
    STATE_NOT_IN_C_UNION_D = (
        "The state left the flow set C and is not in the jump set D, so the solution "
        "cannot be continued. Check the sets, or whether the flow leaves C where you "
        "expect a jump."
    )
    STATE_IS_NAN = "The state became NaN. Check the flow and jump maps for 0/0 or inf - inf."
    STATE_IS_INFINITE = (
        "The state became infinite (finite escape time or an overflow). "
        "Shorten `t_span` or check the flow map."
    )
    SOLVER_FAILED = (
        "The ODE solver failed during a flow (its message is in `HybridArc.message`). "
        "Try another `method`, looser tolerances or a smaller `max_step`."
    )
    INSTANT_JUMP_CYCLE = (
        "Jumps at one instant returned to a state already visited at that instant, so "
        "they would repeat for ever without time advancing (a Zeno-type cycle between "
        "sets that share a boundary). `HybridArc.message` names the time, the state and "
        "the sets; add hysteresis, or make one of the two sets open, so that a jump's "
        "value is not in the jump set again."
    )
    ZENO_SUSPECTED = (
        "Too many consecutive jumps without time advancing (Zeno behaviour suspected). "
        "Raise `zeno.max_jumps` if this is intended."
    )

    @property
    def message(self) -> str:
        """The explanation, with what to try."""
        return self.value

    def __str__(self) -> str:
        return f"{self.name}: {self.value}"

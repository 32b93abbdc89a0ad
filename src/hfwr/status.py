"""Why a point is infeasible: one integer status per point and one table of messages.

The model carries a :class:`Status` code per operating point (``0`` = feasible). Text is made
only at the edge, when a sweep's Dataset or a point's summary is built: :func:`reasons` formats
each code's message from the numbers of that point (throttles, speeds, powers, residuals).

Precedence: a point keeps the first failure found along the data flow (power split, rotor
equilibrium, flap motor, energy checks, sweep-level checks); :func:`first_failure` combines
codes in that order.
"""

from __future__ import annotations

import string
from enum import IntEnum
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["MESSAGES", "STATUS_DTYPE", "Status", "first_failure", "reasons", "where_failed"]

#: the dtype of every status array (and of the ``status`` variable of sweeps)
STATUS_DTYPE = np.int8

StatusArray = NDArray[np.int8]


class Status(IntEnum):
    """Status of one operating point; ``OK`` (0) is feasible, every other value names why not."""

    OK = 0
    FLAP_THROTTLE_HIGH = 1
    FLAP_THROTTLE_LOW = 2
    ROTATION_THROTTLE_HIGH = 3
    ROTATION_THROTTLE_LOW = 4
    NO_TORQUE_BALANCE = 5
    TORQUE_BALANCE_DIVERGED = 6
    INFLOW_DIVERGED = 7
    FLAP_MOTOR_STALLS = 8
    FLAP_DRIVEN_BY_AIR = 9
    FLAP_CRANK_FRICTION = 10
    ROTOR_OVER_SUPPLY = 11
    FLAP_OVER_SUPPLY = 12
    MU_DIVERGED = 13
    LIFT_NOT_REACHED = 14
    MU_GRID_DIVERGED = 15
    # issue 14 hook: the simulated wing dynamics (hfwr.dynamics)
    CRANK_STALLED = 16
    NO_LIMIT_CYCLE = 17
    DYNAMICS_FAILED = 18


#: the message of each status, a ``str.format`` template over the point's numbers:
#: throttle_flap, throttle_rot [%], throttle_min, throttle_max [%] (Eq 19's range), omega
#: [rad/s] (the speed the point is reported at), rot_need, rot_cap, flap_need, flap_cap [W] and
#: rot_cap_name, flap_cap_name (the supply the reading compares with), mu_residual [-],
#: lift_max [g], power_max [W], periodic_residual [-] and cycles (simulated dynamics).
MESSAGES: dict[Status, str] = {
    Status.OK: "",
    Status.FLAP_THROTTLE_HIGH: "flap throttle {throttle_flap:.1f} % > {throttle_max:g} %",
    Status.FLAP_THROTTLE_LOW: "flap throttle {throttle_flap:.1f} % < {throttle_min:g} %",
    Status.ROTATION_THROTTLE_HIGH: "rotation throttle {throttle_rot:.1f} % > {throttle_max:g} %",
    Status.ROTATION_THROTTLE_LOW: "rotation throttle {throttle_rot:.1f} % < {throttle_min:g} %",
    # the scan found no crossing below omega_max; the point is reported at omega = omega_max
    Status.NO_TORQUE_BALANCE: "no torque balance below omega_max = {omega:g} rad/s",
    Status.TORQUE_BALANCE_DIVERGED: "torque balance did not converge",
    Status.INFLOW_DIVERGED: "induced velocity did not converge",
    Status.FLAP_MOTOR_STALLS: (
        "flap motor stalls: the flapping load exceeds its torque even at crawl speed"
    ),
    Status.FLAP_DRIVEN_BY_AIR: (
        "flapping load never balances the flap motor below its no-load speed (the air drives "
        "the wing)"
    ),
    Status.FLAP_CRANK_FRICTION: "flap motor cannot overcome its crank friction at this throttle",
    Status.ROTOR_OVER_SUPPLY: (
        "rotor needs {rot_need:.3g} W of shaft power, more than the rotation motor gives, "
        "{rot_cap_name} = {rot_cap:.3g} W"
    ),
    Status.FLAP_OVER_SUPPLY: (
        "flapping needs {flap_need:.3g} W, more than the flap motor gives, "
        "{flap_cap_name} = {flap_cap:.3g} W"
    ),
    Status.MU_DIVERGED: "self-consistent mu did not converge (row residual {mu_residual:.3g})",
    Status.LIFT_NOT_REACHED: (
        "lift target not reached: at most {lift_max:.1f} g at the largest feasible power "
        "{power_max:.1f} W"
    ),
    Status.MU_GRID_DIVERGED: "self-consistent mu did not converge on the power grid",
    Status.CRANK_STALLED: (
        "crank stalled: the flap motor cannot turn the crank through the stroke (reported as "
        "a standing crank)"
    ),
    Status.NO_LIMIT_CYCLE: (
        "no limit cycle: periodic residual {periodic_residual:.3g} after Newton and "
        "{cycles:d} more cycles"
    ),
    Status.DYNAMICS_FAILED: (
        "wing dynamics integration failed (non-finite state or contact chatter)"
    ),
}


def _fields(template: str) -> list[str]:
    return [name for _, name, _, _ in string.Formatter().parse(template) if name]


def reasons(status: ArrayLike, **values: Any) -> NDArray[np.str_]:
    """The message of each point's status, formatted from its numbers (``""`` where OK).

    ``values`` give the template fields of :data:`MESSAGES` as arrays of the status's shape or
    as scalars; only the fields of the codes present are needed.
    """
    st = np.asarray(status)
    out = np.full(st.shape, "", dtype=object)
    for code in np.unique(st):
        if code == Status.OK:
            continue
        at = st == code
        template = MESSAGES[Status(int(code))]
        cols = {k: np.broadcast_to(np.asarray(values[k]), st.shape)[at] for k in _fields(template)}
        n = int(np.count_nonzero(at))
        out[at] = [template.format(**{k: v[i] for k, v in cols.items()}) for i in range(n)]
    return out.astype(str)


def where_failed(failed: ArrayLike, code: Status) -> StatusArray:
    """``code`` where ``failed``, OK elsewhere."""
    return np.where(np.asarray(failed, bool), code, Status.OK).astype(STATUS_DTYPE)


def first_failure(*statuses: ArrayLike) -> StatusArray:
    """Per point the first status that is not OK, in the order given (OK if none)."""
    out = np.asarray(statuses[0]).astype(STATUS_DTYPE)
    for s in statuses[1:]:
        out = np.where(out == Status.OK, np.asarray(s), out).astype(STATUS_DTYPE)
    return out

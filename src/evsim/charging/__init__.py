"""Charging sessions: AC through the on-board charger or DC from a station, the battery
answering through the same Thevenin cell and pack heat balance as in driving.

=================  ==================================================================
module             what it holds
=================  ==================================================================
``session``        :class:`ChargeOptions`, :func:`charge`, :func:`charge_to`: the
                   vehicle and options as the loop's inputs, and the run
``loop``           the compiled time loop and its step functions
``layouts``        the records the loop reads and writes
``result``         :class:`ChargeResult` (the result protocol)
``recharge``       the recharge after a run: the car's measured ratio, else a Level 2
                   session from the run's end SoC back to its start
=================  ==================================================================

See ``docs/charging.md`` for the physics and the sources.
"""

from __future__ import annotations

from .result import ChargeResult
from .session import ChargeOptions, charge, charge_to

__all__ = ["ChargeOptions", "ChargeResult", "charge", "charge_to"]

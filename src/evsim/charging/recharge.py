"""The wall energy that puts back what a run drew: the recharge of SAE J1634 and of
``evsim range``.

Two sources, in this order:

1. **measured**: the car's own recharge ratios against ambient
   (``charger.efficiency_by_ambient_c``: DC energy a drive drew over the AC energy of
   the recharge that followed it), where the vehicle file gives them. A measurement of
   the car beats a model of it.
2. **session**: a Level 2 charging session (:func:`evsim.charging.charge`) from the
   run's end SoC back to its start SoC, at the run's ambient, through the on-board
   charger at its own limit (:data:`LEVEL2_AC_KW` where it has none). Its wall energy
   holds the charger's loss against power and temperature, the cells' Joule heat and
   charge inefficiency, the pack heater and the car's own draw while plugged in.

A run that ends at or above its start SoC needs no recharge: its wall energy is 0.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Literal

if TYPE_CHECKING:
    from ..vehicle.schema import Vehicle
    from .result import ChargeResult

#: The AC supply of a recharge when the charger states no limit of its own [kW]: a
#: 32 A single-phase outlet at 230 V, within SAE J1772 Level 2 (up to 19.2 kW).
LEVEL2_AC_KW = 7.4
#: Time step of a recharge session [s]: its energy is within 0.05 % of 1 s steps (the
#: session's own test), at a fifth of the work.
RECHARGE_DT_S = 5.0


@dataclass(frozen=True)
class Recharge:
    """The recharge after a run.

    Attributes
    ----------
    source : "measured" or "session"
        Where the wall energy comes from (module docstring).
    wall_energy_wh : float
        AC energy from the wall [W h].
    ratio : float or None
        DC energy the run drew over ``wall_energy_wh`` [-]; the measured ratio itself
        for ``measured``; None where the run drew nothing.
    session : ChargeResult or None
        The session (``source == "session"``, or the session beside a measured ratio
        from :func:`recharge_session`); None where there was nothing to put back.
    """

    source: Literal["measured", "session"]
    wall_energy_wh: float
    ratio: float | None
    session: ChargeResult | None = None

    @property
    def summary(self) -> dict[str, Any]:
        """``source``, ``wall_energy_wh``, ``ratio`` and, with a session, its duration,
        DC energy into the battery and losses by part."""
        out: dict[str, Any] = {
            "source": self.source,
            "wall_energy_wh": self.wall_energy_wh,
            "ratio": self.ratio,
        }
        if self.session is not None:
            f = self.session.figures
            out.update(
                supply_kw=f["supply_kw"],
                duration_s=f["duration_s"],
                battery_energy_in_wh=f["battery_energy_in_wh"],
                losses_wh=dict(f["losses_wh"]),
            )
        return out


def recharge_session(
    vehicle: Vehicle,
    soc_from: float,
    soc_to: float,
    ambient_c: float,
    pack_temp_c: float | None = None,
) -> ChargeResult | None:
    """The Level 2 session from ``soc_from`` up to ``soc_to`` (None: nothing to put
    back, or a car without an on-board charger curve).

    Parameters
    ----------
    vehicle : Vehicle
        The car.
    soc_from, soc_to : float
        The run's end and start SoC [-].
    ambient_c : float
        Ambient temperature of the recharge [degC].
    pack_temp_c : float, optional
        Pack temperature at the plug-in [degC]; None: the ambient.
    """
    from .session import TEMP_MAX_C, TEMP_MIN_C, ChargeOptions, charge

    ch = vehicle.charger
    if ch is None or not ch.efficiency_by_grid_power_w or soc_to <= soc_from:
        return None
    if pack_temp_c is not None:
        # a run's own end temperature, not a user's option: held within the session's
        # bounds rather than refused (a pack the drive took past 70 degC)
        pack_temp_c = min(max(pack_temp_c, TEMP_MIN_C), TEMP_MAX_C)
    opts = ChargeOptions(
        soc_from=soc_from,
        soc_to=soc_to,
        ac_kw=None if ch.max_power_w is not None else LEVEL2_AC_KW,
        ambient_c=ambient_c,
        pack_temp_c=pack_temp_c,
        dt_s=RECHARGE_DT_S,
        record=False,
    )
    return charge(vehicle, opts)


def recharge_after(
    vehicle: Vehicle,
    battery_energy_wh: float,
    soc_end: float,
    soc_start: float,
    ambient_c: float,
    pack_temp_c: float | None = None,
) -> Recharge | None:
    """The recharge after a run that drew ``battery_energy_wh`` (DC, net) from
    ``soc_start`` down to ``soc_end``: measured where the car has measured ratios,
    else a session (module docstring); None for a car without a charger.

    Parameters
    ----------
    vehicle : Vehicle
        The car.
    battery_energy_wh : float
        Net DC energy out of the battery terminals over the run [W h].
    soc_end, soc_start : float
        SoC at the end and at the start of the run [-].
    ambient_c : float
        Ambient temperature of the recharge [degC].
    pack_temp_c : float, optional
        Pack temperature at the plug-in [degC]; None: the ambient.
    """
    from ..physics.charger import wall_energy_wh

    ch = vehicle.charger
    if ch is None:
        return None
    if ch.measured:
        eta = ch.efficiency(ambient_c)
        assert eta is not None
        return Recharge("measured", wall_energy_wh(battery_energy_wh, eta), eta)
    session = recharge_session(vehicle, soc_end, soc_start, ambient_c, pack_temp_c)
    return from_session(battery_energy_wh, session)


def from_session(battery_energy_wh: float, session: ChargeResult | None) -> Recharge:
    """The recharge of a run that drew ``battery_energy_wh`` (DC, net) by ``session``
    (:func:`recharge_session`; None: nothing to put back): its wall energy, and the DC
    drawn over it as the ratio (None where the run drew nothing)."""
    if session is None or battery_energy_wh <= 0.0:
        return Recharge("session", 0.0, None, session)
    wall = float(session.figures["wall_energy_wh"])
    return Recharge("session", wall, battery_energy_wh / wall if wall > 0.0 else None, session)


__all__ = [
    "LEVEL2_AC_KW",
    "RECHARGE_DT_S",
    "Recharge",
    "from_session",
    "recharge_after",
    "recharge_session",
]

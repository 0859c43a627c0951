"""Charging runs in a sweep: the spec's ``charge:`` section (:mod:`evsim.charging`).

A spec with a ``charge`` section sweeps charging sessions instead of drives: it names
``vehicles`` (no ``cycles``) and, under ``charge``, the session's keys, each a list of
values (an axis) or one value (held)::

    vehicles: [bmw-i3-2014-bev, nissan-leaf-2016-30kwh]
    charge:
      soc_start: [0.1, 0.2, 0.3]
      soc_end: 0.8
      dc_kw: [50, 150]
      ambient_c: [-10, 0, 25]
    grid:
      set:                            # vehicle parameters, as in any sweep
        charging.heater_w: [0, 1000]

Keys: :data:`CHARGE_KEYS` (``soc_start`` may be ``empty``, ``soc_end`` ``full``). A run's
row holds its axis values and the session's summary (``evsim charge --json``; the losses
as ``losses_wh.charger``...). Run options (``grid`` keys other than ``set``), ``range``
and Monte Carlo ``samples`` do not apply to charging runs.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from ...errors import EvsimInputError

if TYPE_CHECKING:
    from ...charging import ChargeOptions
    from ...vehicle.schema import Vehicle

#: The keys of a ``charge:`` section, and the :class:`evsim.charging.ChargeOptions` field
#: each sets.
CHARGE_KEYS = {
    "soc_start": "soc_from",
    "soc_end": "soc_to",
    "ambient_c": "ambient_c",
    "pack_temp_c": "pack_temp_c",
    "ac_kw": "ac_kw",
    "dc_kw": "dc_kw",
    "duration_s": "duration_s",
    "energy_wh": "energy_wh",
    "precondition": "precondition",
    "cabin_setpoint_c": "cabin_setpoint_c",
    "solar_w_per_m2": "solar_w_per_m2",
    "dt_s": "dt_s",
}

#: The charging key of each option a session's error names.
_OPTION_KEYS = {
    "--from": "soc_start",
    "--to": "soc_end",
    "--ambient-c": "ambient_c",
    "--pack-temp-c": "pack_temp_c",
    "--ac-kw": "ac_kw",
    "--dc-kw": "dc_kw",
    "--duration-s": "duration_s",
    "--energy-wh": "energy_wh",
    "--precondition": "precondition",
    "--cabin-setpoint-c": "cabin_setpoint_c",
    "--solar-w-per-m2": "solar_w_per_m2",
    "--dt": "dt_s",
}

Axes = tuple[tuple[str, tuple[Any, ...]], ...]


def charge_axes(raw: Any, source: str) -> Axes:
    """The axes of a spec's ``charge`` section (one value: an axis of one)."""
    if not isinstance(raw, dict) or not raw:
        raise EvsimInputError(
            "must be a mapping of charging key: value or [values]", source=source, field="charge"
        )
    out = []
    for key, value in raw.items():
        if key not in CHARGE_KEYS:
            raise EvsimInputError(
                f"not a charging key (known: {', '.join(CHARGE_KEYS)})",
                source=source,
                field=f"charge.{key}",
            )
        values = value if isinstance(value, list) else [value]
        if not values or any(isinstance(x, dict | list) for x in values):
            raise EvsimInputError(
                "must be a value or a non-empty list of values",
                source=source,
                field=f"charge.{key}",
            )
        if len(set(map(repr, values))) != len(values):
            raise EvsimInputError("a value is given twice", source=source, field=f"charge.{key}")
        out.append((str(key), tuple(values)))
    return tuple(out)


def charge_options(values: dict[str, Any]) -> ChargeOptions:
    """The session a run's charging values ask for (totals only)."""
    from ...charging import ChargeOptions

    fields: dict[str, Any] = {CHARGE_KEYS[k]: v for k, v in values.items() if k in CHARGE_KEYS}
    for name, v in fields.items():
        if name == "precondition":
            if not isinstance(v, bool):
                raise EvsimInputError("must be true or false", field="precondition", value=v)
        elif not (v in ("empty", "full") and name in ("soc_from", "soc_to")) and (
            isinstance(v, bool) or not isinstance(v, int | float)
        ):
            raise EvsimInputError("must be a number", field=name, value=v)
    return ChargeOptions(record=False, **fields)


def check_charge_values(
    axes: Axes, vehicles: list[Vehicle], names: tuple[str, ...], src: str
) -> None:
    """Every value of every axis tried on every vehicle, the other axes at their first
    values: a bad one ends in one line naming the spec and the key."""
    from ...charging.session import prepare

    first = {k: v[0] for k, v in axes}
    for key, values in axes:
        for value in values:
            for name, v in zip(names, vehicles, strict=True):
                try:
                    prepare(v, charge_options({**first, key: value}))
                except EvsimInputError as exc:
                    own = _OPTION_KEYS.get(str(exc.field), key)  # the key the message names
                    raise EvsimInputError(
                        f"{_message(exc)} (vehicle {name})",
                        source=src,
                        field=f"charge.{own}",
                        value=exc.value if own != key else value,
                    ) from None


def _message(exc: EvsimInputError) -> str:
    full = str(exc)
    prefix = str(EvsimInputError("", source=exc.source, field=exc.field, value=exc.value))
    return full[len(prefix) :] if prefix and full.startswith(prefix) else full


def run_charge(vehicle: Vehicle, values: dict[str, Any]) -> tuple[dict[str, Any], int]:
    """A charging run's summary and its steps."""
    from ...charging import charge

    r = charge(vehicle, charge_options(values))
    return r.summary, round(r["duration_s"] / r["dt_s"])

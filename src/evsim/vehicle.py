"""Vehicle parameter sets: schema, loading, validation, overrides, compilation.

A vehicle is a YAML file (see ``data/vehicles/``). It is validated into typed
:class:`Vehicle` objects with physical bounds on every value, and compiled by
:meth:`Vehicle.compile` into the flat arrays that the simulation kernel reads.
Component tables (efficiency maps, cell parameters) are CSV files named in the
vehicle file, relative to it.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Annotated, Any, Literal

import numpy as np
import pandas as pd
import yaml
from pydantic import BaseModel, ConfigDict, Field, PrivateAttr, ValidationError, model_validator

from .errors import EvsimInputError
from .tables import check_grid

Fraction = Annotated[float, Field(gt=0.0, le=1.0)]
Positive = Annotated[float, Field(gt=0.0, allow_inf_nan=False)]
NonNegative = Annotated[float, Field(ge=0.0, allow_inf_nan=False)]


class _Section(BaseModel):
    model_config = ConfigDict(extra="forbid")


class Body(_Section):
    """Vehicle body (paper Table 1)."""

    mass_kg: Annotated[float, Field(gt=0.0, le=50_000.0)]
    test_mass_kg: dict[str, Annotated[float, Field(gt=0.0, le=50_000.0)]] = {}
    drag_coefficient: Annotated[float, Field(gt=0.0, le=2.0)]
    frontal_area_m2: Annotated[float, Field(gt=0.0, le=20.0)]
    rotating_inertia_factor: Annotated[float, Field(ge=1.0, le=2.0)]
    wheel_radius_m: Annotated[float, Field(gt=0.05, le=2.0)]
    adhesion_coefficient: Annotated[float, Field(gt=0.0, le=1.5)] = 0.8


class Coastdown(_Section):
    """Coast-down road load ``F = A + B*v + C*v^2`` in US EPA units."""

    a_lbf: NonNegative
    b_lbf_per_mph: Annotated[float, Field(ge=-5.0, le=10.0)]
    c_lbf_per_mph2: NonNegative
    #: The car coasted with its drive connected, so the road load holds the drive's
    #: no-load loss; the simulator then adds only the loss above it.
    includes_drive_no_load_loss: bool = True
    #: Air density the C term was corrected to (SAE J1263 standard conditions).
    reference_air_density_kgpm3: Annotated[float, Field(gt=0.3, le=2.0)] = 1.167


class RoadLoad(_Section):
    """Road-load model: the paper's (eq 24, 25, 28) or coast-down coefficients."""

    model: Literal["paper", "coastdown"] = "paper"
    rolling_base_coefficient: Annotated[float, Field(ge=0.0, le=0.1)] = 0.01
    rolling_speed_scale_mps: Annotated[float, Field(gt=0.0)] = 100.0
    coastdown: Coastdown | None = None
    #: Tyre temperature coefficient K_t of ISO 28580 [1/K]; applied on the road when
    #: an ambient temperature is known (0 = no temperature effect).
    rolling_temperature_coefficient_per_k: Annotated[float, Field(ge=0.0, le=0.02)] = 0.0
    #: Temperature the rolling resistance figures hold at [degC].
    reference_temperature_c: Annotated[float, Field(ge=-40.0, le=60.0)] = 20.0

    @model_validator(mode="after")
    def _coastdown_given(self) -> RoadLoad:
        if self.model == "coastdown" and self.coastdown is None:
            raise ValueError("road_load.model is 'coastdown' but road_load.coastdown is missing")
        return self


class Environment(_Section):
    """Ambient conditions."""

    air_density_kgpm3: Annotated[float, Field(gt=0.3, le=2.0)] = 1.2
    gravity_mps2: Annotated[float, Field(gt=9.7, lt=9.9)] = 9.81
    wind_speed_mps: Annotated[float, Field(ge=-60.0, le=60.0)] = 0.0
    #: Ambient temperature when a run gives none (HVAC, battery, charger) [degC].
    ambient_c: Annotated[float, Field(ge=-60.0, le=70.0)] = 20.0
    #: Altitude for the air density when an ambient temperature is given [m].
    altitude_m: Annotated[float, Field(ge=-500.0, le=6000.0)] = 0.0


class Transmission(_Section):
    """Single-speed transmission (eq 19-21)."""

    gear_ratio: Annotated[float, Field(gt=0.0, le=50.0)]
    efficiency: Fraction


class Motor(_Section):
    """Electric machine and inverter (eq 11, Figure 2)."""

    max_torque_nm: Positive
    max_power_w: Positive
    max_speed_rpm: Positive
    efficiency_map: str
    inverter_efficiency_map: str
    #: Drive loss at zero torque against speed (``speed_rpm, loss_w``); needed when a
    #: coast-down road load already holds it.
    no_load_loss_table: str | None = None
    #: Multiplier of the drive's map loss (1 = the maps as they are); for calibration.
    loss_scale: Annotated[float, Field(ge=0.0, le=5.0)] = 1.0


class Regen(_Section):
    """Regenerative braking limits (section 2.2.2, Figure 6)."""

    max_power_at_wheels_w: NonNegative
    speed_off_kmh: NonNegative = 10.0
    speed_full_kmh: NonNegative = 20.0
    max_deceleration_g: Annotated[float, Field(gt=0.0, le=2.0)] = 0.7
    max_soc: Annotated[float, Field(ge=0.0, le=1.0)] = 0.95

    @model_validator(mode="after")
    def _speeds_ordered(self) -> Regen:
        if self.speed_full_kmh <= self.speed_off_kmh:
            raise ValueError("regen.speed_full_kmh must exceed regen.speed_off_kmh")
        return self


class Driver(_Section):
    """PI driver gains (eq 6)."""

    p_gain: NonNegative = 60.0
    i_gain: NonNegative = 2.0


class Battery(_Section):
    """Thevenin battery pack (eq 13-18)."""

    cells_series: Annotated[int, Field(ge=1, le=10_000)]
    cells_parallel: Annotated[int, Field(ge=1, le=10_000)]
    cell_capacity_ah: Positive
    cell_table: str
    cell_voltage_min_v: Positive
    cell_voltage_max_v: Positive
    coulombic_efficiency: Fraction = 0.95
    soc_start: Annotated[float, Field(ge=0.0, le=1.0)] = 0.9
    #: Lowest SoC the battery is used down to: a run to depletion ends there [-].
    soc_min: Annotated[float, Field(ge=0.0, lt=1.0)] = 0.0
    #: SoC a full charge reaches (the start of the range tests) [-].
    soc_full: Annotated[float, Field(gt=0.0, le=1.0)] = 1.0
    #: Cell resistance against temperature (``soc, temperature_c, r_dch_ohm, ...``);
    #: None keeps the cell table's resistance at every temperature.
    resistance_temperature_table: str | None = None
    #: Temperature at which the cell table holds [degC].
    reference_temperature_c: Annotated[float, Field(ge=-40.0, le=80.0)] = 25.0

    @model_validator(mode="after")
    def _window(self) -> Battery:
        if self.cell_voltage_max_v <= self.cell_voltage_min_v:
            raise ValueError("battery.cell_voltage_max_v must exceed battery.cell_voltage_min_v")
        if self.soc_full <= self.soc_min:
            raise ValueError(f"battery.soc_full ({self.soc_full}) must exceed battery.soc_min "
                             f"({self.soc_min})")
        return self


class Auxiliaries(_Section):
    """Auxiliary devices (eq 12, Table 3) and the device sets of the test procedures."""

    dcdc_efficiency: Fraction = 0.9
    lv_battery_efficiency: Fraction = 0.8
    #: Always-on load drawn from the HV battery (control units, pumps, through
    #: the DC/DC converter) [W]; the paper's case 1 has none.
    base_load_w: Annotated[float, Field(ge=0.0, le=20_000.0)] = 0.0
    devices_w: dict[str, NonNegative] = {}
    case2: dict[str, list[str]] = {}

    @model_validator(mode="after")
    def _known_devices(self) -> Auxiliaries:
        for test, names in self.case2.items():
            for name in names:
                if name not in self.devices_w:
                    raise ValueError(f"auxiliaries.case2.{test} names unknown device '{name}'")
        return self


class Hvac(_Section):
    """Cabin climate control model (:mod:`evsim.physics.hvac`, eq H1-H3)."""

    #: Cabin set point [degC]; None = climate control off unless a run sets one.
    setpoint_c: Annotated[float, Field(ge=5.0, le=35.0)] | None = None
    ua_w_per_k: Annotated[float, Field(gt=0.0, le=1000.0)]
    heat_capacity_j_per_k: Annotated[float, Field(gt=0.0, le=1e7)]
    control_time_constant_s: Annotated[float, Field(gt=0.0, le=1e5)] = 300.0
    solar_w: Annotated[float, Field(ge=0.0, le=5000.0)] = 0.0
    occupant_w: Annotated[float, Field(ge=0.0, le=2000.0)] = 0.0
    heater_max_w: Annotated[float, Field(ge=0.0, le=20_000.0)]
    heater_cop: Annotated[float, Field(gt=0.0, le=6.0)] = 1.0
    cooler_max_w: Annotated[float, Field(ge=0.0, le=20_000.0)]
    cooler_cop: Annotated[float, Field(gt=0.0, le=6.0)]
    blower_w: Annotated[float, Field(ge=0.0, le=2000.0)] = 0.0
    loop_heat_capacity_j_per_k: Annotated[float, Field(gt=0.0, le=1e6)] = 23_000.0
    core_ua_w_per_k: Annotated[float, Field(gt=0.0, le=5000.0)] = 100.0
    loop_max_c: Annotated[float, Field(ge=20.0, le=120.0)] = 85.0
    loop_time_constant_s: Annotated[float, Field(gt=0.0, le=1e4)] = 60.0
    #: Cabin temperature at the start [degC]; None = the ambient (a soaked car).
    cabin_start_c: Annotated[float, Field(ge=-60.0, le=80.0)] | None = None


class Charger(_Section):
    """On-board charger: DC battery energy over AC wall energy against ambient."""

    #: ``[[ambient_c, efficiency], ...]``, ambient strictly increasing.
    efficiency_by_ambient_c: list[tuple[Annotated[float, Field(ge=-60.0, le=70.0)], Fraction]]

    @model_validator(mode="after")
    def _sorted(self) -> Charger:
        temps = [t for t, _ in self.efficiency_by_ambient_c]
        if not temps:
            raise ValueError("charger.efficiency_by_ambient_c needs at least one point")
        if any(b <= a for a, b in itertools.pairwise(temps)):
            raise ValueError("charger.efficiency_by_ambient_c: ambient must strictly increase")
        return self

    def efficiency(self, ambient_c: float) -> float:
        """Battery-to-wall efficiency at an ambient temperature [-]."""
        from .physics.charger import charger_efficiency

        t = np.array([a for a, _ in self.efficiency_by_ambient_c])
        e = np.array([b for _, b in self.efficiency_by_ambient_c])
        return float(charger_efficiency(ambient_c, t, e))


class Vehicle(_Section):
    """A complete, validated vehicle parameter set."""

    name: str
    description: str = ""
    reference: str = ""
    body: Body
    road_load: RoadLoad = RoadLoad()
    environment: Environment = Environment()
    transmission: Transmission
    motor: Motor
    regen: Regen
    driver: Driver = Driver()
    battery: Battery
    auxiliaries: Auxiliaries = Auxiliaries()
    hvac: Hvac | None = None
    charger: Charger | None = None
    sources: dict[str, str] = {}
    #: What ``evsim calibrate`` fitted, on which files, and how well (empty if not calibrated).
    calibration: dict[str, Any] = {}

    _base_dir: Path = PrivateAttr(default=Path("."))
    _origin: str = PrivateAttr(default="")

    @property
    def origin(self) -> str:
        """The file or preset name this vehicle was loaded from."""
        return self._origin

    def resolve(self, relpath: str) -> Path:
        """Resolve a component path given in the vehicle file, relative to that file."""
        p = Path(relpath)
        return p if p.is_absolute() else (self._base_dir / p).resolve()

    def aux_devices_power_w(self, names: list[str]) -> float:
        """Sum of the Table 3 powers of the named devices, P_Ac of eq 12 [W]."""
        total = 0.0
        for n in names:
            if n not in self.auxiliaries.devices_w:
                known = ", ".join(sorted(self.auxiliaries.devices_w))
                raise EvsimInputError(f"unknown auxiliary device (known: {known})",
                                      source=self._origin, field="aux", value=n)
            total += self.auxiliaries.devices_w[n]
        return total

    def case2_devices(self, cycle_name: str) -> list[str]:
        """The auxiliary devices the paper's case 2 switches on for a test (section 3.1)."""
        sets = self.auxiliaries.case2
        key = cycle_name if cycle_name in sets else "default"
        if key not in sets:
            raise EvsimInputError("no case2 device set for this cycle and no 'default' set",
                                  source=self._origin, field="auxiliaries.case2",
                                  value=cycle_name)
        return list(sets[key])

    def with_overrides(self, overrides: dict[str, Any]) -> Vehicle:
        """A copy with dotted-path parameters replaced, validated again.

        Parameters
        ----------
        overrides : dict
            ``{"body.mass_kg": 1500, "road_load.model": "coastdown", ...}``.
            Paths must exist, except new keys under mapping sections
            (``body.test_mass_kg``, ``auxiliaries.devices_w``, ...).
        """
        data = self.model_dump()
        for path, value in overrides.items():
            _set_dotted(data, path, value, source=self._origin)
        return _validate(data, source=self._origin, base_dir=self._base_dir)

    def compile(self) -> CompiledVehicle:
        """Flat arrays for the kernel (lookup tables loaded and checked)."""
        return _compile(self)


def _set_dotted(data: dict, path: str, value: Any, *, source: str) -> None:
    keys = path.split(".")
    node: Any = data
    for i, k in enumerate(keys[:-1]):
        if not isinstance(node, dict) or k not in node:
            raise EvsimInputError("no such vehicle parameter", source=source, field=path,
                                  value=".".join(keys[: i + 1]))
        if node[k] is None:
            node[k] = {}
        node = node[k]
    last = keys[-1]
    if not isinstance(node, dict):
        raise EvsimInputError("no such vehicle parameter", source=source, field=path)
    mapping_sections = {"test_mass_kg", "devices_w", "case2", "sources", "coastdown"}
    if last not in node and (len(keys) < 2 or keys[-2] not in mapping_sections):
        raise EvsimInputError("no such vehicle parameter", source=source, field=path,
                              value=value)
    node[last] = value


def _validate(data: Any, *, source: str, base_dir: Path) -> Vehicle:
    if not isinstance(data, dict):
        raise EvsimInputError("a vehicle file must hold a mapping of sections", source=source)
    try:
        v = Vehicle.model_validate(data)
    except ValidationError as exc:
        err = exc.errors()[0]
        field = ".".join(str(x) for x in err["loc"]) or "(top level)"
        msg = err["msg"]
        if err["type"] == "extra_forbidden":
            msg = "unknown parameter"
        value = err.get("input") if err["type"] != "missing" else None
        if isinstance(value, dict):
            value = None
        raise EvsimInputError(msg, source=source, field=field, value=value) from None
    v._base_dir = base_dir
    v._origin = source
    return v


def _vehicles_dir() -> Path:
    return Path(str(resources.files("evsim") / "data" / "vehicles"))


def list_presets() -> list[str]:
    """Names of the vehicle presets that ship with evsim."""
    return sorted(p.stem for p in _vehicles_dir().glob("*.yaml"))


def load_vehicle(name_or_path: str | Path, overrides: dict[str, Any] | None = None) -> Vehicle:
    """Load a vehicle preset by name, or a vehicle YAML file by path.

    Parameters
    ----------
    name_or_path : str or path
        A preset name (``bmw-i3-2014-rex``, ``bmw-i3-2014-bev``; see
        :func:`list_presets`) or the path of a vehicle file.
    overrides : dict, optional
        Dotted-path overrides, as ``evsim run --set``.

    Returns
    -------
    Vehicle
        The validated parameter set.

    Raises
    ------
    EvsimInputError
        Unknown name, unreadable file, or a missing or out-of-range parameter.
    """
    if isinstance(name_or_path, Vehicle):
        v = name_or_path
        return v.with_overrides(overrides) if overrides else v
    s = str(name_or_path)
    preset = _vehicles_dir() / f"{s}.yaml"
    path = Path(s)
    if preset.is_file():
        path, source = preset, s
    elif path.is_file():
        source = str(path)
    else:
        raise EvsimInputError(
            f"unknown vehicle: not a preset ({', '.join(list_presets())}) nor a file",
            source=s, field="vehicle")
    data = _read_vehicle_file(path, source)
    if isinstance(data, dict) and "extends" in data:
        base_ref = str(data.pop("extends"))
        sibling = path.parent / base_ref
        base = load_vehicle(sibling if sibling.is_file() else base_ref)
        data = _deep_merge(_relative_dump(base), data)
    v = _validate(data, source=source, base_dir=path.resolve().parent)
    return v.with_overrides(overrides) if overrides else v


def _read_vehicle_file(path: Path, source: str) -> Any:
    try:
        return yaml.safe_load(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, yaml.YAMLError) as exc:
        reason = str(exc).splitlines()[0]
        raise EvsimInputError(f"cannot read vehicle file: {reason}", source=source) from None


def _relative_dump(base: Vehicle) -> dict:
    """A vehicle as a dict, its component paths made absolute (valid from any file)."""
    d = base.model_dump()
    d["motor"]["efficiency_map"] = str(base.resolve(base.motor.efficiency_map))
    d["motor"]["inverter_efficiency_map"] = str(base.resolve(base.motor.inverter_efficiency_map))
    d["battery"]["cell_table"] = str(base.resolve(base.battery.cell_table))
    for sec, key in (("motor", "no_load_loss_table"), ("battery", "resistance_temperature_table")):
        if d[sec].get(key):
            d[sec][key] = str(base.resolve(d[sec][key]))
    return d


def _deep_merge(base: dict, top: dict) -> dict:
    """``top`` laid over ``base``; nested mappings merge, other values replace."""
    out = dict(base)
    for k, v in top.items():
        if isinstance(v, dict) and isinstance(out.get(k), dict) and k not in ("case2",
                                                                              "calibration"):
            out[k] = _deep_merge(out[k], v)
        else:
            out[k] = v
    return out


# --------------------------------------------------------------------------- compilation


@dataclass(frozen=True)
class EfficiencyMap:
    """A 2-D efficiency map: rows on torque [N m], columns on speed [rad/s]."""

    torque_nm: np.ndarray
    speed_radps: np.ndarray
    efficiency: np.ndarray


@dataclass(frozen=True)
class CompiledVehicle:
    """Everything the kernel reads, as float64 arrays (see :mod:`evsim.simulate`)."""

    params: np.ndarray
    motor_map: EfficiencyMap
    inverter_map: EfficiencyMap
    cell_soc: np.ndarray
    cell_table: np.ndarray  # columns: ocv_v, r0_ohm, r1_ohm, c1_f
    no_load_speed_radps: np.ndarray  # drive no-load loss table: speed grid [rad/s]
    no_load_loss_w: np.ndarray  # and loss [W] (zeros when the vehicle has none)
    resistance_temperature_c: np.ndarray  # R(T) factor table: temperatures [degC]
    resistance_factor: np.ndarray  # and R(T)/R(T_ref) [-] (ones when none)

    def resistance_factor_at(self, temperature_c: np.ndarray | float) -> np.ndarray:
        """Cell resistance multiplier at a temperature (piecewise Arrhenius)."""
        from .physics.battery import resistance_temperature_factor

        if self.resistance_temperature_c.size < 2:
            return np.ones_like(np.asarray(temperature_c, dtype=np.float64))
        return resistance_temperature_factor(temperature_c, self.resistance_temperature_c,
                                             self.resistance_factor)


def read_efficiency_map(path: Path) -> EfficiencyMap:
    """Read a 2-D efficiency map CSV (``torque_nm\\speed_rpm`` header, efficiencies in (0, 1])."""
    src = str(path)
    try:
        df = pd.read_csv(path, index_col=0)
    except (OSError, ValueError, pd.errors.ParserError) as exc:
        raise EvsimInputError(f"cannot read efficiency map: {exc}", source=src) from None
    try:
        speeds = np.array([float(c) for c in df.columns])
        torques = df.index.to_numpy(dtype=np.float64)
        eff = df.to_numpy(dtype=np.float64)
    except ValueError as exc:
        raise EvsimInputError(f"non-numeric entry: {exc}", source=src) from None
    check_grid(torques, source=src, field="torque_nm")
    check_grid(speeds, source=src, field="speed_rpm")
    bad = ~np.isfinite(eff) | (eff <= 0.0) | (eff > 1.0)
    if bad.any():
        i, j = np.argwhere(bad)[0]
        raise EvsimInputError("efficiency must be in (0, 1]", source=src,
                              field=f"torque {torques[i]:g} Nm, speed {speeds[j]:g} rpm",
                              value=float(eff[i, j]))
    return EfficiencyMap(torques, speeds * math.pi / 30.0, np.ascontiguousarray(eff))


def read_cell_table(path: Path) -> tuple[np.ndarray, np.ndarray]:
    """Read a cell table CSV with columns ``soc, ocv_v, r0_ohm, r1_ohm, c1_f``."""
    src = str(path)
    cols = ["ocv_v", "r0_ohm", "r1_ohm", "c1_f"]
    try:
        df = pd.read_csv(path)
    except (OSError, ValueError, pd.errors.ParserError) as exc:
        raise EvsimInputError(f"cannot read cell table: {exc}", source=src) from None
    for c in ["soc", *cols]:
        if c not in df.columns:
            raise EvsimInputError("missing column", source=src, field=c)
        vals = pd.to_numeric(df[c], errors="coerce").to_numpy(dtype=np.float64)
        bad = ~np.isfinite(vals) | ((vals <= 0.0) if c != "soc" else (vals < 0.0))
        if bad.any():
            raise EvsimInputError("must be a finite positive number", source=src, field=c,
                                  value=df[c].iloc[int(np.argmax(bad))])
    soc = check_grid(df["soc"].to_numpy(dtype=np.float64), source=src, field="soc")
    return soc, np.ascontiguousarray(df[cols].to_numpy(dtype=np.float64))


# Indices into CompiledVehicle.params (module-level ints: numba folds them as constants;
# its on-disk cache is keyed on kernel.py only, so after renumbering these delete the
# cached *.nbi/*.nbc files or touch kernel.py).
P_MASS = 0
P_DELTA = 1
P_CD = 2
P_AREA = 3
P_G = 4
P_WIND = 5
P_CRR0 = 6
P_CRR_VS = 7
P_COAST = 8  # 1.0 = coast-down road load, 0.0 = the paper's
P_CD_A = 9
P_CD_B = 10
P_CD_C = 11
P_RWHEEL = 12
P_PHI = 13
P_GEAR = 14
P_ETA_G = 15
P_TMAX = 16
P_PMAX = 17
P_WMAX = 18
P_REGEN_PMAX_MOTOR = 19
P_REGEN_U1 = 20
P_REGEN_U2 = 21
P_REGEN_DECEL = 22
P_REGEN_SOC = 23
P_KP = 24
P_KI = 25
P_NS = 26
P_NP = 27
P_CAP = 28
P_VMIN = 29
P_VMAX = 30
P_ETA_COUL = 31
P_ETA_DCDC = 32
P_ETA_12V = 33
P_NOLOAD = 34  # 1.0 = the road load holds the drive's no-load loss
P_BASE_AUX = 35
P_CD_RHO = 36  # air density the coast-down C term holds
P_LOSS_SCALE = 37  # multiplier of the drive (machine + inverter) loss
N_PARAMS = 38


def _compile(v: Vehicle) -> CompiledVehicle:
    from .physics.dynamics import coastdown_si_from_lbf

    p = np.zeros(N_PARAMS)
    b, rl, env = v.body, v.road_load, v.environment
    p[P_MASS] = b.mass_kg
    p[P_DELTA] = b.rotating_inertia_factor
    p[P_CD] = b.drag_coefficient
    p[P_AREA] = b.frontal_area_m2
    p[P_G] = env.gravity_mps2
    p[P_WIND] = env.wind_speed_mps
    p[P_CRR0] = rl.rolling_base_coefficient
    p[P_CRR_VS] = rl.rolling_speed_scale_mps
    if rl.model == "coastdown":
        assert rl.coastdown is not None
        p[P_COAST] = 1.0
        a, bb, c = coastdown_si_from_lbf(rl.coastdown.a_lbf, rl.coastdown.b_lbf_per_mph,
                                         rl.coastdown.c_lbf_per_mph2)
        p[P_CD_A], p[P_CD_B], p[P_CD_C] = a, bb, c
        p[P_CD_RHO] = rl.coastdown.reference_air_density_kgpm3
    p[P_RWHEEL] = b.wheel_radius_m
    p[P_PHI] = b.adhesion_coefficient
    p[P_GEAR] = v.transmission.gear_ratio
    p[P_ETA_G] = v.transmission.efficiency
    p[P_TMAX] = v.motor.max_torque_nm
    p[P_PMAX] = v.motor.max_power_w
    p[P_WMAX] = v.motor.max_speed_rpm * math.pi / 30.0
    # 55 kW at the wheels is about 53 kW at the motor (section 2.2.2).
    p[P_REGEN_PMAX_MOTOR] = v.regen.max_power_at_wheels_w * v.transmission.efficiency
    p[P_REGEN_U1] = v.regen.speed_off_kmh
    p[P_REGEN_U2] = v.regen.speed_full_kmh
    p[P_REGEN_DECEL] = v.regen.max_deceleration_g * env.gravity_mps2
    p[P_REGEN_SOC] = v.regen.max_soc
    p[P_KP] = v.driver.p_gain
    p[P_KI] = v.driver.i_gain
    p[P_NS] = v.battery.cells_series
    p[P_NP] = v.battery.cells_parallel
    p[P_CAP] = v.battery.cell_capacity_ah
    p[P_VMIN] = v.battery.cell_voltage_min_v
    p[P_VMAX] = v.battery.cell_voltage_max_v
    p[P_ETA_COUL] = v.battery.coulombic_efficiency
    p[P_ETA_DCDC] = v.auxiliaries.dcdc_efficiency
    p[P_ETA_12V] = v.auxiliaries.lv_battery_efficiency
    p[P_BASE_AUX] = v.auxiliaries.base_load_w
    p[P_LOSS_SCALE] = v.motor.loss_scale
    mm = _cached(read_efficiency_map, v.resolve(v.motor.efficiency_map))
    im = _cached(read_efficiency_map, v.resolve(v.motor.inverter_efficiency_map))
    soc, table = _cached(read_cell_table, v.resolve(v.battery.cell_table))
    nl_w, nl_loss = np.array([0.0, 1.0]), np.zeros(2)
    if v.motor.no_load_loss_table:
        nl_w, nl_loss = _cached(read_no_load_loss, v.resolve(v.motor.no_load_loss_table))
    if (rl.model == "coastdown" and rl.coastdown is not None
            and rl.coastdown.includes_drive_no_load_loss):
        if not v.motor.no_load_loss_table:
            raise EvsimInputError("road_load.coastdown.includes_drive_no_load_loss needs "
                                  "motor.no_load_loss_table", source=v.origin,
                                  field="motor.no_load_loss_table")
        p[P_NOLOAD] = 1.0
    rt_c, rt_f = np.zeros(1), np.ones(1)
    if v.battery.resistance_temperature_table:
        rt_c, rt_f = _cached(read_resistance_temperature,
                             v.resolve(v.battery.resistance_temperature_table))
        rt_f = rt_f / float(np.interp(v.battery.reference_temperature_c, rt_c, rt_f))
    return CompiledVehicle(p, mm, im, soc, table, nl_w, nl_loss, rt_c, rt_f)


def read_no_load_loss(path: Path) -> tuple[np.ndarray, np.ndarray]:
    """Read a drive no-load loss table (``speed_rpm, loss_w``); speed returned in rad/s."""
    src = str(path)
    try:
        df = pd.read_csv(path)
    except (OSError, ValueError, pd.errors.ParserError) as exc:
        raise EvsimInputError(f"cannot read no-load loss table: {exc}", source=src) from None
    for c in ("speed_rpm", "loss_w"):
        if c not in df.columns:
            raise EvsimInputError("missing column", source=src, field=c)
        vals = pd.to_numeric(df[c], errors="coerce").to_numpy(dtype=np.float64)
        bad = ~np.isfinite(vals) | (vals < 0.0)
        if bad.any():
            raise EvsimInputError("must be a finite number >= 0", source=src, field=c,
                                  value=df[c].iloc[int(np.argmax(bad))])
    rpm = check_grid(df["speed_rpm"].to_numpy(dtype=np.float64), source=src, field="speed_rpm")
    return rpm * math.pi / 30.0, df["loss_w"].to_numpy(dtype=np.float64)


def read_resistance_temperature(path: Path) -> tuple[np.ndarray, np.ndarray]:
    """Read a cell resistance-vs-temperature table; return temperatures and mean resistance.

    The table has columns ``soc, temperature_c, r_dch_ohm`` (long format). The
    discharge resistance is averaged over SoC 10..90 % at each temperature, the
    range a car's BMS uses; the kernel scales its SoC-dependent R0 and R1 by the
    ratio of these means.
    """
    src = str(path)
    try:
        df = pd.read_csv(path)
    except (OSError, ValueError, pd.errors.ParserError) as exc:
        raise EvsimInputError(f"cannot read resistance table: {exc}", source=src) from None
    for c in ("soc", "temperature_c", "r_dch_ohm"):
        if c not in df.columns:
            raise EvsimInputError("missing column", source=src, field=c)
        vals = pd.to_numeric(df[c], errors="coerce").to_numpy(dtype=np.float64)
        if not np.all(np.isfinite(vals)):
            raise EvsimInputError("non-numeric value", source=src, field=c)
    if (df["r_dch_ohm"] <= 0).any():
        raise EvsimInputError("resistance must be > 0", source=src, field="r_dch_ohm")
    mid = df[(df["soc"] >= 0.1 - 1e-9) & (df["soc"] <= 0.9 + 1e-9)]
    mean = mid.groupby("temperature_c")["r_dch_ohm"].mean().sort_index()
    if mean.size < 2:
        raise EvsimInputError("need at least two temperatures", source=src,
                              field="temperature_c")
    return mean.index.to_numpy(dtype=np.float64), mean.to_numpy(dtype=np.float64)


_TABLE_CACHE: dict[tuple, Any] = {}


def _cached(reader: Callable[[Path], Any], path: Path) -> Any:
    """Read a component table once per file version (path, size, modification time)."""
    try:
        st = path.stat()
    except OSError:
        return reader(path)  # the reader reports the missing file
    key = (reader.__name__, str(path), st.st_size, st.st_mtime_ns)
    if key not in _TABLE_CACHE:
        _TABLE_CACHE[key] = reader(path)
    return _TABLE_CACHE[key]

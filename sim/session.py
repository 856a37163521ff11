"""Engine-out JSBSim session: start in a glide with the engines cut, then step.

The session builds the executive (``aircraft.fdm.new_fdm``), writes the initial
conditions (position, true heading, calibrated airspeed, a glide flight-path
angle, clean configuration), puts the aircraft in the steady wind (inertial velocity = air velocity + wind,
so it starts at that CAS and heading without sideslip), runs ``run_ic``, steps
once, cuts the engines (a cutoff written before the first ``run`` is lost, see
docs/jsbsim-notes.md) and then writes the wind again and the turbulence
(initialisation resets the atmosphere's wind to the IC's).
A wind by altitude (``SessionConfig.wind_layers``) is then rewritten at the
aircraft's altitude by ``write_wind``, which the flight calls each guidance tick
(the start's wind, ``wind``, is the layers' at ``alt_ft``).

No trim is used: a trim "succeeds" with the engines cut by using throttle thrust
and the aircraft departs afterwards. The aircraft starts at ``gamma_deg`` (about
a 9:1 to 15:1 glide) and the autopilot's speed loop settles the glide.

Contact units are read from the model: ``gear/num-units`` counts every contact
point; JSBSim binds BOGEY units as ``gear/unit[i]/...`` and STRUCTURE units as
``contact/unit[i]/...``. Main gear: the bogeys aft of the most forward one (the
nose wheel) unless the caller names them; naming both main and nose gear makes
every other unit an airframe point (for models, like A320G, that declare
airframe points as BOGEY units).
"""
from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

from aircraft.fdm import DEFAULT_DT_S, new_fdm
from core.geo import wind_ne_fps
from core.wind_layers import WindLayers


def _finite(name: str, value: float, lo: float = -math.inf, hi: float = math.inf, allowed: str = "") -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ValueError(f"{name} must be a number{' ' + allowed if allowed else ''}, got {value!r}")
    value = float(value)
    if not (math.isfinite(value) and lo <= value <= hi):
        what = allowed or f"in [{lo:g}, {hi:g}]"
        raise ValueError(f"{name} must be finite and {what}, got {value!r}")
    return value


@dataclass(frozen=True)
class Engines:
    """Which engines keep running: all cut (default) or one at a partial throttle."""

    running_index: int | None = None
    throttle_norm: float = 0.0

    def __post_init__(self) -> None:
        if self.running_index is not None and (
            isinstance(self.running_index, bool) or not isinstance(self.running_index, int) or self.running_index < 0
        ):
            raise ValueError(f"engines.running_index must be None (all cut) or an engine index >= 0, got {self.running_index!r}")
        _finite("engines.throttle_norm", self.throttle_norm, 0.0, 1.0, "in [0, 1]")

    @classmethod
    def all_cut(cls) -> "Engines":
        return cls()

    @classmethod
    def one_running(cls, index: int, throttle_norm: float) -> "Engines":
        return cls(index, throttle_norm)


@dataclass(frozen=True)
class Wind:
    """Steady wind, NED components in ft/s (+north = air moving north)."""

    north_fps: float = 0.0
    east_fps: float = 0.0
    down_fps: float = 0.0

    def __post_init__(self) -> None:
        for name in ("north_fps", "east_fps", "down_fps"):
            _finite(f"wind.{name}", getattr(self, name), -300.0, 300.0)

    @classmethod
    def from_direction(cls, from_true_deg: float, speed_kt: float) -> "Wind":
        """Wind blowing FROM ``from_true_deg`` (true, meteorological) at ``speed_kt``."""
        _finite("wind from_true_deg", from_true_deg)
        _finite("wind speed_kt", speed_kt, 0.0, 150.0)
        north_fps, east_fps = wind_ne_fps(from_true_deg, speed_kt)
        return cls(north_fps=north_fps, east_fps=east_fps)


@dataclass(frozen=True)
class Turbulence:
    """Dryden (MIL-F-8785C) turbulence: ``turb-type`` 3 with the milspec inputs."""

    windspeed_20ft_fps: float
    severity: int = 3  # milspec probability-of-exceedance index 0..7 (3 ~ moderate)

    def __post_init__(self) -> None:
        _finite("turbulence.windspeed_20ft_fps", self.windspeed_20ft_fps, 0.0, 200.0)
        if isinstance(self.severity, bool) or not isinstance(self.severity, int) or not 0 <= self.severity <= 7:
            raise ValueError(f"turbulence.severity must be an integer in 0..7, got {self.severity!r}")


@dataclass(frozen=True)
class SessionConfig:
    """Start of an engine-out glide. Heading true, altitude MSL, speed KCAS, ``gamma_deg``
    the flight-path angle through the air (the start is the same in any steady wind).

    ``extra_properties`` are written (as given, any JSBSim property) before
    ``run_ic`` and once more after the engines are cut: the hook for extra drag or
    damage properties of a model. ``guidance_hz`` is the rate the autopilot runs
    at; physics runs every ``dt_s``.
    """

    model: str
    lat_deg: float
    lon_deg: float
    alt_ft: float
    heading_deg: float
    kcas: float
    gamma_deg: float = -3.5
    engines: Engines = Engines()
    wind: Wind = Wind()
    turbulence: Turbulence | None = None
    #: wind by altitude, written at the aircraft's altitude each guidance tick (``write_wind``);
    #: ``wind`` then gives the down component (and the start's wind, the layers' at ``alt_ft``)
    wind_layers: WindLayers | None = None
    terrain_elevation_ft: float = 0.0
    dt_s: float = DEFAULT_DT_S
    guidance_hz: float = 20.0
    extra_properties: Mapping[str, float] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if not isinstance(self.model, str) or not self.model:
            raise ValueError(f"model must be a JSBSim model name such as 'c172p' or 'A320G', got {self.model!r}")
        _finite("lat_deg", self.lat_deg, -89.0, 89.0)
        _finite("lon_deg", self.lon_deg, -180.0, 180.0)
        _finite("terrain_elevation_ft", self.terrain_elevation_ft, -1500.0, 30000.0)
        _finite("alt_ft", self.alt_ft, self.terrain_elevation_ft + 10.0, 60000.0,
                f"in [terrain_elevation_ft + 10 = {self.terrain_elevation_ft + 10.0:g}, 60000] ft MSL")
        _finite("heading_deg", self.heading_deg, 0.0, 360.0, "in [0, 360] deg true")
        _finite("kcas", self.kcas, 20.0, 450.0, "in [20, 450] kt")
        _finite("gamma_deg", self.gamma_deg, -30.0, 10.0)
        _finite("dt_s", self.dt_s, 1.0 / 1000.0, 1.0 / 20.0, "in [1/1000, 1/20] s")
        _finite("guidance_hz", self.guidance_hz, 1.0, 1.0 / self.dt_s, f"in [1, 1/dt_s = {1.0 / self.dt_s:g}] Hz")
        if not isinstance(self.engines, Engines):
            raise ValueError(f"engines must be an Engines value, got {self.engines!r}")
        if not isinstance(self.wind, Wind):
            raise ValueError(f"wind must be a Wind value, got {self.wind!r}")
        if self.wind_layers is not None and not isinstance(self.wind_layers, WindLayers):
            raise ValueError(f"wind_layers must be None or a WindLayers value, got {self.wind_layers!r}")
        if self.turbulence is not None and not isinstance(self.turbulence, Turbulence):
            raise ValueError(f"turbulence must be None or a Turbulence value, got {self.turbulence!r}")
        if not isinstance(self.extra_properties, Mapping):
            raise ValueError(f"extra_properties must be a mapping property name -> number, got {self.extra_properties!r}")
        for key, value in self.extra_properties.items():
            if not isinstance(key, str) or not key:
                raise ValueError(f"extra_properties keys must be JSBSim property names, got {key!r}")
            _finite(f"extra_properties[{key!r}]", value)
        object.__setattr__(self, "extra_properties", MappingProxyType(dict(self.extra_properties)))

    @property
    def steps_per_guidance(self) -> int:
        """Physics steps per guidance update (at least 1)."""
        return max(1, round(1.0 / (self.guidance_hz * self.dt_s)))


@dataclass(frozen=True)
class ContactUnits:
    """Contact unit indices of a model (``gear/num-units`` numbering).

    ``structure`` are airframe points (a WOW on one is a strike). ``prefixes[i]``
    is where unit i's properties live: ``"gear"`` (BOGEY) or ``"contact"``
    (STRUCTURE); a model may declare airframe points as BOGEY units.
    """

    nose: tuple[int, ...]
    main: tuple[int, ...]
    structure: tuple[int, ...]
    prefixes: tuple[str, ...] = ()

    @property
    def bogeys(self) -> tuple[int, ...]:
        return tuple(sorted(self.nose + self.main))

    def _prefix(self, i: int) -> str:
        if self.prefixes:
            return self.prefixes[i]
        return "contact" if i in self.structure else "gear"

    def wow_property(self, i: int) -> str:
        return f"{self._prefix(i)}/unit[{i}]/WOW"

    def agl_property(self, i: int) -> str:
        return f"{self._prefix(i)}/unit[{i}]/AGL-ft"


def discover_contacts(fdm, main_gear: tuple[int, ...] | None = None,
                      nose_gear: tuple[int, ...] | None = None) -> ContactUnits:
    """Read the contact units from a loaded model (see module docstring).

    With both ``main_gear`` and ``nose_gear`` given, every other unit is an
    airframe point whatever its JSBSim type; with only ``main_gear``, the other
    BOGEY units are nose gear and the STRUCTURE units airframe points.
    """
    pm = fdm.get_property_manager()
    n = int(fdm["gear/num-units"])
    prefixes: list[str] = []
    bogeys: list[int] = []
    structure: list[int] = []
    for i in range(n):
        if pm.hasNode(f"gear/unit[{i}]/WOW"):
            bogeys.append(i)
            prefixes.append("gear")
        elif pm.hasNode(f"contact/unit[{i}]/WOW"):
            structure.append(i)
            prefixes.append("contact")
        else:
            prefixes.append("gear")
    if not bogeys:
        raise ValueError(f"model has no BOGEY contact units (gear/num-units = {n}); cannot land it")
    for name, units in (("main_gear", main_gear), ("nose_gear", nose_gear)):
        if units is not None and (not all(isinstance(i, int) and i in bogeys for i in units)
                                  or (name == "main_gear" and not units)):
            raise ValueError(f"{name} must name BOGEY units among {bogeys}, got {units!r}")
    if main_gear is not None and nose_gear is not None:
        main, nose = tuple(main_gear), tuple(nose_gear)
        structure = [i for i in range(n) if i not in main and i not in nose]
    elif main_gear is not None:
        main = tuple(main_gear)
        nose = tuple(i for i in bogeys if i not in main)
    elif len(bogeys) >= 3:
        x = {i: fdm[f"gear/unit[{i}]/x-position"] for i in bogeys}
        front = min(bogeys, key=lambda i: x[i])
        nose = (front,)
        main = tuple(i for i in bogeys if i != front)
    else:
        nose, main = (), tuple(bogeys)
    return ContactUnits(nose=nose, main=main, structure=tuple(structure), prefixes=tuple(prefixes))


@dataclass(frozen=True)
class SimState:
    """Snapshot of the aircraft. Headings/tracks true in [0, 360), bank + right."""

    t_s: float
    lat_deg: float
    lon_deg: float
    h_msl_ft: float
    h_agl_ft: float
    pressure_alt_ft: float
    kcas: float
    ktas: float
    gs_fps: float
    heading_true_deg: float
    track_true_deg: float
    bank_deg: float
    pitch_deg: float
    sideslip_deg: float
    vs_fps: float  # + up
    gear_pos: float
    flap_pos_deg: float
    wow: tuple[bool, ...]  # every contact unit, gear/num-units order
    load_factor: float = 1.0  # normal load factor (accelerometer, g): lift over weight in a glide
    v_north_fps: float = 0.0  # ground (inertial) velocity, NED components
    v_east_fps: float = 0.0
    v_down_fps: float = 0.0
    #: the direction of the velocity through the air, true (the ground velocity less the wind
    #: at the aircraft, turbulence included); the nose's heading below 1 ft/s of it. In a turn
    #: the nose points about AOA x sin(bank) inside it.
    air_track_true_deg: float = 0.0


def _air_track_true_deg(v_north_fps: float, v_east_fps: float, wind_north_fps: float, wind_east_fps: float,
                        heading_true_deg: float) -> float:
    air_n, air_e = v_north_fps - wind_north_fps, v_east_fps - wind_east_fps
    if math.hypot(air_n, air_e) <= 1.0:
        return heading_true_deg
    return math.degrees(math.atan2(air_e, air_n)) % 360.0


def _put_in_wind(fdm, wind: Wind) -> None:
    """Start the aircraft in ``wind`` at the air-relative state already written (CAS,
    heading, ``gamma`` through the air, no sideslip): inertial velocity = air velocity +
    wind, and the initial-condition wind so ``run_ic`` starts the atmosphere with it.

    Why: JSBSim's IC wind setters keep the inertial velocity and change the air
    velocity; a wind written after ``run_ic`` does the same. Either way the aircraft met
    a step of airspeed and sideslip (25 kt across: 207 -> 213.6 KCAS and -5.9 deg of
    sideslip at once). Written while the IC wind is still zero, ``ic/vn-fps`` .. are the
    air velocity; ``ic/vw-mag-fps`` / ``ic/vw-dir-deg`` (toward which the air moves) then
    keep the inertial velocity. JSBSim 1.3 has no IC vertical wind property: the down
    component enters the inertial velocity here and the atmosphere when the session
    writes the wind after the first step (one physics step later)."""
    air_ned_fps = (fdm["ic/vn-fps"], fdm["ic/ve-fps"], fdm["ic/vd-fps"])
    for name, air, w in zip(("ic/vn-fps", "ic/ve-fps", "ic/vd-fps"), air_ned_fps,
                            (wind.north_fps, wind.east_fps, wind.down_fps)):
        fdm[name] = air + w
    horizontal_fps = math.hypot(wind.north_fps, wind.east_fps)
    if horizontal_fps > 0.0:
        fdm["ic/vw-mag-fps"] = horizontal_fps
        fdm["ic/vw-dir-deg"] = math.degrees(math.atan2(wind.east_fps, wind.north_fps))


#: What :meth:`EngineOutSession.state` reads (by cached node: the string lookup of ``fdm[name]``
#: walked the property tree for each of them at every sample).
_STATE_PROPERTIES = (
    "velocities/v-north-fps", "velocities/v-east-fps", "attitude/psi-deg", "position/lat-geod-deg",
    "position/long-gc-deg", "position/h-sl-ft", "position/h-agl-ft", "atmosphere/pressure-altitude",
    "velocities/vc-kts", "velocities/vtrue-kts", "velocities/vg-fps", "flight-path/psi-gt-rad", "attitude/phi-deg",
    "attitude/theta-deg", "aero/beta-deg", "gear/gear-pos-norm", "fcs/flap-pos-deg", "accelerations/Nz",
    "velocities/v-down-fps", "atmosphere/total-wind-north-fps", "atmosphere/total-wind-east-fps",
)


class EngineOutSession:
    """A JSBSim executive started in an engine-out glide (see module docstring)."""

    def __init__(self, config: SessionConfig, *, main_gear: tuple[int, ...] | None = None,
                 nose_gear: tuple[int, ...] | None = None) -> None:
        if not isinstance(config, SessionConfig):
            raise ValueError(f"config must be a SessionConfig, got {config!r}")
        self.config = config
        fdm = new_fdm(config.model, config.dt_s)
        self.fdm = fdm
        self._pm = fdm.get_property_manager()
        c = config
        fdm["ic/terrain-elevation-ft"] = c.terrain_elevation_ft
        fdm["ic/lat-geod-deg"] = c.lat_deg
        fdm["ic/long-gc-deg"] = c.lon_deg
        fdm["ic/h-sl-ft"] = c.alt_ft
        fdm["ic/psi-true-deg"] = c.heading_deg
        fdm["ic/vc-kts"] = c.kcas
        fdm["ic/gamma-deg"] = c.gamma_deg
        fdm["ic/phi-deg"] = 0.0
        _put_in_wind(fdm, c.wind)
        for cmd, pos in (("gear/gear-cmd-norm", "gear/gear-pos-norm"),
                         ("fcs/flap-cmd-norm", "fcs/flap-pos-deg"),
                         ("fcs/speedbrake-cmd-norm", "fcs/speedbrake-pos-norm")):
            fdm[cmd] = 0.0
            fdm[pos] = 0.0
        for name, value in c.extra_properties.items():
            fdm[name] = value
        if not fdm.run_ic():
            raise RuntimeError("JSBSim run_ic failed")
        fdm.run()
        self._set_engines(c.engines)
        for name, value in c.extra_properties.items():
            fdm[name] = value
        fdm["atmosphere/wind-north-fps"] = c.wind.north_fps
        fdm["atmosphere/wind-east-fps"] = c.wind.east_fps
        fdm["atmosphere/wind-down-fps"] = c.wind.down_fps
        self._wind_nodes = (self.node("position/h-sl-ft"), self.node("atmosphere/wind-north-fps"),
                            self.node("atmosphere/wind-east-fps"))
        #: the per-tick wind writer (None for a steady wind: nothing to do during the flight)
        self.write_wind = self._write_layered_wind if c.wind_layers is not None else None
        if c.wind_layers is not None:
            self._write_layered_wind()
        if c.turbulence is not None:
            fdm["atmosphere/turb-type"] = 3
            fdm["atmosphere/turbulence/milspec/windspeed_at_20ft_AGL-fps"] = c.turbulence.windspeed_20ft_fps
            fdm["atmosphere/turbulence/milspec/severity"] = c.turbulence.severity
        self.contacts = discover_contacts(fdm, main_gear, nose_gear)
        self.num_engines = self._count_engines()
        self._wow_nodes = [self.node(self.contacts.wow_property(i)) for i in range(self._num_units())]
        self._time = self.node("simulation/sim-time-sec")
        self._run = fdm.run
        self._state_getters = {name: self.node(name).get_double_value for name in _STATE_PROPERTIES}

    # -- edges -----------------------------------------------------------------
    def node(self, name: str):
        """Cached JSBSim property node (``get_double_value`` / ``set_double_value``)."""
        node = self._pm.get_node(name, False)
        if node is None:
            raise ValueError(f"no JSBSim property named {name!r} in model {self.config.model!r}")
        return node

    def set_terrain_elevation_ft(self, elevation_ft: float) -> None:
        """Terrain height MSL under the aircraft from now on (the ground of the site flown to)."""
        self.fdm["position/terrain-elevation-asl-ft"] = _finite("terrain_elevation_ft", elevation_ft, -1500.0, 30000.0)

    def has_property(self, name: str) -> bool:
        return bool(self._pm.hasNode(name))

    def _num_units(self) -> int:
        return int(self.fdm["gear/num-units"])

    def _count_engines(self) -> int:
        n = 0
        while self._pm.hasNode(f"propulsion/engine[{n}]/thrust-lbs"):
            n += 1
        return n

    def _set_engines(self, engines: Engines) -> None:
        fdm = self.fdm
        n = self._count_engines()
        if engines.running_index is not None and engines.running_index >= n:
            raise ValueError(f"engines.running_index must be < {n} (engines of {self.config.model!r}), "
                             f"got {engines.running_index}")
        has_cutoff = self._pm.hasNode("propulsion/cutoff_cmd")
        for i in range(n):
            fdm[f"fcs/throttle-cmd-norm[{i}]"] = 0.0
            fdm["propulsion/active_engine"] = i
            if i == engines.running_index:
                fdm["propulsion/set-running"] = i
                if self._pm.hasNode(f"fcs/mixture-cmd-norm[{i}]"):
                    fdm[f"fcs/mixture-cmd-norm[{i}]"] = 1.0
                if self._pm.hasNode("propulsion/magneto_cmd"):
                    fdm["propulsion/magneto_cmd"] = 3
                fdm[f"fcs/throttle-cmd-norm[{i}]"] = engines.throttle_norm
                continue
            if has_cutoff:
                fdm["propulsion/cutoff_cmd"] = 1
            if self._pm.hasNode("propulsion/magneto_cmd"):
                fdm["propulsion/magneto_cmd"] = 0
            if self._pm.hasNode(f"fcs/mixture-cmd-norm[{i}]"):
                fdm[f"fcs/mixture-cmd-norm[{i}]"] = 0.0
            if self._pm.hasNode("propulsion/starter_cmd"):
                fdm["propulsion/starter_cmd"] = 0
        fdm["propulsion/active_engine"] = -1 if engines.running_index is None else engines.running_index

    def _write_layered_wind(self) -> None:
        """JSBSim's wind (north, east) from the layers at the aircraft's altitude now."""
        h, north, east = self._wind_nodes
        n_fps, e_fps = self.config.wind_layers.ne_fps(h.get_double_value())
        north.set_double_value(n_fps)
        east.set_double_value(e_fps)

    # -- stepping ----------------------------------------------------------------
    @property
    def t_s(self) -> float:
        return self._time.get_double_value()

    def step(self, n: int = 1) -> None:
        """Advance ``n`` physics steps."""
        run = self._run
        for _ in range(n):
            run()

    def wow(self) -> tuple[bool, ...]:
        return tuple(node.get_double_value() > 0.5 for node in self._wow_nodes)

    def state(self) -> SimState:
        g = self._state_getters
        v_north_fps, v_east_fps = g["velocities/v-north-fps"](), g["velocities/v-east-fps"]()
        heading_true_deg = g["attitude/psi-deg"]() % 360.0
        v_down_fps = g["velocities/v-down-fps"]()
        return SimState(
            t_s=self.t_s,
            lat_deg=g["position/lat-geod-deg"](),
            lon_deg=g["position/long-gc-deg"](),
            h_msl_ft=g["position/h-sl-ft"](),
            h_agl_ft=g["position/h-agl-ft"](),
            pressure_alt_ft=g["atmosphere/pressure-altitude"](),
            kcas=g["velocities/vc-kts"](),
            ktas=g["velocities/vtrue-kts"](),
            gs_fps=g["velocities/vg-fps"](),
            heading_true_deg=heading_true_deg,
            track_true_deg=math.degrees(g["flight-path/psi-gt-rad"]()) % 360.0,
            bank_deg=g["attitude/phi-deg"](),
            pitch_deg=g["attitude/theta-deg"](),
            sideslip_deg=g["aero/beta-deg"](),
            vs_fps=-v_down_fps,
            gear_pos=g["gear/gear-pos-norm"](),
            flap_pos_deg=g["fcs/flap-pos-deg"](),
            wow=self.wow(),
            load_factor=g["accelerations/Nz"](),
            v_north_fps=v_north_fps,
            v_east_fps=v_east_fps,
            v_down_fps=v_down_fps,
            air_track_true_deg=_air_track_true_deg(v_north_fps, v_east_fps, g["atmosphere/total-wind-north-fps"](),
                                                   g["atmosphere/total-wind-east-fps"](), heading_true_deg),
        )

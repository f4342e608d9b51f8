"""Scenario schema: frozen dataclasses, TOML validation, and the runtime objects the env uses.

A scenario says *what to fly*: the initial condition, the pilot's command timeline, failures,
turbulence, sensor noise and the envelope whose exit ends the episode. Scenarios are TOML files;
`from_dict` validates a parsed file and every error names the file and the dotted field, e.g.::

    ScenarioError: high-g-turn.toml: field 'initial.mach': expected a number or [low, high],
    got 'fast'

(one line in practice).

Units are in the field names: ``_deg`` degrees, ``_deg_s`` deg/s, ``_g`` g (body normal load
factor, positive pulling up), ``_ft`` feet, ``_kt`` knots, ``_s`` seconds. Mach is dimensionless.
"number or [low, high]" means a fixed value or a uniform draw in [low, high) made once per episode
by `Scenario.sample`.

Top level
---------
=================  ==============  ======  ========  ==============================================
field              type            unit    default   notes
=================  ==============  ======  ========  ==============================================
id                 string          -       stem      file stem; must equal it for shipped files; no
                                                     "/" (reserved for grid members)
description        string          -       required  one line
duration_s         number          s       required  in (0, 86400]; at most 1e8 plant steps
dt_s               number          s       0.0058    in [1e-4, 0.1]; 0.0058 is the paper's step
throttle           number          -       1.0       0 (idle) .. 1 (full afterburner), held fixed
initial            table           -       required  (optional in a grid file) see [initial]
commands           array of tables -       -         the command timeline; exactly one of
random_commands    table           -       -         ``commands`` / ``random_commands`` is required
failures           array of tables -       none      see [[failures]]
turbulence         table           -       none      see [turbulence]; absent = still air
sensor_noise       table           -       none      see [sensor_noise]; absent = no noise
limits             table           -       below     see [limits]
grid               table           -       none      see [grid]; makes this a grid scenario
=================  ==============  ======  ========  ==============================================

[initial]
---------
===========  ==================  ====  =======  ==========================================
mach           number or [lo, hi]  -    req.  0.1 .. 2.0
altitude_ft    number or [lo, hi]  ft   req.  0 .. 60000, above limits.altitude_floor_ft
heading_deg    number or [lo, hi]  deg  0     -360 .. 360, true heading
latitude_deg   number              deg  0     -90 .. 90, geodetic latitude of the start
longitude_deg  number              deg  0     -180 .. 180, longitude of the start
===========  ==================  ====  =======  ==========================================

Initial Mach and altitude must lie inside [limits] (the altitude strictly above the floor) or
the episode would end at once. The env also refuses a start outside the aircraft model's
stated envelope (`nnfc_gym.plant.MODEL_ENVELOPE`: Mach 0.1 .. 1.6, 0 .. 50,000 ft).

[[commands]] (segments flown in order)
--------------------------------------
==============  ===========  =====  =======  ================================================
p_deg_s         number       deg/s  0        roll-rate command, -400 .. 400
nz_g            number       g      1        normal-acceleration command, -10 .. 15
end_when        condition    -      none     the segment ends when the condition holds
end_time_s      number       s      none     the segment ends at this absolute scenario time
p_jitter_deg_s  number       deg/s  0        >= 0; p += uniform(-j, +j), drawn once per episode
nz_jitter_g     number       g      0        >= 0; nz += uniform(-j, +j), drawn once per episode
==============  ===========  =====  =======  ================================================

A segment with both ends ends at whichever comes first. Every segment but the last must have an
end, and the last must have none (it holds to the end of the scenario), so the timeline is never
ambiguous. ``end_time_s`` values must increase from segment to segment. The beta command is
always 0 deg.

Condition strings are ``<signal> <op> <number>`` or ``abs(<signal>) <op> <number>`` with ``op`` in
``>= <= > <``; signals: time_s, phi_deg, theta_deg, psi_deg, alpha_deg, beta_deg, p_deg_s,
q_deg_s, r_deg_s, nz_g, mach, altitude_ft. They are parsed at load time into `Condition`; nothing
is ever passed to ``eval``.

[random_commands] (instead of [[commands]]: an RL training distribution)
------------------------------------------------------------------------
==================  ==================  =====  =======  =======================================
segment_s           number or [lo, hi]  s      req.     each segment's length; lo >= dt_s
p_segment_s         number or [lo, hi]  s      -        p on its own timeline of these lengths
nz_segment_s        number or [lo, hi]  s      -        nz on its own timeline of these lengths
p_deg_s             number or [lo, hi]  deg/s  req.     -400 .. 400
nz_g                number or [lo, hi]  g      req.     -10 .. 15
p_zero_probability  number              -      0        0 .. 1: chance a segment has p = 0
nz_one_probability  number              -      0        0 .. 1: chance a segment has nz = 1
==================  ==================  =====  =======  =======================================

Segments are drawn one after another until they cover ``duration_s``; at most 10,000 may be
needed (``duration_s / segment_s`` low end), so that a reset always ends quickly. With
``p_segment_s`` and/or ``nz_segment_s`` that command changes on its own timeline (the other
keeps ``segment_s``; with both, ``segment_s`` is refused as unused), and the segments are the
intervals between either timeline's changes (the bound counts both timelines).

[[failures]]
------------
============  ======  ===  ========  =========================================================
kind          string  -    req.      effectiveness | stuck | hard_over (a surface) | spike |
                                     sensor_bias | sensor_delay (a sensor)
surface       string  -    req./no   surface kinds: left_stabilator | right_stabilator |
                                     rudder
value         number  -    req./no   effectiveness: 0 .. 2 multiplier (0.7 = 30 % loss);
                                     spike: the observed value; sensor_bias: the bias added;
                                     both -1e4 .. 1e4 in the signal's unit
position_deg  number  deg  onset     stuck only: -30 .. 30, omitted = where it is at onset
limit         string  -    req./no   hard_over only: low | high (end of travel)
signal        string  -    req./no   sensor kinds: one of SENSED_SIGNALS (p_deg_s, q_deg_s,
                                     ..., mach, altitude_ft, qbar_psf, surface positions)
samples       int     -    1         spike only: 1 .. 1000 consecutive observations
delay_s       number  s    req./no   sensor_delay only: 0.001 .. 10, rounded to env steps
onset_s       number  s    0         >= 0, scenario time the failure starts; unannounced
============  ======  ===  ========  =========================================================

A field a kind does not take is an error (`FAILURE_FIELDS` lists what each takes). A
hard-over runs the surface from where it is at onset to the end of travel at its actuator's
rate limit (``nnfc_gym.plant.SURFACE_RATE_LIMITS_DEG_S``), then holds it there. Sensor
failures act on the observation only: the truth, the reward and the envelope checks are
untouched, and the errors in the observation are built from the sensed value (as with sensor
noise). A spike replaces the observed ``signal`` by ``value`` in ``samples`` consecutive
observations (env steps), from the first one at or after ``onset_s``; a bias adds ``value``
from onset on; a delay shows, from onset on, the signal's sensed value ``round(delay_s /
env dt)`` (at least 1) observations earlier. Order on one signal: noise, delay, bias, spike.

[turbulence] (JSBSim's own models)
----------------------------------
==================  ======  ===  ========  ====================================================
model               string  -    milspec   milspec | tustin (both Dryden spectra with
                                           MIL-F-8785C parameters)
severity            string  -    moderate  light | moderate | severe: MIL-F-8785C probability-
                                           of-exceedance curves 1e-2, 1e-3, 1e-5 (used above
                                           2000 ft)
wind_speed_20ft_kt  number  kt   by sev.   0 .. 100, wind at 20 ft (used below 2000 ft);
                                           default is MIL-F-8785C's 15 / 30 / 45 kt for light
                                           / moderate / severe

The plant (`nnfc_gym.plant.F18Plant.set_turbulence`) maps these names to JSBSim's properties;
a scenario holds only the names.
==================  ======  ===  ========  ====================================================

[sensor_noise]
--------------
Gaussian white-noise standard deviation added to each observed signal, in the signal's unit,
each >= 0, default 0: p_deg_s, q_deg_s, r_deg_s, alpha_deg, beta_deg, nz_g, phi_deg, theta_deg.

[limits] (the envelope; leaving it ends the episode)
----------------------------------------------------
=================  ==========  ===  ==============
alpha_deg          [lo, hi]    deg  [-15.0, 40.0]
beta_deg           [lo, hi]    deg  [-20.0, 20.0]
nz_g               [lo, hi]    g    [-4.0, 10.0]
mach               [lo, hi]    -    [0.15, 1.6]
altitude_floor_ft  number      ft   500.0
=================  ==========  ===  ==============

[grid]
------
``members`` is a non-empty array of inline tables with [initial]'s fields; each member is the
scenario with [initial] overridden by the member's fields. A member's Mach and altitude must be
numbers; its id is ``<grid-id>/m<mach>-h<altitude_ft>`` with Mach written with as many decimals as
needed (at least one) and altitude as an integer, e.g. ``high-g-turn-grid/m0.5-h10000``.
"""

from __future__ import annotations

import difflib
import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from nnfc_gym.units import DEFAULT_DT_S, DT_S_RANGE

__all__ = [
    "DEFAULT_DT_S",
    "FAILURE_FIELDS",
    "FAILURE_KINDS",
    "HARD_OVER_LIMITS",
    "MAX_DURATION_S",
    "MAX_PLANT_STEPS",
    "MAX_RANDOM_SEGMENTS",
    "NOISE_SIGNALS",
    "SENSED_SIGNALS",
    "SENSOR_DELAY_S_RANGE",
    "SENSOR_FAILURE_KINDS",
    "SENSOR_VALUE_RANGE",
    "SEVERITIES",
    "SIGNALS",
    "SURFACES",
    "SURFACE_FAILURE_KINDS",
    "TURBULENCE_MODELS",
    "Checker",
    "CommandSchedule",
    "CommandSegment",
    "Condition",
    "Episode",
    "Failure",
    "Initial",
    "Limits",
    "RandomCommands",
    "Range",
    "Scenario",
    "ScenarioError",
    "SensorNoise",
    "Turbulence",
    "from_dict",
    "member_id",
    "parse_condition",
]

SIGNALS: tuple[str, ...] = (
    "time_s",
    "phi_deg",
    "theta_deg",
    "psi_deg",
    "alpha_deg",
    "beta_deg",
    "p_deg_s",
    "q_deg_s",
    "r_deg_s",
    "nz_g",
    "mach",
    "altitude_ft",
)
"""Signals a condition may test (units in the names)."""

NOISE_SIGNALS: tuple[str, ...] = (
    "p_deg_s",
    "q_deg_s",
    "r_deg_s",
    "alpha_deg",
    "beta_deg",
    "nz_g",
    "phi_deg",
    "theta_deg",
)
"""Observed signals that [sensor_noise] may corrupt."""

SENSED_SIGNALS: tuple[str, ...] = (
    *NOISE_SIGNALS,
    "mach",
    "altitude_ft",
    "qbar_psf",
    "left_stab_deg",
    "right_stab_deg",
    "rudder_deg",
)
"""Observed signals a sensor failure may act on (names of the env's observation)."""

SURFACES: tuple[str, ...] = ("left_stabilator", "right_stabilator", "rudder")
SURFACE_FAILURE_KINDS: tuple[str, ...] = ("effectiveness", "stuck", "hard_over")
"""Failure kinds of a control surface (the env applies them to the plant)."""
SENSOR_FAILURE_KINDS: tuple[str, ...] = ("spike", "sensor_bias", "sensor_delay")
"""Failure kinds of a sensor (the env applies them to the observation)."""
FAILURE_KINDS: tuple[str, ...] = SURFACE_FAILURE_KINDS + SENSOR_FAILURE_KINDS
HARD_OVER_LIMITS: tuple[str, ...] = ("low", "high")
"""The ends of travel a hard-over drives a surface to."""
SENSOR_VALUE_RANGE: tuple[float, float] = (-1e4, 1e4)
"""Bounds of a spike's value and a sensor bias, in the signal's unit."""
SENSOR_DELAY_S_RANGE: tuple[float, float] = (0.001, 10.0)
"""Bounds of a sensor delay (s)."""
TURBULENCE_MODELS: tuple[str, ...] = ("milspec", "tustin")
"""Turbulence models (JSBSim's, both Dryden spectra with MIL-F-8785C parameters)."""
SEVERITIES: tuple[str, ...] = ("light", "moderate", "severe")
"""MIL-F-8785C turbulence severities (probability of exceedance 1e-2, 1e-3, 1e-5)."""
SEVERITY_WIND_20FT_KT: dict[str, float] = {"light": 15.0, "moderate": 30.0, "severe": 45.0}
"""MIL-F-8785C low-altitude wind speed at 20 ft per severity, kt (the default)."""

MAX_DURATION_S = 86400.0
"""Longest scenario (s): one day of simulated flight."""
MAX_PLANT_STEPS = 10**8
"""Most plant steps (``duration_s / dt_s``) a scenario may take."""
MAX_RANDOM_SEGMENTS = 10_000
"""Most command segments a ``[random_commands]`` draw may need to cover ``duration_s``."""

_TIME_EPS_S = 1e-9


class ScenarioError(ValueError):
    """A scenario file or id is invalid. ``file`` and ``field`` say where (either may be None)."""

    def __init__(self, message: str, *, file: str | None = None, field: str | None = None):
        self.file = file
        self.field = field
        self.reason = message
        parts = []
        if file:
            parts.append(file)
        if field:
            parts.append(f"field '{field}'")
        parts.append(message)
        super().__init__(": ".join(parts))


# --------------------------------------------------------------------------------------------
# Schema dataclasses
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True, slots=True)
class Range:
    """A closed interval [low, high]; drawn uniformly, or fixed when low == high."""

    low: float
    high: float

    @property
    def is_fixed(self) -> bool:
        """True when low == high (no draw is made)."""
        return self.low == self.high

    def draw(self, rng: np.random.Generator) -> float:
        """A uniform draw in [low, high) from ``rng``; ``low`` without drawing if fixed."""
        if self.low == self.high:
            return self.low
        return float(rng.uniform(self.low, self.high))

    @classmethod
    def fixed(cls, value: float) -> Range:
        """The degenerate range [value, value]."""
        return cls(float(value), float(value))


_OPS = (">=", "<=", ">", "<")


@dataclass(frozen=True, slots=True)
class Condition:
    """``[abs(]signal[)] op threshold``, e.g. ``phi_deg >= 80``; threshold in the signal's unit."""

    signal: str
    op: str
    threshold: float
    use_abs: bool = False

    def __post_init__(self) -> None:
        if self.signal not in SIGNALS:
            raise ValueError(f"unknown signal {self.signal!r}")
        if self.op not in _OPS:
            raise ValueError(f"unknown operator {self.op!r}")

    def check(self, value: float) -> bool:
        """Whether the condition holds for this value of its signal."""
        if self.use_abs:
            value = abs(value)
        op = self.op
        if op == ">=":
            return value >= self.threshold
        if op == "<=":
            return value <= self.threshold
        if op == ">":
            return value > self.threshold
        return value < self.threshold

    def holds(self, signals: Mapping[str, float]) -> bool:
        """Whether the condition holds; ``signals`` must contain ``self.signal``."""
        return self.check(signals[self.signal])

    def __str__(self) -> str:
        name = f"abs({self.signal})" if self.use_abs else self.signal
        return f"{name} {self.op} {self.threshold:g}"


@dataclass(frozen=True, slots=True)
class CommandSegment:
    """One segment of the command timeline: roll rate (deg/s) and normal load (g) commands."""

    p_deg_s: float = 0.0
    nz_g: float = 1.0
    end_when: Condition | None = None
    end_time_s: float | None = None
    p_jitter_deg_s: float = 0.0
    nz_jitter_g: float = 0.0


@dataclass(frozen=True, slots=True)
class RandomCommands:
    """A distribution of command timelines: segment length (s), p (deg/s) and nz (g) ranges.

    ``p_segment_s`` / ``nz_segment_s`` (s), when given, time that command on its own
    timeline (the other keeps ``segment_s``), so a short roll and a long pull can overlap;
    with neither, one length is drawn per segment for both. ``segment_s`` is None only when
    both are given."""

    segment_s: Range | None
    p_deg_s: Range
    nz_g: Range
    p_zero_probability: float = 0.0
    nz_one_probability: float = 0.0
    p_segment_s: Range | None = None
    nz_segment_s: Range | None = None

    @property
    def lengths(self) -> tuple[Range, Range] | tuple[Range]:
        """The segment lengths drawn (s): ``(p's, nz's)`` on separate timelines, else
        ``(segment_s,)``."""
        if self.p_segment_s is None and self.nz_segment_s is None:
            return (self.segment_s,)
        return (self.p_segment_s or self.segment_s, self.nz_segment_s or self.segment_s)

    def most_segments(self, duration_s: float) -> float:
        """The most segments a draw covering ``duration_s`` (s) may need."""
        return sum(duration_s / length.low for length in self.lengths)

    def draw(self, rng: np.random.Generator, duration_s: float) -> tuple[CommandSegment, ...]:
        """Segments covering ``duration_s``, ending at absolute times; the last holds.
        ``ValueError`` if more than `MAX_RANDOM_SEGMENTS` could be needed."""
        if self.most_segments(duration_s) > MAX_RANDOM_SEGMENTS:
            lows = " and ".join(f"{length.low:g} s" for length in self.lengths)
            raise ValueError(
                f"covering {duration_s:g} s with segments from {lows} may "
                f"take more than {MAX_RANDOM_SEGMENTS} segments"
            )

        def p() -> float:
            return 0.0 if rng.random() < self.p_zero_probability else self.p_deg_s.draw(rng)

        def nz() -> float:
            return 1.0 if rng.random() < self.nz_one_probability else self.nz_g.draw(rng)

        lengths = self.lengths
        if len(lengths) == 1:
            held = _held(rng, lengths[0], duration_s, lambda: (p(), nz()))
            segments = [CommandSegment(p_deg_s=a, nz_g=b, end_time_s=t) for t, (a, b) in held]
        else:
            segments = _merged(_held(rng, lengths[0], duration_s, p),
                               _held(rng, lengths[1], duration_s, nz), duration_s)  # fmt: skip
        segments[-1] = replace(segments[-1], end_time_s=None)
        return tuple(segments)


def _held(rng: np.random.Generator, length: Range, duration_s: float, value) -> list[tuple]:
    """``(end_time_s, value())`` pieces of lengths drawn from ``length`` (s) until they cover
    ``duration_s`` (s); each piece draws its length, then its value."""
    out, t = [], 0.0
    while t < duration_s:
        t += length.draw(rng)
        out.append((t, value()))
    return out


def _merged(p: list[tuple], nz: list[tuple], duration_s: float) -> list[CommandSegment]:
    """One timeline from p's and nz's pieces (:func:`_held`): a segment per interval between
    their ends, up to the first end at or after ``duration_s`` (s)."""
    out: list[CommandSegment] = []
    i = j = 0
    while True:
        end = min(p[i][0], nz[j][0])
        out.append(CommandSegment(p_deg_s=p[i][1], nz_g=nz[j][1], end_time_s=end))
        if end >= duration_s:
            return out
        i += p[i][0] == end
        j += nz[j][0] == end


@dataclass(frozen=True, slots=True)
class Initial:
    """Initial condition: Mach (-), altitude (ft), true heading (deg), fixed or ranges, and the
    start's geodetic latitude and longitude (deg)."""

    mach: Range
    altitude_ft: Range
    heading_deg: Range = Range(0.0, 0.0)
    latitude_deg: float = 0.0
    longitude_deg: float = 0.0


@dataclass(frozen=True, slots=True)
class Failure:
    """A failure, unannounced to the controller, starting at ``onset_s`` (s).

    Of a control ``surface`` (``signal`` None):
    ``kind == "effectiveness"``: ``value`` multiplies the surface's effect (0.7 = 30 % loss).
    ``kind == "stuck"``: the surface holds ``position_deg`` (deg), or, if None, the position it
    has at onset; ``value`` is None.
    ``kind == "hard_over"``: from where it is at onset the surface runs to its ``limit``
    ("low" or "high" end of travel) at its actuator's rate limit, and stays there.
    Of a sensor (``surface`` None), on the observed ``signal`` (one of `SENSED_SIGNALS`):
    ``kind == "spike"``: the signal reads ``value`` (in the signal's unit) in ``samples``
    consecutive observations from the first at or after ``onset_s``.
    ``kind == "sensor_bias"``: ``value`` (in the signal's unit) is added from onset on.
    ``kind == "sensor_delay"``: from onset on the signal shows its value ``value`` seconds
    (rounded to whole env steps, at least one) earlier.
    """

    surface: str | None
    kind: str
    value: float | None = None
    onset_s: float = 0.0
    position_deg: float | None = None
    signal: str | None = None
    samples: int = 1
    limit: str | None = None

    @property
    def is_sensor(self) -> bool:
        """True for a sensor failure (`SENSOR_FAILURE_KINDS`), False for a surface failure."""
        return self.kind in SENSOR_FAILURE_KINDS


@dataclass(frozen=True, slots=True)
class Turbulence:
    """JSBSim turbulence: model, MIL-F-8785C severity, wind at 20 ft (kt)."""

    model: str = "milspec"
    severity: str = "moderate"
    wind_speed_20ft_kt: float = SEVERITY_WIND_20FT_KT["moderate"]


@dataclass(frozen=True, slots=True)
class SensorNoise:
    """Gaussian white-noise standard deviation per observed signal, in the signal's unit."""

    p_deg_s: float = 0.0
    q_deg_s: float = 0.0
    r_deg_s: float = 0.0
    alpha_deg: float = 0.0
    beta_deg: float = 0.0
    nz_g: float = 0.0
    phi_deg: float = 0.0
    theta_deg: float = 0.0

    def as_dict(self) -> dict[str, float]:
        """Signal name -> standard deviation, for every signal in `NOISE_SIGNALS`."""
        return {name: getattr(self, name) for name in NOISE_SIGNALS}


@dataclass(frozen=True, slots=True)
class Limits:
    """The flight envelope; leaving it ends the episode. Ranges are (low, high)."""

    alpha_deg: tuple[float, float] = (-15.0, 40.0)
    beta_deg: tuple[float, float] = (-20.0, 20.0)
    nz_g: tuple[float, float] = (-4.0, 10.0)
    mach: tuple[float, float] = (0.15, 1.6)
    altitude_floor_ft: float = 500.0

    def violated(self, signals: Mapping[str, float]) -> str | None:
        """The first limit ``signals`` break (its field name), or None if inside.

        Needs alpha_deg, beta_deg, nz_g, mach and altitude_ft.
        """
        for name in ("alpha_deg", "beta_deg", "nz_g", "mach"):
            low, high = getattr(self, name)
            value = signals[name]
            if not low <= value <= high:
                return name
        if signals["altitude_ft"] < self.altitude_floor_ft:
            return "altitude_floor_ft"
        return None


class CommandSchedule:
    """The pilot's command timeline for one episode; cheap to call every step.

    ``update(time_s, signals)`` first ends the current segment (and any following ones) whose
    end holds for ``time_s`` and ``signals``, then returns the current segment's commands, so a
    switch takes effect in the same call. ``end_time_s`` is compared with a 1e-9 s tolerance.
    ``time_s`` conditions use the ``time_s`` argument, not ``signals``.
    """

    __slots__ = ("_commands", "_ends", "_last", "segment_index", "segment_start_s", "segments")

    def __init__(self, segments: Sequence[CommandSegment]):
        if not segments:
            raise ValueError("a CommandSchedule needs at least one segment")
        self.segments: tuple[CommandSegment, ...] = tuple(segments)
        self._commands = tuple((float(s.p_deg_s), float(s.nz_g)) for s in self.segments)
        self._ends = tuple(
            (None if s.end_time_s is None else s.end_time_s - _TIME_EPS_S, s.end_when)
            for s in self.segments
        )
        self._last = len(self.segments) - 1
        self.segment_index = 0
        self.segment_start_s = 0.0

    @property
    def required_signals(self) -> frozenset[str]:
        """Signals ``update`` reads from its ``signals`` mapping."""
        return frozenset(
            s.end_when.signal
            for s in self.segments
            if s.end_when is not None and s.end_when.signal != "time_s"
        )

    def reset(self) -> None:
        """Back to the first segment at time 0."""
        self.segment_index = 0
        self.segment_start_s = 0.0

    def update(self, time_s: float, signals: Mapping[str, float]) -> tuple[float, float, float]:
        """Advance past ended segments; return (p_cmd_deg_s, nz_cmd_g, beta_cmd_deg)."""
        i = self.segment_index
        while i < self._last:
            end_t, cond = self._ends[i]
            if end_t is not None and time_s >= end_t:
                pass
            elif cond is not None and cond.check(
                time_s if cond.signal == "time_s" else signals[cond.signal]
            ):
                pass
            else:
                break
            i += 1
            self.segment_start_s = time_s
        self.segment_index = i
        p, nz = self._commands[i]
        return p, nz, 0.0

    def copy(self) -> CommandSchedule:
        """An independent schedule with the same segments and state."""
        new = CommandSchedule.__new__(CommandSchedule)
        new.segments = self.segments
        new._commands = self._commands
        new._ends = self._ends
        new._last = self._last
        new.segment_index = self.segment_index
        new.segment_start_s = self.segment_start_s
        return new

    def __repr__(self) -> str:
        return (
            f"CommandSchedule({len(self.segments)} segments, index={self.segment_index}, "
            f"start={self.segment_start_s:g} s)"
        )


@dataclass(frozen=True, slots=True)
class Episode:
    """One concrete draw of a scenario: everything the env needs to run one episode.

    Units: altitude ft, heading, latitude and longitude deg, durations s. ``segments`` are the
    concrete command segments (jitter applied); ``commands`` is a fresh `CommandSchedule` over
    them (not compared: equality is on ``segments``). ``plant_seed`` seeds the plant's own
    random processes (JSBSim ``simulation/randomseed`` for turbulence); None when the scenario
    has no turbulence.
    """

    scenario_id: str
    mach: float
    altitude_ft: float
    heading_deg: float
    latitude_deg: float
    longitude_deg: float
    throttle: float
    duration_s: float
    dt_s: float
    segments: tuple[CommandSegment, ...]
    failures: tuple[Failure, ...]
    turbulence: Turbulence | None
    sensor_noise: SensorNoise | None
    limits: Limits
    plant_seed: int | None
    commands: CommandSchedule = field(compare=False, hash=False, repr=False)


@dataclass(frozen=True, slots=True)
class Scenario:
    """A validated scenario (or a grid of them). Build with `from_dict` or ``scenarios.load``.

    Exactly one of ``commands`` / ``random_commands`` is set. A grid has non-empty ``members``
    (each a plain Scenario with ``grid_id`` set); its ``initial`` is the bounding range of its
    members and it cannot be sampled. ``source`` is the file it came from ('' if none).
    """

    id: str
    description: str
    initial: Initial
    duration_s: float
    dt_s: float = DEFAULT_DT_S
    throttle: float = 1.0
    commands: tuple[CommandSegment, ...] = ()
    random_commands: RandomCommands | None = None
    failures: tuple[Failure, ...] = ()
    turbulence: Turbulence | None = None
    sensor_noise: SensorNoise | None = None
    limits: Limits = field(default_factory=Limits)
    members: tuple[Scenario, ...] = ()
    grid_id: str | None = None
    source: str = ""

    @property
    def is_grid(self) -> bool:
        """True for a grid scenario (use its ``members``)."""
        return bool(self.members)

    @property
    def is_random(self) -> bool:
        """True if `sample` draws anything (ranges, jitter, random commands or turbulence)."""
        init = self.initial
        return (
            self.random_commands is not None
            or self.turbulence is not None
            or not (init.mach.is_fixed and init.altitude_ft.is_fixed and init.heading_deg.is_fixed)
            or any(s.p_jitter_deg_s > 0 or s.nz_jitter_g > 0 for s in self.commands)
        )

    @property
    def depends_on_seed(self) -> bool:
        """True if a flight of it depends on the reset seed: `is_random` (the episode draw)
        or sensor noise (drawn by the env from the same seeded generator)."""
        return self.is_random or self.sensor_noise is not None

    def sample(self, rng: np.random.Generator) -> Episode:
        """Draw one `Episode`, using only ``rng`` (same generator state -> equal Episode).

        Draw order: Mach, altitude, heading (each only if a range), per-segment jitter (only if
        non-zero) or the random command sequence, then the plant seed (only with turbulence).
        """
        if self.members:
            raise ScenarioError(
                f"scenario '{self.id}' is a grid of {len(self.members)}: sample one of its "
                "members (scenarios.expand or load '<grid-id>/<member>')",
                file=self.source or None,
            )
        init = self.initial
        mach = init.mach.draw(rng)
        altitude_ft = init.altitude_ft.draw(rng)
        heading_deg = init.heading_deg.draw(rng)
        if self.random_commands is not None:
            segments = self.random_commands.draw(rng, self.duration_s)
        else:
            segments = tuple(_jittered(s, rng) for s in self.commands)
        plant_seed = None
        if self.turbulence is not None:
            plant_seed = int(rng.integers(0, 2**31 - 1))
        return Episode(
            scenario_id=self.id,
            mach=mach,
            altitude_ft=altitude_ft,
            heading_deg=heading_deg,
            latitude_deg=init.latitude_deg,
            longitude_deg=init.longitude_deg,
            throttle=self.throttle,
            duration_s=self.duration_s,
            dt_s=self.dt_s,
            segments=segments,
            failures=self.failures,
            turbulence=self.turbulence,
            sensor_noise=self.sensor_noise,
            limits=self.limits,
            plant_seed=plant_seed,
            commands=CommandSchedule(segments),
        )


def _jittered(seg: CommandSegment, rng: np.random.Generator) -> CommandSegment:
    if seg.p_jitter_deg_s == 0.0 and seg.nz_jitter_g == 0.0:
        return seg
    p = seg.p_deg_s
    nz = seg.nz_g
    if seg.p_jitter_deg_s > 0.0:
        p += float(rng.uniform(-seg.p_jitter_deg_s, seg.p_jitter_deg_s))
    if seg.nz_jitter_g > 0.0:
        nz += float(rng.uniform(-seg.nz_jitter_g, seg.nz_jitter_g))
    return replace(seg, p_deg_s=p, nz_g=nz, p_jitter_deg_s=0.0, nz_jitter_g=0.0)


def member_id(grid_id: str, mach: float, altitude_ft: float) -> str:
    """``<grid_id>/m<mach>-h<altitude_ft>``: shortest Mach with >= 1 decimal, integer ft."""
    return f"{grid_id}/m{float(mach)!r}-h{round(altitude_ft)}"


# --------------------------------------------------------------------------------------------
# Conditions
# --------------------------------------------------------------------------------------------

_NUMBER = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"
_CONDITION_RE = re.compile(
    rf"^\s*(?:abs\(\s*(?P<abs>\w+)\s*\)|(?P<plain>\w+))\s*(?P<op>>=|<=|>|<)\s*(?P<num>{_NUMBER})\s*$"
)


def parse_condition(text: str) -> Condition:
    """Parse ``<signal> <op> <number>`` or ``abs(<signal>) <op> <number>``; ValueError if bad."""
    match = _CONDITION_RE.match(text)
    if match is None:
        raise ValueError(
            f"malformed condition {text!r}: expected '<signal> <op> <number>' or "
            "'abs(<signal>) <op> <number>' with op one of >= <= > <"
        )
    signal = match["abs"] or match["plain"]
    if signal not in SIGNALS:
        raise ValueError(
            f"unknown signal {signal!r} in condition {text!r}{_suggest(signal, SIGNALS)}; "
            f"signals: {', '.join(SIGNALS)}"
        )
    return Condition(signal, match["op"], float(match["num"]), use_abs=match["abs"] is not None)


# --------------------------------------------------------------------------------------------
# Validation
# --------------------------------------------------------------------------------------------


def _suggest(word: str, choices: Sequence[str]) -> str:
    close = difflib.get_close_matches(word, choices, n=1, cutoff=0.6)
    return f" (did you mean '{close[0]}'?)" if close else ""


def _show(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, dict):
        return "a table"
    return repr(value)


def _join(prefix: str, name: str) -> str:
    return f"{prefix}.{name}" if prefix else name


class Checker:
    """Validates the values of one parsed TOML file (``file`` names it), raising
    `ScenarioError` naming the file and the dotted field. Shared by the scenario schema and
    the campaign families (`scenarios.families`)."""

    def __init__(self, file: str):
        self.file = file

    def error(self, field_: str | None, message: str) -> ScenarioError:
        return ScenarioError(message, file=self.file, field=field_)

    def table(self, value: Any, where: str, allowed: Sequence[str]) -> Mapping[str, Any]:
        if not isinstance(value, Mapping):
            raise self.error(where or None, f"expected a table, got {_show(value)}")
        for key in value:
            if key not in allowed:
                raise self.error(
                    _join(where, key),
                    f"unknown field{_suggest(key, allowed)}; allowed fields: {', '.join(allowed)}",
                )
        return value

    def require(self, table: Mapping[str, Any], where: str, key: str) -> Any:
        if key not in table:
            raise self.error(_join(where, key), "missing required field")
        return table[key]

    def number(
        self,
        value: Any,
        where: str,
        low: float = -math.inf,
        high: float = math.inf,
        *,
        low_open: bool = False,
    ) -> float:
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise self.error(where, f"expected a number, got {_show(value)}")
        x = float(value)
        too_low = x <= low if low_open else x < low
        if math.isnan(x) or too_low or x > high:
            left = "(" if low_open else "["
            raise self.error(where, f"expected a number in {left}{low:g}, {high:g}], got {x:g}")
        return x

    def pair(self, value: Any, where: str, low: float, high: float) -> tuple[float, float]:
        if not (isinstance(value, list) and len(value) == 2):
            raise self.error(where, f"expected [low, high], got {_show(value)}")
        lo = self.number(value[0], f"{where}[0]", low, high)
        hi = self.number(value[1], f"{where}[1]", low, high)
        if lo > hi:
            raise self.error(where, f"range low {lo:g} > high {hi:g}")
        return lo, hi

    def number_or_range(self, value: Any, where: str, low: float, high: float) -> Range:
        if isinstance(value, list):
            return Range(*self.pair(value, where, low, high))
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise self.error(where, f"expected a number or [low, high], got {_show(value)}")
        return Range.fixed(self.number(value, where, low, high))

    def string(self, value: Any, where: str) -> str:
        if not isinstance(value, str):
            raise self.error(where, f"expected a string, got {_show(value)}")
        return value

    def choice(self, value: Any, where: str, choices: Sequence[str]) -> str:
        s = self.string(value, where)
        if s not in choices:
            raise self.error(
                where,
                f"unknown value {s!r}{_suggest(s, choices)}; expected one of: "
                + " | ".join(choices),
            )
        return s

    def array_of_tables(self, value: Any, where: str) -> list[Mapping[str, Any]]:
        if isinstance(value, Mapping):
            raise self.error(where, f"expected an array of tables ([[{where}]]), got a table")
        if not isinstance(value, list) or not all(isinstance(v, Mapping) for v in value):
            raise self.error(
                where, f"expected an array of tables ([[{where}]]), got {_show(value)}"
            )
        return value


_TOP = (
    "id",
    "description",
    "duration_s",
    "dt_s",
    "throttle",
    "initial",
    "commands",
    "random_commands",
    "failures",
    "turbulence",
    "sensor_noise",
    "limits",
    "grid",
)
_INITIAL = ("mach", "altitude_ft", "heading_deg", "latitude_deg", "longitude_deg")
_SEGMENT = ("p_deg_s", "nz_g", "end_when", "end_time_s", "p_jitter_deg_s", "nz_jitter_g")
_RANDOM = ("segment_s", "p_segment_s", "nz_segment_s", "p_deg_s", "nz_g", "p_zero_probability",
           "nz_one_probability")  # fmt: skip
_FAILURE = (
    "kind", "onset_s", "surface", "value", "position_deg", "limit", "signal", "samples", "delay_s"
)  # fmt: skip
FAILURE_FIELDS: dict[str, tuple[str, ...]] = {
    "effectiveness": ("surface", "value"),
    "stuck": ("surface", "position_deg"),
    "hard_over": ("surface", "limit"),
    "spike": ("signal", "value", "samples"),
    "sensor_bias": ("signal", "value"),
    "sensor_delay": ("signal", "delay_s"),
}
"""The ``[[failures]]`` fields each kind takes besides ``kind`` and ``onset_s``."""
_TURBULENCE = ("model", "severity", "wind_speed_20ft_kt")
_LIMITS = ("alpha_deg", "beta_deg", "nz_g", "mach", "altitude_floor_ft")

_MACH = (0.1, 2.0)
_ALTITUDE_FT = (0.0, 60000.0)
_HEADING_DEG = (-360.0, 360.0)
_LATITUDE_DEG = (-90.0, 90.0)
_LONGITUDE_DEG = (-180.0, 180.0)
_INITIAL_BOUNDS = {
    "mach": _MACH,
    "altitude_ft": _ALTITUDE_FT,
    "heading_deg": _HEADING_DEG,
    "latitude_deg": _LATITUDE_DEG,
    "longitude_deg": _LONGITUDE_DEG,
}
_SPIKE_SAMPLES = (1, 1000)
_P_DEG_S = (-400.0, 400.0)
_NZ_G = (-10.0, 15.0)
_ID_RE = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]*$")


def from_dict(
    data: Mapping[str, Any],
    *,
    file: str = "<dict>",
    default_id: str | None = None,
    source: str = "",
) -> Scenario:
    """Validate a parsed scenario (a TOML document as a dict) and build the `Scenario`.

    ``file`` names the input in errors; ``default_id`` is used when ``id`` is absent (the loader
    passes the file stem). Raises `ScenarioError` naming ``file`` and the dotted field.
    """
    c = Checker(file)
    top = c.table(data, "", _TOP)
    sid, description = _identity(c, top, default_id)
    duration_s, dt_s = _timing(c, top)
    limits = _limits(c, top.get("limits", {}))
    is_grid = "grid" in top
    initial_raw = top.get("initial") if is_grid else c.require(top, "", "initial")
    initial = None
    if initial_raw is not None:
        c.table(initial_raw, "initial", _INITIAL)
        if not is_grid:
            initial = _initial(c, initial_raw, "initial", limits)
        else:  # members complete it; check what is there now so errors name [initial]
            for key, value in initial_raw.items():
                c.number_or_range(value, f"initial.{key}", *_INITIAL_BOUNDS[key])
    commands, random_commands = _timeline(c, top, duration_s, dt_s)
    base = Scenario(
        id=sid,
        description=description,
        initial=initial or Initial(Range.fixed(0.0), Range.fixed(0.0)),
        duration_s=duration_s,
        dt_s=dt_s,
        throttle=c.number(top.get("throttle", 1.0), "throttle", 0.0, 1.0),
        commands=commands,
        random_commands=random_commands,
        failures=tuple(
            _failure(c, f, f"failures[{i}]")
            for i, f in enumerate(c.array_of_tables(top.get("failures", []), "failures"))
        ),
        turbulence=_turbulence(c, top["turbulence"]) if "turbulence" in top else None,
        sensor_noise=_sensor_noise(c, top["sensor_noise"]) if "sensor_noise" in top else None,
        limits=limits,
        source=source,
    )
    if not is_grid:
        return base
    members = _members(c, top["grid"], initial_raw or {}, limits, base)
    bounds = Initial(
        mach=_hull(m.initial.mach for m in members),
        altitude_ft=_hull(m.initial.altitude_ft for m in members),
        heading_deg=_hull(m.initial.heading_deg for m in members),
    )
    return replace(base, initial=bounds, members=members)


def _identity(c: Checker, top: Mapping[str, Any], default_id: str | None) -> tuple[str, str]:
    """The scenario's ``id`` and one-line ``description``."""
    if "id" in top:
        sid = c.string(top["id"], "id")
    elif default_id is not None:
        sid = default_id
    else:
        raise c.error("id", "missing required field")
    if not _ID_RE.match(sid):
        raise c.error("id", f"expected letters, digits, '_', '.', '-' (no '/'), got {sid!r}")
    description = c.string(c.require(top, "", "description"), "description").strip()
    if not description or "\n" in description:
        raise c.error("description", "expected one non-empty line")
    return sid, description


def _timing(c: Checker, top: Mapping[str, Any]) -> tuple[float, float]:
    """``duration_s`` (finite, at most `MAX_DURATION_S`) and ``dt_s`` (in `DT_S_RANGE`), with
    at most `MAX_PLANT_STEPS` plant steps."""
    duration_s = c.number(
        c.require(top, "", "duration_s"), "duration_s", 0.0, MAX_DURATION_S, low_open=True
    )
    dt_s = c.number(top.get("dt_s", DEFAULT_DT_S), "dt_s", *DT_S_RANGE)
    if dt_s > duration_s:
        raise c.error("dt_s", f"step {dt_s:g} s is longer than duration_s {duration_s:g} s")
    if duration_s / dt_s > MAX_PLANT_STEPS:
        raise c.error(
            "duration_s",
            f"{duration_s:g} s at dt_s {dt_s:g} s is {duration_s / dt_s:.3g} plant steps; "
            f"at most {MAX_PLANT_STEPS:.0e}",
        )
    return duration_s, dt_s


def _timeline(
    c: Checker, top: Mapping[str, Any], duration_s: float, dt_s: float
) -> tuple[tuple[CommandSegment, ...], RandomCommands | None]:
    """``[[commands]]`` or ``[random_commands]`` (exactly one of them)."""
    has_cmds, has_random = "commands" in top, "random_commands" in top
    if has_cmds and has_random:
        raise c.error("random_commands", "give either [[commands]] or [random_commands], not both")
    if has_random:
        return (), _random_commands(c, top["random_commands"], duration_s, dt_s)
    if has_cmds:
        return _commands(c, top["commands"]), None
    raise c.error("commands", "missing required field (or give [random_commands])")


def _hull(ranges: Any) -> Range:
    ranges = list(ranges)
    return Range(min(r.low for r in ranges), max(r.high for r in ranges))


def _initial(c: Checker, raw: Mapping[str, Any], where: str, limits: Limits) -> Initial:
    mach = c.number_or_range(c.require(raw, where, "mach"), f"{where}.mach", *_MACH)
    alt = c.number_or_range(
        c.require(raw, where, "altitude_ft"), f"{where}.altitude_ft", *_ALTITUDE_FT
    )
    heading = c.number_or_range(raw.get("heading_deg", 0.0), f"{where}.heading_deg", *_HEADING_DEG)
    lat = c.number(raw.get("latitude_deg", 0.0), f"{where}.latitude_deg", *_LATITUDE_DEG)
    lon = c.number(raw.get("longitude_deg", 0.0), f"{where}.longitude_deg", *_LONGITUDE_DEG)
    lo, hi = limits.mach
    if mach.low < lo or mach.high > hi:
        raise c.error(
            f"{where}.mach",
            f"Mach [{mach.low:g}, {mach.high:g}] is outside limits.mach [{lo:g}, {hi:g}]: "
            "the episode would end at once",
        )
    if alt.low <= limits.altitude_floor_ft:
        raise c.error(
            f"{where}.altitude_ft",
            f"altitude {alt.low:g} ft is at or below limits.altitude_floor_ft "
            f"{limits.altitude_floor_ft:g}: the episode would end at once",
        )
    return Initial(mach, alt, heading, lat, lon)


def _commands(c: Checker, raw: Any) -> tuple[CommandSegment, ...]:
    tables = c.array_of_tables(raw, "commands")
    if not tables:
        raise c.error("commands", "expected at least one segment")
    segments = []
    last_end = -math.inf
    for i, t in enumerate(tables):
        where = f"commands[{i}]"
        c.table(t, where, _SEGMENT)
        end_when = None
        if "end_when" in t:
            text = c.string(t["end_when"], f"{where}.end_when")
            try:
                end_when = parse_condition(text)
            except ValueError as exc:
                raise c.error(f"{where}.end_when", str(exc)) from None
        end_time = None
        if "end_time_s" in t:
            end_time = c.number(t["end_time_s"], f"{where}.end_time_s", 0.0, low_open=True)
            if end_time <= last_end:
                raise c.error(
                    f"{where}.end_time_s",
                    f"{end_time:g} s is not after an earlier segment's end_time_s "
                    f"{last_end:g} s: end times are absolute and must increase",
                )
            last_end = end_time
        is_last = i == len(tables) - 1
        if is_last and (end_when is not None or end_time is not None):
            key = "end_when" if end_when is not None else "end_time_s"
            raise c.error(
                f"{where}.{key}",
                "the last segment holds to the end of the scenario and cannot end; "
                "remove the end or add a segment after it",
            )
        if not is_last and end_when is None and end_time is None:
            raise c.error(
                where,
                f"segment has no end_when or end_time_s, so commands[{i + 1}:] are unreachable",
            )
        segments.append(
            CommandSegment(
                p_deg_s=c.number(t.get("p_deg_s", 0.0), f"{where}.p_deg_s", *_P_DEG_S),
                nz_g=c.number(t.get("nz_g", 1.0), f"{where}.nz_g", *_NZ_G),
                end_when=end_when,
                end_time_s=end_time,
                p_jitter_deg_s=c.number(
                    t.get("p_jitter_deg_s", 0.0), f"{where}.p_jitter_deg_s", 0.0, 100.0
                ),
                nz_jitter_g=c.number(t.get("nz_jitter_g", 0.0), f"{where}.nz_jitter_g", 0.0, 5.0),
            )
        )
    return tuple(segments)


def _random_commands(c: Checker, raw: Any, duration_s: float, dt_s: float) -> RandomCommands:
    w = "random_commands"
    t = c.table(raw, w, _RANDOM)
    lengths = {k: _segment_length(c, t[k], f"{w}.{k}", dt_s)
               for k in ("segment_s", "p_segment_s", "nz_segment_s") if k in t}  # fmt: skip
    both = "p_segment_s" in lengths and "nz_segment_s" in lengths
    if both and "segment_s" in lengths:
        raise c.error(
            f"{w}.segment_s",
            "not used when p_segment_s and nz_segment_s are both given (each command has "
            "its own length); remove one of the three",
        )
    if not both and "segment_s" not in lengths:
        raise c.error(f"{w}.segment_s", "missing required field (unless p_segment_s and "
                      "nz_segment_s are both given)")  # fmt: skip
    rc = RandomCommands(
        segment_s=lengths.get("segment_s"),
        p_deg_s=c.number_or_range(c.require(t, w, "p_deg_s"), f"{w}.p_deg_s", *_P_DEG_S),
        nz_g=c.number_or_range(c.require(t, w, "nz_g"), f"{w}.nz_g", *_NZ_G),
        p_zero_probability=c.number(
            t.get("p_zero_probability", 0.0), f"{w}.p_zero_probability", 0.0, 1.0
        ),
        nz_one_probability=c.number(
            t.get("nz_one_probability", 0.0), f"{w}.nz_one_probability", 0.0, 1.0
        ),
        p_segment_s=lengths.get("p_segment_s"),
        nz_segment_s=lengths.get("nz_segment_s"),
    )
    if rc.most_segments(duration_s) > MAX_RANDOM_SEGMENTS:
        short = min(lengths, key=lambda k: lengths[k].low)
        raise c.error(
            f"{w}.{short}",
            f"shortest segment {lengths[short].low:g} s would need up to "
            f"{rc.most_segments(duration_s):.3g} segments to cover duration_s {duration_s:g} s; "
            f"at most {MAX_RANDOM_SEGMENTS}",
        )
    return rc


def _segment_length(c: Checker, raw: Any, where: str, dt_s: float) -> Range:
    """A segment length (s): a number or ``[lo, hi]`` in 0 .. 3600, ``lo >= dt_s``."""
    length = c.number_or_range(raw, where, 0.0, 3600.0)
    if length.low < dt_s:
        raise c.error(where, f"shortest segment {length.low:g} s < dt_s {dt_s:g} s")
    return length


def _failure(c: Checker, raw: Mapping[str, Any], where: str) -> Failure:
    """One ``[[failures]]`` entry: its kind, then only the fields that kind takes
    (`FAILURE_FIELDS`)."""
    c.table(raw, where, _FAILURE)
    kind = c.choice(c.require(raw, where, "kind"), f"{where}.kind", FAILURE_KINDS)
    takes = FAILURE_FIELDS[kind]
    for key in raw:
        if key not in ("kind", "onset_s", *takes):
            raise c.error(f"{where}.{key}", f"not used for kind = '{kind}' (it takes: "
                          f"{', '.join(takes)})")  # fmt: skip
    onset_s = c.number(raw.get("onset_s", 0.0), f"{where}.onset_s", 0.0)
    if kind in SENSOR_FAILURE_KINDS:
        return _sensor_failure(c, raw, where, kind, onset_s)
    surface = c.choice(c.require(raw, where, "surface"), f"{where}.surface", SURFACES)
    if kind == "effectiveness":
        value = c.number(c.require(raw, where, "value"), f"{where}.value", 0.0, 2.0)
        return Failure(surface, kind, value, onset_s)
    if kind == "hard_over":
        limit = c.choice(c.require(raw, where, "limit"), f"{where}.limit", HARD_OVER_LIMITS)
        return Failure(surface, kind, None, onset_s, limit=limit)
    position = None
    if "position_deg" in raw:
        position = c.number(raw["position_deg"], f"{where}.position_deg", -30.0, 30.0)
    return Failure(surface, kind, None, onset_s, position)


def _sensor_failure(
    c: Checker, raw: Mapping[str, Any], where: str, kind: str, onset_s: float
) -> Failure:
    """A ``spike`` (``value``, ``samples``), ``sensor_bias`` (``value``) or ``sensor_delay``
    (``delay_s``, kept as the Failure's ``value``) on ``signal``."""
    signal = c.choice(c.require(raw, where, "signal"), f"{where}.signal", SENSED_SIGNALS)
    if kind == "sensor_delay":
        delay = c.number(
            c.require(raw, where, "delay_s"), f"{where}.delay_s", *SENSOR_DELAY_S_RANGE
        )
        return Failure(None, kind, delay, onset_s, signal=signal)
    value = c.number(c.require(raw, where, "value"), f"{where}.value", *SENSOR_VALUE_RANGE)
    if kind == "sensor_bias":
        return Failure(None, kind, value, onset_s, signal=signal)
    samples = raw.get("samples", 1)
    lo, hi = _SPIKE_SAMPLES
    if isinstance(samples, bool) or not isinstance(samples, int) or not lo <= samples <= hi:
        raise c.error(
            f"{where}.samples", f"expected an integer in [{lo}, {hi}], got {_show(samples)}"
        )
    return Failure(None, kind, value, onset_s, signal=signal, samples=samples)


def _turbulence(c: Checker, raw: Any) -> Turbulence:
    t = c.table(raw, "turbulence", _TURBULENCE)
    model = c.choice(t.get("model", "milspec"), "turbulence.model", TURBULENCE_MODELS)
    severity = c.choice(t.get("severity", "moderate"), "turbulence.severity", SEVERITIES)
    wind = c.number(
        t.get("wind_speed_20ft_kt", SEVERITY_WIND_20FT_KT[severity]),
        "turbulence.wind_speed_20ft_kt",
        0.0,
        100.0,
    )
    return Turbulence(model, severity, wind)


def _sensor_noise(c: Checker, raw: Any) -> SensorNoise:
    t = c.table(raw, "sensor_noise", NOISE_SIGNALS)
    return SensorNoise(**{k: c.number(v, f"sensor_noise.{k}", 0.0, 100.0) for k, v in t.items()})


def _limits(c: Checker, raw: Any) -> Limits:
    t = c.table(raw, "limits", _LIMITS)
    d = Limits()
    bounds = {"alpha_deg": 90.0, "beta_deg": 90.0, "nz_g": 20.0}
    values: dict[str, Any] = {}
    for name, bound in bounds.items():
        if name in t:
            values[name] = c.pair(t[name], f"limits.{name}", -bound, bound)
    if "mach" in t:
        values["mach"] = c.pair(t["mach"], "limits.mach", 0.0, 3.0)
    if "altitude_floor_ft" in t:
        values["altitude_floor_ft"] = c.number(
            t["altitude_floor_ft"], "limits.altitude_floor_ft", *_ALTITUDE_FT
        )
    return replace(d, **values)


def _members(
    c: Checker,
    raw: Any,
    initial_raw: Mapping[str, Any],
    limits: Limits,
    base: Scenario,
) -> tuple[Scenario, ...]:
    grid = c.table(raw, "grid", ("members",))
    tables = c.require(grid, "grid", "members")
    if not isinstance(tables, list) or not tables:
        raise c.error("grid.members", f"expected a non-empty array of tables, got {_show(tables)}")
    members: list[Scenario] = []
    seen: set[str] = set()
    for i, t in enumerate(tables):
        where = f"grid.members[{i}]"
        c.table(t, where, _INITIAL)
        merged = {**initial_raw, **t}
        for key in ("mach", "altitude_ft"):
            if key not in merged:
                raise c.error(f"{where}.{key}", "missing required field (not in [initial] either)")
            if isinstance(merged[key], list):
                raise c.error(f"{where}.{key}", "a grid member's value must be a number")
        initial = _initial(c, merged, where, limits)
        mid = member_id(base.id, initial.mach.low, initial.altitude_ft.low)
        if mid in seen:
            raise c.error(where, f"duplicate member id '{mid}'")
        seen.add(mid)
        members.append(
            replace(
                base,
                id=mid,
                description=(
                    f"{base.description} [member: Mach {initial.mach.low:g}, "
                    f"{initial.altitude_ft.low:g} ft]"
                ),
                initial=initial,
                grid_id=base.id,
            )
        )
    return tuple(members)

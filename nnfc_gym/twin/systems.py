"""The F/A-18's flight-control and engine systems, read from the systems XML, on arrays.

:class:`SurfaceActuators` is ``Systems/f18-fcs.xml``: per surface a JSBSim ``<actuator>``
(Tustin first-order lag, rate limit, position clip), the stuck-failure ``<switch>`` and the
effectiveness product; the actuator's input is the surface command plus the pilot's
normalized controls, which the twin (like the plant) leaves at zero, so the sum is the command
exactly. :class:`EngineSystem` is ``Systems/f18-engines.xml`` and ``Engines/F404-GE-400.xml``:
the power-lever actuator whose lag and rate limit are ``<switch>`` outputs, the
throttle-position table and the turbine's thrust tables (through the fused kernel) in
FGTurbine's steady law. Numbers come from the XML; a structure the twin does not model raises
``ValueError`` at load rather than being flown wrongly.

:func:`actuator_step` is JSBSim's ``FGActuator::Run`` (``Lag``, ``RateLimit``, ``Clip``, in
that order): the lag filter runs on the command, unaffected by the rate limiter after it.
Units: deg and deg/s for surfaces, normalized power-lever angle (0..1) for the engines.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from nnfc_gym.plant.model import turbine_thrust_lbf
from nnfc_gym.plant.paths import ENGINES_XML, SYSTEMS_DIR, TURBINE_XML
from nnfc_gym.twin.jit import njit
from nnfc_gym.twin.kernel import FusedFunctions, function_body

FCS_XML = SYSTEMS_DIR / "f18-fcs.xml"
SURFACE_KEYS = ("left-stab", "right-stab", "rudder", "aileron")
"""JSBSim names of the surfaces, in the order of :data:`nnfc_gym.plant.SURFACES`."""


@dataclass
class ActuatorState:
    """The memory of a batch of ``FGActuator`` s: previous lag input and output, previous
    rate-limiter output (all the actuator's units; any common shape)."""

    lag_in: np.ndarray
    lag_out: np.ndarray
    rate_out: np.ndarray

    @classmethod
    def settled(cls, value: np.ndarray) -> ActuatorState:
        """Settled at ``value`` (JSBSim's trim status: output = input)."""
        v = np.array(value, dtype=float)
        return cls(v.copy(), v.copy(), v.copy())


def _as_rows(x) -> np.ndarray:
    """``x`` as a 2-D float array (a view where it is one already): a scalar ``(1, 1)``,
    ``(N,)`` as ``(1, N)``."""
    x = np.asarray(x, dtype=float)
    return x.reshape(1, -1) if x.ndim < 2 else x


def actuator_step(cmd, s: ActuatorState, lag, rate, lo, hi, dt_s: float) -> np.ndarray:
    """One ``FGActuator`` frame: Tustin lag (``lag`` in 1/s), rate limit (units/s, both
    senses), clip to [lo, hi]. ``cmd`` and the state are ``(N,)`` or ``(rows, N)``; the
    parameters are scalars, ``(N,)``, ``(rows, 1)`` or ``(rows, N)``. Updates ``s`` in place;
    returns the output (:func:`actuator_rows`)."""
    cmd = np.asarray(cmd, dtype=float)
    out = np.empty(cmd.shape)
    actuator_rows(_as_rows(cmd), _as_rows(s.lag_in), _as_rows(s.lag_out), _as_rows(s.rate_out),
                  _as_rows(lag), _as_rows(rate), _as_rows(lo), _as_rows(hi), float(dt_s),
                  _as_rows(out))  # fmt: skip
    return out


@njit
def actuator_rows(cmd, lag_in, lag_out, rate_out, lag, rate, lo, hi, dt_s, out):
    """:func:`actuator_step` on ``(rows, N)`` arrays, parameters indexed as they broadcast
    (a dimension of 1 repeats)."""
    for r in range(cmd.shape[0]):
        for a in range(cmd.shape[1]):
            k = lag[r if lag.shape[0] > 1 else 0, a if lag.shape[1] > 1 else 0]
            rt = rate[r if rate.shape[0] > 1 else 0, a if rate.shape[1] > 1 else 0]
            denom = 2.0 + dt_s * k
            ca = dt_s * k / denom
            cb = (2.0 - dt_s * k) / denom
            c = cmd[r, a]
            y = ca * (c + lag_in[r, a]) + lag_out[r, a] * cb
            lag_in[r, a] = c
            lag_out[r, a] = y
            delta = y - rate_out[r, a]
            if delta > dt_s * rt:
                y = rate_out[r, a] + rt * dt_s
            if delta < dt_s * -rt:
                y = rate_out[r, a] + -rt * dt_s
            rate_out[r, a] = y
            y = max(y, lo[r if lo.shape[0] > 1 else 0, a if lo.shape[1] > 1 else 0])
            out[r, a] = min(y, hi[r if hi.shape[0] > 1 else 0, a if hi.shape[1] > 1 else 0])
    return out


def _number(el: ET.Element, tag: str) -> float:
    text = el.findtext(tag)
    if text is None:
        raise ValueError(f"<{el.tag} name={el.get('name')!r}> has no <{tag}>")
    return float(text)


def _clip(el: ET.Element) -> tuple[float, float]:
    c = el.find("clipto")
    return float(c.findtext("min")), float(c.findtext("max"))


class SurfaceActuators:
    """The four surface actuators of ``f18-fcs.xml`` (order :data:`SURFACE_KEYS`); attributes
    ``lag_rad_s``, ``rate_deg_s``, ``lo_deg``, ``hi_deg`` are ``(4, 1)`` arrays."""

    def __init__(self, fcs_xml: Path = FCS_XML):
        root = ET.parse(fcs_xml).getroot()
        acts = {a.findtext("input").strip(): a for a in root.iter("actuator")}
        totals = {}  # summer output -> its inputs (the pilot's command path adds in here)
        for sm in root.iter("summer"):
            out = sm.findtext("output")
            totals[(out or sm.get("name")).strip()] = [i.text.strip() for i in sm.findall("input")]
        switches = {s.get("name"): s for s in root.iter("switch")}
        rows = []
        for key in SURFACE_KEYS:
            cmd = f"fcs/{key}-cmd-deg"
            a = acts.get(cmd)
            if a is None:  # through a summer: cmd + pilot terms, zero as the plant leaves them
                a = next((acts[o] for o, ins in totals.items() if o in acts and cmd in ins), None)
            if a is None:
                raise ValueError(f"{fcs_xml}: no actuator driven by {cmd}")
            sw = switches.get(f"fcs/{key}-position")
            test = None if sw is None else sw.find("test")
            if test is None or test.get("value") != f"failures/{key}-stuck-deg":
                raise ValueError(f"{fcs_xml}: fcs/{key}-position is not the stuck switch")
            rows.append((_number(a, "lag"), _number(a, "rate_limit"), *_clip(a)))
        arr = np.array(rows)
        cols = (arr[:, k, None] for k in range(4))
        self.lag_rad_s, self.rate_deg_s, self.lo_deg, self.hi_deg = cols

    def step(
        self, cmd_deg, s: ActuatorState, stuck, stuck_deg, effectiveness, dt_s: float,
        bandwidth=None,
    ) -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
        """One frame for ``(4, N)`` commands: returns (positions, effective deflections),
        deg, after the stuck switch and the effectiveness product. ``bandwidth`` ``(4, N)``
        multiplies each actuator's lag (1/s)."""
        lag = self.lag_rad_s if bandwidth is None else self.lag_rad_s * bandwidth
        out = actuator_step(cmd_deg, s, lag, self.rate_deg_s, self.lo_deg, self.hi_deg, dt_s)
        pos = np.where(stuck, stuck_deg, out)
        return pos, pos * effectiveness


def _switch(el: ET.Element) -> tuple[float, list[tuple[float, list[tuple[str, str, float]]]]]:
    """(default, [(value, [(property, op, number)])]) of a numeric AND-logic ``<switch>``."""
    default = float(el.find("default").get("value"))
    tests = []
    for t in el.findall("test"):
        if t.get("logic", "AND") != "AND":
            raise ValueError(f"switch {el.get('name')}: only AND logic is modelled")
        conds = []
        for line in t.text.strip().splitlines():
            prop, op, num = line.split()
            conds.append((prop, op, float(num)))
        tests.append((float(t.get("value")), conds))
    return default, tests


_OPS = {"LE": np.less_equal, "LT": np.less, "GE": np.greater_equal, "GT": np.greater}


def switch_value(spec, inputs: dict[str, np.ndarray]) -> np.ndarray:
    """A parsed :func:`_switch` on arrays: the first test that passes gives the value."""
    default, tests = spec
    out = None
    for value, conds in reversed(tests):
        ok = np.logical_and.reduce([_OPS[op](inputs[p], num) for p, op, num in conds])
        out = np.where(ok, value, default if out is None else out)
    return np.full_like(next(iter(inputs.values())), default) if out is None else out


def _turbine_number(root: ET.Element, tag: str) -> float:
    text = root.findtext(tag)
    if text is None:
        raise ValueError(f"turbine {root.get('name')!r} has no <{tag}>")
    return float(text)


def _channel_text(ch: ET.Element, i: int) -> str:
    """A channel's XML with engine ``i``'s index written as 0 and no whitespace."""
    text = ET.tostring(ch, encoding="unicode").replace(f"[{i}]", "[0]")
    return "".join(text.replace(f"engine {i}", "engine 0").split()).split("</channel>")[0]


class EngineSystem:
    """The engines: power levers of ``Systems/f18-engines.xml`` and JSBSim turbines
    (``FGTurbine``, augmethod 2) of ``Engines/F404-GE-400.xml``.

    Every engine's channel must be engine 0's with its index changed (the plant commands
    all power levers alike), so one power-lever state per aircraft stands for all of them.
    ``step(throttle_cmd, state, mach, altitude_ft, dt_s)`` advances the power-lever actuator
    (rate limit and lag from the switches, evaluated on the previous lever position, as
    JSBSim's channel order does) and returns (pla_norm, thrust of one engine lbf);
    :meth:`thrust_lbf` is the turbine alone. The turbine sees the current frame's Mach and
    altitude (``FGPropulsion`` runs after ``FGAuxiliary``)."""

    def __init__(
        self, engines_xml: Path = ENGINES_XML, turbine_xml: Path = TURBINE_XML,
        n_engines: int = 2,
    ):  # fmt: skip
        root = ET.parse(engines_xml).getroot()
        channels = {c.get("name"): c for c in root.iter("channel")}
        ch0 = channels.get("engine 0")
        if ch0 is None:
            raise ValueError(f"{engines_xml}: no channel 'engine 0'")
        ref = _channel_text(ch0, 0)
        for i in range(1, n_engines):
            ch = channels.get(f"engine {i}")
            if ch is None or _channel_text(ch, i) != ref:
                raise ValueError(f"{engines_xml}: channel 'engine {i}' is not engine 0's")
        self.n_engines = n_engines
        sw = {s.get("name"): s for s in ch0.iter("switch")}
        act = ch0.find("actuator")
        self.input = act.findtext("input").strip()
        self.output = act.findtext("output").strip()
        self.rate_switch = _switch(sw[act.findtext("rate_limit").strip()])
        self.lag_switch = _switch(sw[act.findtext("lag").strip()])
        self.lo, self.hi = _clip(act)
        tp = [f for f in ch0.iter("fcs_function")
              if f.findtext("output", "").strip() == "fcs/throttle-pos-norm[0]"]  # fmt: skip
        if len(tp) != 1:
            raise ValueError(f"{engines_xml}: one fcs_function must set fcs/throttle-pos-norm[0]")
        turbine = self._load_turbine(turbine_xml)
        # the throttle position and the turbine's tables: one kernel, one pass per aircraft
        self.kernel = FusedFunctions({"tp": [function_body(tp[0].find("function"))], **turbine})

    def _load_turbine(self, turbine_xml: Path) -> dict[str, list[ET.Element]]:
        """Read the turbine's ratings and spool numbers; returns its thrust functions."""
        tur = ET.parse(turbine_xml).getroot()
        for tag, want in (("augmented", 1), ("augmethod", 2), ("injected", 0)):
            if int(_turbine_number(tur, tag)) != want:
                raise ValueError(f"{turbine_xml}: <{tag}> must be {want} for nnfc_gym.twin")
        self.mil_rating_lbf = _turbine_number(tur, "milthrust")
        self.max_rating_lbf = _turbine_number(tur, "maxthrust")
        self.idle_n2 = _turbine_number(tur, "idlen2")
        self.n2_span = _turbine_number(tur, "maxn2") - self.idle_n2
        fns = {f.get("name"): f for f in tur.findall("function")}
        names = ("IdleThrust", "MilThrust", "AugThrust")
        if not all(k in fns for k in names):
            raise ValueError(f"{turbine_xml}: functions {names} expected")
        return {k: [function_body(fns[k])] for k in names}

    def thrust_lbf(self, pla_norm, mach, altitude_ft) -> np.ndarray:
        """Thrust of one engine (lbf) at power-lever positions ``pla_norm`` (0..1), Mach and
        altitude (ft): ``FGTurbine::Run`` with its N2 spool settled at its target (the
        throttle position split into dry and afterburner as FGTurbine splits it, N2 and
        N2norm in its arithmetic), the steady law :func:`turbine_thrust_lbf`.
        ``tests/test_twin.py`` shows JSBSim's spool at its target over throttle steps."""
        inputs = {self.output: pla_norm, "velocities/mach": mach, "position/h-sl-ft": altitude_ft}
        tp, idle, mil, aug_t = self.kernel.evaluate(inputs, len(pla_norm))
        aug = np.maximum(tp - 1.0, 0.0)  # FGTurbine: AugmentCmd = ThrottlePos - 1 above 1
        n2 = self.idle_n2 + (tp - aug) * self.n2_span
        n2norm = (n2 - self.idle_n2) / self.n2_span
        return turbine_thrust_lbf(
            idle, mil, aug_t, n2norm, aug, self.mil_rating_lbf, self.max_rating_lbf
        )

    def step(self, throttle_cmd, s: ActuatorState, mach, altitude_ft, dt_s: float):
        """One frame: (pla_norm, thrust of one engine lbf), ``s`` updated in place."""
        lever = np.minimum(np.maximum(s.rate_out, self.lo), self.hi)  # np.clip, unwrapped
        inputs = {self.output: lever, self.input: throttle_cmd}
        rate = switch_value(self.rate_switch, inputs)
        lag = switch_value(self.lag_switch, inputs)
        pla = actuator_step(throttle_cmd, s, lag, rate, self.lo, self.hi, dt_s)
        return pla, self.thrust_lbf(pla, mach, altitude_ft)

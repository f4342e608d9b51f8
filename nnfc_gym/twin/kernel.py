"""The XML's function trees compiled into one fused kernel over a batch of aircraft.

:class:`FusedFunctions` reads JSBSim ``<function>`` elements (the subset
:mod:`nnfc_gym.plant.xmlfunc` supports: ``product``, ``sum``, ``property``, ``value``,
``table`` of one or two variables) and rewrites every function as a sum of *monomials*,
``coefficient x signal x ... x table x ...``, then compiles them to data
(:class:`KernelData`: breakpoints, per-cell table coefficients, index arrays). One static
numba function, :func:`evaluate_kernel`, evaluates any such data aircraft by aircraft:

- each distinct breakpoint grid (a variable and its breakpoints) is located once per
  aircraft and shared by every table on it, by a uniform-grid lookup where the breakpoints are
  multiples of one step (every aerodynamic grid of this aircraft: an index is a multiply and
  a table read, not a search), by binary search otherwise (the engine's power-lever
  breakpoints);
- the tables on one grid (or one pair of grids) keep their per-interval (per-cell)
  coefficients side by side, so an aircraft reads one contiguous run per group;
- the monomials are products of those columns, summed per output; a signal every monomial of
  an output shares (the dynamic pressure of every aerodynamic coefficient) is taken out and
  multiplies the output's sum once.

Nothing is hand-copied and no source is generated: the numbers come from the XML at
construction, so a regenerated aircraft file is picked up as it is, and the compiled function
is cached on disk (:mod:`nnfc_gym.twin.jit`). Interpolation is JSBSim's ``FGTable`` (linear,
clamped at the ends), the arithmetic of :func:`nnfc_gym.plant.xmlfunc.interp2`;
``tests/test_twin.py`` holds the kernel to :class:`nnfc_gym.plant.F18Model` within 1e-9
relative.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, fields
from math import gcd

import numpy as np

from nnfc_gym.plant.xmlfunc import parse_table
from nnfc_gym.twin.jit import njit

Monomial = tuple[float, tuple[str, ...], tuple[object, ...]]
"""(coefficient, signal names, tables) of one product term."""


def expand(el: ET.Element, constants: Mapping[str, float], inline: Mapping[str, ET.Element]):
    """A function-body element as a list of monomials (sum of products, expanded).

    ``constants`` fold into the coefficient (``metrics/Sw-sqft`` ...); a property in
    ``inline`` is replaced by its own function body (an ``fcs_function`` of the same file)."""
    tag = el.tag
    if tag == "value":
        return [(float(el.text), (), ())]
    if tag == "property":
        name = el.text.strip()
        if name in constants:
            return [(float(constants[name]), (), ())]
        if name in inline:
            return expand(inline[name], constants, inline)
        return [(1.0, (name,), ())]
    if tag == "table":
        return [(1.0, (), (parse_table(el),))]
    if tag == "sum":
        return [m for child in el for m in expand(child, constants, inline)]
    if tag == "product":
        out: list[Monomial] = [(1.0, (), ())]
        for child in el:
            terms = expand(child, constants, inline)
            out = [(c1 * c2, s1 + s2, t1 + t2) for c1, s1, t1 in out for c2, s2, t2 in terms]
        return out
    raise ValueError(f"JSBSim function element <{tag}> is not supported by nnfc_gym.twin")


def function_body(el: ET.Element) -> ET.Element:
    """The single body element of a ``<function>``."""
    body = [c for c in el if c.tag != "description"]
    if len(body) != 1:
        raise ValueError(f"function {el.get('name')!r}: expected one body element")
    return body[0]


def _factor_common_signals(monos: list[tuple[int, Monomial]], n_outputs: int):
    """Take out of each output the signals every one of its monomials multiplies by (with
    multiplicity; ``aero/qbar-psf`` of every aerodynamic coefficient): returns the reduced
    monomials and, per output, the signals the output's sum is multiplied by afterwards."""
    common: list[list[str]] = []
    for k in range(n_outputs):
        sigs = [list(s) for j, (_, s, _) in monos if j == k]
        shared = list(sigs[0]) if sigs else []
        for s in sigs[1:]:
            rest, keep = list(s), []
            for c in shared:
                if c in rest:
                    rest.remove(c)
                    keep.append(c)
            shared = keep
        common.append(shared)
    out = []
    for k, (c, sigs, tables) in monos:
        rest = list(sigs)
        for s in common[k]:
            rest.remove(s)
        out.append((k, (c, tuple(rest), tables)))
    return out, common


def _grid_key(var: str, x: np.ndarray) -> tuple[str, tuple[float, ...]]:
    return var, tuple(float(v) for v in x)


@dataclass(frozen=True)
class UniformGrid:
    """Breakpoints ``x`` of one table variable, located by a uniform lookup.

    All breakpoints are multiples of ``step`` from ``x[0]``; ``cell_interval[k]`` is the
    breakpoint interval holding uniform cell ``k``. ``locate`` returns the interval index and
    the fraction through it for a batch, clamped at the ends as ``FGTable``."""

    var: str
    x: np.ndarray
    step: float
    cell_interval: np.ndarray | None
    inv_dx: np.ndarray

    @classmethod
    def build(cls, var: str, x: np.ndarray, max_cells: int = 4096) -> UniformGrid:
        """The grid of breakpoints ``x``; without a common step of at most ``max_cells``
        cells (``cell_interval`` None) it is located by binary search instead."""
        x = np.asarray(x, dtype=float)
        if len(x) < 2 or np.any(np.diff(x) <= 0):
            raise ValueError(f"breakpoints of {var} must increase: {x}")
        span = x - x[0]
        for digits in range(0, 7):
            ints = np.round(span * 10**digits)
            if np.all(np.abs(ints / 10**digits - span) <= 1e-12 * max(1.0, abs(x[-1]))):
                g = 0
                for v in ints.astype(np.int64):
                    g = gcd(g, int(v))
                n_cells = int(ints[-1]) // g
                if n_cells <= max_cells:
                    edges = (ints // g).astype(np.int64)
                    cells = np.searchsorted(edges, np.arange(n_cells), side="right") - 1
                    step = g / 10**digits
                    return cls(var, x, step, cells.astype(np.int64), 1.0 / np.diff(x))
        return cls(var, x, 0.0, None, 1.0 / np.diff(x))

    @property
    def uniform(self) -> bool:
        """Whether the grid is located by a uniform lookup (else by binary search)."""
        return self.cell_interval is not None

    def locate(self, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(interval index, fraction through it) of a batch, clamped at the ends
        (:func:`locate_one` per value)."""
        v = np.ascontiguousarray(v, dtype=float)
        cells = self.cell_interval if self.uniform else np.zeros(1, dtype=np.int64)
        inv_step = 1.0 / self.step if self.uniform else 0.0
        return _locate_batch(v, self.x, self.inv_dx, inv_step, cells)


@njit(inline=True)
def locate_one(v, g, grid_x, grid_n, grid_inv_dx, grid_inv_step, grid_cells, grid_ncells):
    """(interval, fraction) of one value on the breakpoints ``grid_x[g, :grid_n[g]]``,
    clamped at the ends as ``FGTable``: a uniform lookup when ``grid_inv_step[g]`` > 0 (one
    over the step; cell ``k`` of ``grid_cells[g]`` is the interval holding it), a binary
    search otherwise. NaN gives interval 0 and a NaN fraction."""
    n = grid_n[g]
    x0, x1 = grid_x[g, 0], grid_x[g, n - 1]
    vc = v
    if vc < x0:
        vc = x0
    elif vc > x1:
        vc = x1
    inv_step = grid_inv_step[g]
    if inv_step > 0.0:
        t = (vc - x0) * inv_step
        k = int(t) if t >= 0.0 else 0  # NaN: cell 0
        if k > grid_ncells[g] - 1:
            k = grid_ncells[g] - 1
        i = grid_cells[g, k]
    else:  # searchsorted(x, vc, side="right") - 1, clipped to [0, n - 2]
        lo, hi = 0, n
        while lo < hi:
            mid = (lo + hi) // 2
            if grid_x[g, mid] <= vc:
                lo = mid + 1
            else:
                hi = mid
        i = min(max(lo - 1, 0), n - 2)
    return i, (vc - grid_x[g, i]) * grid_inv_dx[g, i]


@njit
def _locate_batch(v, x, inv_dx, inv_step, cells):
    i = np.empty(v.shape[0], dtype=np.int64)
    fr = np.empty(v.shape[0])
    gx, gn, gd = x.reshape(1, -1), np.array([x.shape[0]]), inv_dx.reshape(1, -1)
    gs, gc, gnc = np.array([inv_step]), cells.reshape(1, -1), np.array([cells.shape[0]])
    for a in range(v.shape[0]):
        i[a], fr[a] = locate_one(v[a], 0, gx, gn, gd, gs, gc, gnc)
    return i, fr


@dataclass(frozen=True)
class KernelData:
    """A :class:`FusedFunctions` compiled to arrays for :func:`evaluate_kernel`.

    Grids ``g``: ``grid_input[g]`` (row of the inputs), breakpoints ``grid_x[g, :grid_n[g]]``,
    ``grid_inv_dx``, ``grid_inv_step`` (one over the uniform step; 0: binary search),
    ``grid_cells[g, :grid_ncells[g]]``. Table groups ``b`` (the tables on one grid or one pair
    of grids; columns from ``group_col0[b]`` of the column vector, after the signals): row
    grid ``group_row``, column grid ``group_colgrid`` (-1: one variable), ``group_size``
    tables, ``group_cells`` cells per row; from ``group_offset[b]`` in ``coefficients`` each
    cell holds its tables' interpolation coefficients side by side (1-D: d0, d1 - d0; 2-D:
    d00, dr, dc, drc), so one aircraft reads one contiguous run per group. Monomials of output
    ``k``: ``mono_ptr[k]`` to ``mono_ptr[k+1]``, each ``mono_coef`` times its columns
    ``mono_cols[m]`` (``mono_width[m]`` of them, padded with the ones column). Output ``k`` is
    then multiplied by the columns ``common_cols[common_ptr[k]:common_ptr[k+1]]``."""

    n_signals: int
    grid_input: np.ndarray
    grid_x: np.ndarray
    grid_n: np.ndarray
    grid_inv_dx: np.ndarray
    grid_inv_step: np.ndarray
    grid_cells: np.ndarray
    grid_ncells: np.ndarray
    group_row: np.ndarray
    group_colgrid: np.ndarray
    group_size: np.ndarray
    group_cells: np.ndarray
    group_offset: np.ndarray
    group_col0: np.ndarray
    coefficients: np.ndarray
    mono_coef: np.ndarray
    mono_ptr: np.ndarray
    mono_width: np.ndarray
    mono_cols: np.ndarray
    common_ptr: np.ndarray
    common_cols: np.ndarray

    def arrays(self) -> tuple:
        """The fields in order, as :func:`evaluate_kernel` takes them after ``inputs``."""
        return tuple(getattr(self, f.name) for f in fields(self))


class FusedFunctions:
    """A set of named outputs, each a sum of JSBSim functions, evaluated as one kernel.

    ``outputs`` maps an output name to the function-body elements summed into it. Inputs
    to :meth:`evaluate` are a mapping from each name in :attr:`inputs` to a batch array
    (shape ``(N,)``); the result is ``(len(outputs), N)`` in the order of ``outputs``.
    :attr:`data` is the compiled form (:class:`KernelData`) for :func:`evaluate_kernel`, whose
    ``inputs`` rows are in the order of :attr:`inputs`."""

    def __init__(
        self,
        outputs: Mapping[str, Sequence[ET.Element]],
        constants: Mapping[str, float] | None = None,
        inline: Mapping[str, ET.Element] | None = None,
    ):
        constants = dict(constants or {})
        inline = dict(inline or {})
        self.output_names = tuple(outputs)
        monos: list[tuple[int, Monomial]] = []
        for k, name in enumerate(self.output_names):
            for body in outputs[name]:
                monos.extend((k, m) for m in expand(body, constants, inline))
        monos, common = _factor_common_signals(monos, len(self.output_names))
        monos.sort(key=lambda m: m[0])  # by output (stable: each output's order kept)
        self.n_monomials = len(monos)
        self.data = self._compile(monos, common)
        self._args = self.data.arrays()

    def _compile(self, monos: list[tuple[int, Monomial]], common) -> KernelData:
        signals: dict[str, int] = {}
        for c in (c for cs in common for c in cs):
            signals.setdefault(c, len(signals))
        grids: dict[tuple, UniformGrid] = {}
        groups: dict[tuple, dict[int, object]] = {}  # (row key, col key or None) -> tables
        for _, (_, sigs, tabs) in monos:
            for s in sigs:
                signals.setdefault(s, len(signals))
            for t in tabs:
                keys = [None if v is None else _grid_key(v, x)
                        for v, x in ((t.row_var, t.rows), (t.col_var, t.cols))]  # fmt: skip
                for key, var, x in zip(keys, (t.row_var, t.col_var), (t.rows, t.cols),
                                       strict=True):  # fmt: skip
                    if key is not None and key not in grids:
                        grids[key] = UniformGrid.build(var, x)
                groups.setdefault(tuple(keys), {})[id(t)] = t
        self.signals = tuple(signals)
        self._grids = tuple(grids.values())
        names = dict(signals)
        for g in self._grids:
            names.setdefault(g.var, len(names))
        self.inputs = tuple(names)
        n_sig = len(self.signals)
        column = {}  # id(table) -> column
        for tabs in groups.values():
            for tid in tabs:
                column[tid] = n_sig + len(column)
        width = max((len(s) + len(t) for _, (_, s, t) in monos), default=1) or 1
        cols = np.full((len(monos), width), n_sig + len(column), dtype=np.int64)  # ones
        for m, (_, (_, sigs, tabs)) in enumerate(monos):
            row = [signals[s] for s in sigs] + [column[id(t)] for t in tabs]
            cols[m, : len(row)] = row
        common_cols = [signals[c] for cs in common for c in cs]
        common_ptr = np.cumsum([0] + [len(cs) for cs in common])
        return KernelData(
            n_sig, *_grid_arrays(self._grids, self.inputs),
            *_group_arrays(groups, {k: i for i, k in enumerate(grids)}, n_sig),
            np.array([c for _, (c, _, _) in monos], dtype=float),
            np.searchsorted([k for k, _ in monos], np.arange(len(common) + 1)).astype(np.int64),
            np.array([len(s) + len(t) for _, (_, s, t) in monos], dtype=np.int64),
            cols, common_ptr.astype(np.int64), np.array(common_cols, dtype=np.int64),
        )  # fmt: skip

    def evaluate(self, inputs: Mapping[str, np.ndarray], n: int) -> np.ndarray:
        """The outputs ``(len(output_names), N)`` at a batch of ``n`` inputs."""
        x = np.empty((len(self.inputs), n))
        for i, s in enumerate(self.inputs):
            x[i] = inputs[s]
        out = np.empty((len(self.output_names), n))
        evaluate_kernel(x, out, *self._args)
        return out


def _grid_arrays(grids: Sequence[UniformGrid], inputs: Sequence[str]) -> tuple:
    """The grid fields of :class:`KernelData` (breakpoints padded to the longest grid)."""
    nx = max((len(g.x) for g in grids), default=2)
    nc = max((len(g.cell_interval) for g in grids if g.uniform), default=1)
    x = np.zeros((len(grids), nx))
    inv_dx = np.zeros((len(grids), nx - 1))
    cells = np.zeros((len(grids), nc), dtype=np.int64)
    for k, g in enumerate(grids):
        x[k, : len(g.x)] = g.x
        inv_dx[k, : len(g.x) - 1] = g.inv_dx
        if g.uniform:
            cells[k, : len(g.cell_interval)] = g.cell_interval
    i64 = np.int64
    return (
        np.array([inputs.index(g.var) for g in grids], dtype=i64), x,
        np.array([len(g.x) for g in grids], dtype=i64), inv_dx,
        np.array([1.0 / g.step if g.uniform else 0.0 for g in grids]), cells,
        np.array([len(g.cell_interval) if g.uniform else 1 for g in grids], dtype=i64),
    )  # fmt: skip


def _group_arrays(groups: Mapping[tuple, Mapping], gindex: Mapping[tuple, int], col0: int):
    """The group fields of :class:`KernelData`: per-cell interpolation coefficients of a
    group's tables, side by side."""
    rows, cgrids, sizes, ncells, offsets, firsts, blocks = [], [], [], [], [], [], []
    offset = 0
    for (rk, ck), tabs in groups.items():
        d = np.stack([np.asarray(t.data, dtype=float) for t in tabs.values()])  # (K, ...)
        if ck is None:
            coef = [d[:, :-1], d[:, 1:] - d[:, :-1]]  # (K, intervals) each
            ncells.append(0)
        else:
            d00, d01, d10, d11 = d[:, :-1, :-1], d[:, :-1, 1:], d[:, 1:, :-1], d[:, 1:, 1:]
            coef = [c.reshape(len(tabs), -1) for c in (d00, d10 - d00, d01 - d00,
                                                       d11 - d10 - d01 + d00)]  # fmt: skip
            ncells.append(d.shape[2] - 1)
        block = np.stack(coef, axis=-1).transpose(1, 0, 2)  # (cells, K, coefficients)
        rows.append(gindex[rk])
        cgrids.append(-1 if ck is None else gindex[ck])
        sizes.append(len(tabs))
        offsets.append(offset)
        firsts.append(col0)
        blocks.append(block.ravel())
        offset += block.size
        col0 += len(tabs)
    i64 = np.int64
    flat = np.concatenate(blocks) if blocks else np.zeros(0)
    return (*(np.array(a, dtype=i64) for a in (rows, cgrids, sizes, ncells, offsets, firsts)),
            flat)  # fmt: skip


@njit(inline=True)
def interpolate_groups(
    v,
    gi,
    gf,
    group_row,
    group_colgrid,
    group_size,
    group_cells,
    group_offset,
    group_col0,
    coefficients,
):
    """Every table of one aircraft into its column of ``v``, group by group (linear or
    bilinear from the per-cell coefficients) at the grid locations ``gi``, ``gf``."""  # fmt: skip
    for b in range(group_row.shape[0]):
        i, fr, c, k = gi[group_row[b]], gf[group_row[b]], group_col0[b], group_size[b]
        if group_colgrid[b] < 0:
            o = group_offset[b] + 2 * k * i
            for t in range(k):
                v[c + t] = coefficients[o] + fr * coefficients[o + 1]
                o += 2
        else:
            j, fc = gi[group_colgrid[b]], gf[group_colgrid[b]]
            o = group_offset[b] + 4 * k * (i * group_cells[b] + j)
            frc = fr * fc
            for t in range(k):
                v[c + t] = (coefficients[o] + fr * coefficients[o + 1]
                            + fc * coefficients[o + 2] + frc * coefficients[o + 3])  # fmt: skip
                o += 4


@njit(inline=True)
def sum_monomials(v, k, mono_coef, mono_ptr, mono_cols, common_ptr, common_cols):
    """Output ``k`` of one aircraft from its columns ``v``: the sum of its monomials (each
    padded to one width with the ones column), times its common factors."""
    total = 0.0
    for m in range(mono_ptr[k], mono_ptr[k + 1]):
        p = mono_coef[m]
        for w in range(mono_cols.shape[1]):
            p *= v[mono_cols[m, w]]
        total += p
    for c in range(common_ptr[k], common_ptr[k + 1]):
        total *= v[common_cols[c]]
    return total


@njit
def evaluate_kernel(inputs, out, n_signals, grid_input, grid_x, grid_n, grid_inv_dx,
                    grid_inv_step, grid_cells, grid_ncells, group_row, group_colgrid, group_size,
                    group_cells, group_offset, group_col0, coefficients, mono_coef, mono_ptr,
                    mono_width, mono_cols, common_ptr, common_cols):  # fmt: skip
    """The outputs ``out`` ``(n_outputs, N)`` of a :class:`KernelData` (its fields in order
    after ``out``) at ``inputs`` ``(n_inputs, N)``, aircraft by aircraft: locate every grid
    once (:func:`locate_one`), interpolate every group's tables
    (:func:`interpolate_groups`), sum each output's monomials (:func:`sum_monomials`)."""
    ncol = mono_cols.max() + 1
    gi = np.empty(grid_input.shape[0], dtype=np.int64)
    gf = np.empty(grid_input.shape[0])
    v = np.empty(max(ncol, n_signals))
    v[ncol - 1] = 1.0  # the ones column pads the narrower monomials
    for a in range(inputs.shape[1]):
        for g in range(grid_input.shape[0]):
            gi[g], gf[g] = locate_one(inputs[grid_input[g], a], g, grid_x, grid_n, grid_inv_dx,
                                      grid_inv_step, grid_cells, grid_ncells)  # fmt: skip
        for s in range(n_signals):
            v[s] = inputs[s, a]
        interpolate_groups(v, gi, gf, group_row, group_colgrid, group_size, group_cells,
                           group_offset, group_col0, coefficients)  # fmt: skip
        for k in range(out.shape[0]):
            out[k, a] = sum_monomials(v, k, mono_coef, mono_ptr, mono_cols, common_ptr,
                                      common_cols)  # fmt: skip

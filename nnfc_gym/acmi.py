"""Tacview ACMI 2.2 text flight tracks (https://www.tacview.net/documentation/acmi/).

One aircraft per file. The file is written whole: to a temporary file in the same folder, then
moved over ``path`` with ``os.replace``, so a reader never sees a half-written track.

Format written::

    FileType=text/acmi/tacview
    FileVersion=2.2
    0,ReferenceTime=2000-01-01T00:00:00Z
    0,Title=...
    #0
    1,T=lon|lat|alt_m|roll|pitch|yaw,Name=F/A-18,Type=Air+FixedWing[,AOA=..,...]
    #0.0058
    1,T=lon|lat|alt_m|roll|pitch|yaw[,AOA=..,...]
    ...

Longitude and latitude in degrees, altitude in **metres** above mean sea level (the inputs are
in feet), roll, pitch and yaw (true heading) in degrees. Frame times are seconds after
``ReferenceTime``.
"""

from __future__ import annotations

import math
import os
import tempfile
from collections.abc import Mapping
from pathlib import Path

import numpy as np

__all__ = ["FT_TO_M", "read_acmi", "write_acmi"]

FT_TO_M = 0.3048
_OBJECT_ID = "1"


def _escape(text: str) -> str:
    """ACMI text values: commas are escaped with a backslash, newlines are not allowed."""
    return str(text).replace("\\", "\\\\").replace(",", "\\,").replace("\n", " ")


def write_acmi(
    path: str | os.PathLike[str],
    t_s,
    lat_deg,
    lon_deg,
    alt_ft,
    roll_deg,
    pitch_deg,
    yaw_deg,
    name: str = "F/A-18",
    *,
    title: str | None = None,
    reference_time: str = "2000-01-01T00:00:00Z",
    properties: Mapping[str, object] | None = None,
    decimals: int = 7,
) -> Path:
    """Write one aircraft's track to ``path`` (atomically) and return the path.

    ``t_s`` (s, increasing), ``lat_deg``, ``lon_deg`` (deg), ``alt_ft`` (ft MSL), ``roll_deg``,
    ``pitch_deg``, ``yaw_deg`` (deg) are equal-length 1-D arrays. ``properties`` adds numeric
    per-frame object properties Tacview knows, e.g. ``{"AOA": alpha_deg, "Mach": mach,
    "TAS": tas_m_s}``. Samples with a non-finite value are skipped (a diverged simulation's last
    state cannot be drawn).
    """
    cols = [np.asarray(a, dtype=float).reshape(-1) for a in (t_s, lon_deg, lat_deg, alt_ft)]
    cols += [np.asarray(a, dtype=float).reshape(-1) for a in (roll_deg, pitch_deg, yaw_deg)]
    props = {k: np.asarray(v, dtype=float).reshape(-1) for k, v in (properties or {}).items()}
    n = cols[0].size
    for arr in [*cols, *props.values()]:
        if arr.size != n:
            raise ValueError(f"all ACMI columns must have {n} samples, got one with {arr.size}")
    cols[3] = cols[3] * FT_TO_M
    data = np.column_stack(cols) if n else np.zeros((0, 7))
    pdata = np.column_stack(list(props.values())) if props else np.zeros((n, 0))
    ok = np.isfinite(data).all(axis=1) & np.isfinite(pdata).all(axis=1)
    pnames = list(props)

    lines = [
        "FileType=text/acmi/tacview",
        "FileVersion=2.2",
        f"0,ReferenceTime={reference_time}",
    ]
    if title:
        lines.append(f"0,Title={_escape(title)}")
    first = True
    pos = f"{{:.{decimals}f}}"
    for row, prow, good in zip(data.tolist(), pdata.tolist(), ok.tolist(), strict=True):
        if not good:
            continue
        t, lon, lat, alt, roll, pitch, yaw = row
        lines.append("#" + f"{t:.6f}".rstrip("0").rstrip("."))
        tx = f"T={pos.format(lon)}|{pos.format(lat)}|{alt:.2f}|{roll:.2f}|{pitch:.2f}|{yaw:.2f}"
        extra = "".join(f",{k}={v:.4g}" for k, v in zip(pnames, prow, strict=True))
        if first:
            lines.append(f"{_OBJECT_ID},{tx},Name={_escape(name)},Type=Air+FixedWing{extra}")
            first = False
        else:
            lines.append(f"{_OBJECT_ID},{tx}{extra}")
    text = "\n".join(lines) + "\n"

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as fh:
            fh.write(text)
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise
    return path


def read_acmi(path: str | os.PathLike[str]) -> dict:
    """Parse a file written by :func:`write_acmi` (one object; the subset of ACMI 2.2 written
    here) back into arrays: ``header`` (dict of global properties), ``name``, ``type``,
    ``t_s``, ``lon_deg``, ``lat_deg``, ``alt_m``, ``roll_deg``, ``pitch_deg``, ``yaw_deg`` and
    ``properties`` (dict of arrays). For tests and quick inspection, not a general reader."""
    text = Path(path).read_text(encoding="utf-8")
    lines = text.splitlines()
    if lines[:2] != ["FileType=text/acmi/tacview", "FileVersion=2.2"]:
        raise ValueError(f"{path}: not an ACMI 2.2 text file (header {lines[:2]!r})")
    header: dict[str, str] = {}
    out: dict[str, list[float]] = {
        k: [] for k in ("t_s", "lon_deg", "lat_deg", "alt_m", "roll_deg", "pitch_deg", "yaw_deg")
    }
    props: dict[str, list[float]] = {}
    name = kind = None
    t = math.nan
    for line in lines[2:]:
        if not line:
            continue
        if line.startswith("#"):
            t = float(line[1:])
            continue
        obj, _, rest = line.partition(",")
        fields = _split(rest)
        if obj == "0":
            for f in fields:
                k, _, v = f.partition("=")
                header[k] = v
            continue
        for f in fields:
            k, _, v = f.partition("=")
            if k == "T":
                vals = [float(x) for x in v.split("|")]
                out["t_s"].append(t)
                for key, val in zip(list(out)[1:], vals, strict=True):
                    out[key].append(val)
            elif k == "Name":
                name = v
            elif k == "Type":
                kind = v
            else:
                props.setdefault(k, []).append(float(v))
    result: dict = {k: np.array(v) for k, v in out.items()}
    result.update(header=header, name=name, type=kind)
    result["properties"] = {k: np.array(v) for k, v in props.items()}
    return result


def _split(rest: str) -> list[str]:
    """Split on commas not escaped with a backslash, unescaping."""
    fields, cur, i = [], [], 0
    while i < len(rest):
        ch = rest[i]
        if ch == "\\" and i + 1 < len(rest):
            cur.append(rest[i + 1])
            i += 2
            continue
        if ch == ",":
            fields.append("".join(cur))
            cur = []
        else:
            cur.append(ch)
        i += 1
    fields.append("".join(cur))
    return fields

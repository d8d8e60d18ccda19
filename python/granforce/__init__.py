"""granforce from Python: the C++ library's force fields, analyses, fits, generators and DEM.

Every function runs the same library calls as its ``granforce`` subcommand, with the CLI's options
as keyword arguments (``--r-min`` is ``r_min=``) and the same defaults, so it gives the CLI's
numbers on the same input. Summaries are dicts with the content of the CLI's JSON; per-R tables
(lists of rows of numbers) come as dicts of numpy columns.

A field is a :class:`WallForceField`, a path to a field CSV, or a pandas DataFrame with columns
x, y, radius, force and ``df.attrs`` holding lx, ly, r_max (``field.to_pandas()`` makes one).
Bad input raises :class:`InputError` (a ValueError), a method that cannot deliver a trustworthy
number raises :class:`NumericalError` (a RuntimeError), with the CLI's messages.
"""

import json as _json
import os as _os

try:
    import numpy as _np
except ImportError:
    # An interpreter of Debian's Python version without numpy of its own (a pyenv python3 ahead
    # of /usr/bin/python3 on PATH): the module was built against Debian's Python, whose
    # python3-numpy (installed by scripts/setup.sh) serves the same ABI.
    import sys as _sys

    _debian = "/usr/lib/python3/dist-packages"
    if _os.path.isdir(_debian):
        _sys.path.append(_debian)
    import numpy as _np

from . import _core
from ._core import InputError, NumericalError, WallForceField, version

__all__ = [
    "WallForceField", "InputError", "NumericalError", "version", "read_field", "write_field", "as_field",
    "analyze", "design_cell", "fit", "generate", "make_packing", "read_packing",
]
__version__ = version


def _to_pandas(self):
    """The field as a pandas DataFrame (x, y, radius, force); lx, ly, r_max, periodic and the
    metadata in ``df.attrs``. Needs pandas."""
    import pandas as pd
    df = pd.DataFrame({"x": self.x, "y": self.y, "radius": self.radius, "force": self.force})
    df.attrs.update(self.metadata)
    df.attrs.update(lx=self.lx, ly=self.ly, r_max=self.r_max, periodic=self.periodic)
    return df


WallForceField.to_pandas = _to_pandas


def read_field(path):
    """Read a wall force field CSV (the program's reader: same checks, same messages)."""
    return _core.read_field(_os.fspath(path))


def write_field(path, field):
    """Write a field as CSV, atomically (17 significant digits: read_field gives it back exactly)."""
    _core.write_field(_os.fspath(path), as_field(field))


def _is_dataframe_like(obj):
    return hasattr(obj, "columns") and hasattr(obj, "attrs")


def as_field(obj, lx=None, ly=None, r_max=None):
    """A WallForceField from a field, a CSV path or a DataFrame (columns x, y, radius, force; lx,
    ly, r_max from the arguments or ``df.attrs``; every other attr becomes metadata)."""
    if isinstance(obj, WallForceField):
        return obj
    if isinstance(obj, (str, _os.PathLike)):
        return read_field(obj)
    if _is_dataframe_like(obj):
        attrs = dict(obj.attrs)
        missing = [c for c in ("x", "y", "radius", "force") if c not in obj.columns]
        if missing:
            raise InputError("DataFrame: missing column(s) " + ", ".join(missing) +
                             " (expected x, y, radius, force)")
        geometry = {"lx": lx, "ly": ly, "r_max": r_max}
        for key in geometry:
            if geometry[key] is None:
                if key not in attrs:
                    raise InputError("DataFrame: no " + key + " (give df.attrs['" + key + "'] or " + key + "=)")
                geometry[key] = attrs[key]
        periodic = bool(attrs.pop("periodic", False))
        for key in ("lx", "ly", "r_max"):
            attrs.pop(key, None)
        return WallForceField(x=_np.asarray(obj["x"], dtype=float), y=_np.asarray(obj["y"], dtype=float),
                              radius=_np.asarray(obj["radius"], dtype=float),
                              force=_np.asarray(obj["force"], dtype=float),
                              lx=float(geometry["lx"]), ly=float(geometry["ly"]), r_max=float(geometry["r_max"]),
                              periodic=periodic, metadata=attrs)
    raise InputError("expected a WallForceField, a field CSV path or a pandas DataFrame, got " +
                     type(obj).__name__)


def _fields(fields):
    """(fields, names): one field or a sequence of them; names are the paths where given."""
    if (isinstance(fields, (WallForceField, str, _os.PathLike)) or _is_dataframe_like(fields) or
            not hasattr(fields, "__iter__")):
        fields = [fields]
    out, names = [], []
    for i, f in enumerate(fields):
        out.append(as_field(f))
        names.append(_os.fspath(f) if isinstance(f, (str, _os.PathLike)) else "field[%d]" % i)
    if not out:
        raise InputError("no wall fields given")
    return out, names


def _columns(value):
    """Per-R tables (a list of rows whose values are all numbers or null) as dicts of numpy
    columns (null -> NaN); everything else unchanged, recursively."""
    if isinstance(value, dict):
        return {k: _columns(v) for k, v in value.items()}
    if isinstance(value, list):
        rows = value
        if rows and all(isinstance(r, dict) for r in rows):
            keys = list(rows[0].keys())
            numeric = all(list(r.keys()) == keys for r in rows) and all(
                v is None or (isinstance(v, (int, float)) and not isinstance(v, bool))
                for r in rows for v in r.values())
            if numeric:
                cols = {}
                for k in keys:
                    vals = [r[k] for r in rows]
                    if all(isinstance(v, int) for v in vals):
                        cols[k] = _np.array(vals, dtype=_np.int64)
                    else:
                        cols[k] = _np.array([_np.nan if v is None else v for v in vals], dtype=float)
                return cols
        return [_columns(v) for v in value]
    return value


def _param_string(value):
    if isinstance(value, bool):
        return "true" if value else "false"
    return str(value)


def generate(name, like=None, *, seed, lx=None, ly=None, r_max=1.0, radius_ratio=2.0, realisations=1,
             same_layout=False, **params):
    """A synthetic field from the generator table, as ``granforce generate NAME``.

    ``like`` is a field (its wall, positions and radii; a path is recorded in the metadata as the
    CLI records it) or a geometry dict ``{"lx": .., "ly": .., "r_max": 1, "radius_ratio": 2}``
    (an RSA layout); or give lx=, ly= directly. Model options as keywords (``C=1.8``,
    ``preset="nu0.70"``). Realisation k draws its layout from stream 2k of the seed and its forces
    from stream 2k+1, as the CLI does. Returns one field, or a list when realisations > 1."""
    like_field, like_name = None, ""
    if isinstance(like, dict):
        geometry = dict(like)
        unknown = set(geometry) - {"lx", "ly", "r_max", "radius_ratio"}
        if unknown:
            raise InputError("like: unknown geometry key(s) " + ", ".join(sorted(unknown)) +
                             " (expected lx, ly, r_max, radius_ratio)")
        lx = geometry.get("lx", lx)
        ly = geometry.get("ly", ly)
        r_max = geometry.get("r_max", r_max)
        radius_ratio = geometry.get("radius_ratio", radius_ratio)
    elif like is not None:
        like_field = as_field(like)
        like_name = _os.fspath(like) if isinstance(like, (str, _os.PathLike)) else "WallForceField"
    out = _core.generate(name, like_field, like_name, lx, ly, float(r_max), float(radius_ratio), int(seed),
                         int(realisations), bool(same_layout), {k: _param_string(v) for k, v in params.items()})
    return out[0] if realisations == 1 else out


def fit(forces, *, model="fitted", method="poisson", eliminate=False, normalise="per-file", bin_width=0.05,
        min_count=5, restarts=8, bootstrap=0, seed=1, allow_unstable=False):
    """Fit the force PDF (eq. 2 ``fitted`` or the ``qmodel``), as ``granforce fit``.

    ``forces``: a field, a list of fields (each normalised by its mean with normalise="per-file"),
    or an array of forces. Returns the summary's ``normalise``, ``fit``, ``parameters`` and
    ``qmodel`` entries. Raises NumericalError when the fit is not trustworthy, unless
    allow_unstable=True (the CLI's --allow-unstable)."""
    if isinstance(forces, _np.ndarray) or (isinstance(forces, (list, tuple)) and forces and
                                            all(isinstance(v, (int, float)) for v in forces)):
        per_file = [_np.asarray(forces, dtype=float).ravel().tolist()]
    else:
        per_file = [f.force.tolist() for f in _fields(forces)[0]]
    return _core.fit(per_file, model, method, bool(eliminate), normalise, float(bin_width), float(min_count),
                     int(restarts), int(bootstrap), int(seed), bool(allow_unstable))


_WALL_NAMES = ("x0", "x1", "y0", "y1", "z0", "z1")


def make_packing(*, particles=8000, volume_fraction=0.68, progress=False, **options):
    """A static packing in a walled cube, as ``granforce dem`` (same options: law=, kn=, relax=,
    seed=, threads=, ...). Returns {"walls": {"x0": field, ..., "z1": field}, "summary": {...}}
    with the summary's ``inputs`` and ``results`` (those of the CLI's summary.json)."""
    opt = _core.DemOptions()
    opt.particles = int(particles)
    opt.volume_fraction = float(volume_fraction)
    for key, value in options.items():
        if key.startswith("_") or not hasattr(opt, key):
            raise InputError("make_packing: unknown option '" + key + "'")
        setattr(opt, key, value)
    return _core.make_packing(opt, bool(progress))


def read_packing(directory):
    """A packing directory (``granforce dem`` or ``granforce import`` output): its wall-*.csv
    fields, keyed by wall name, and its summary.json (None when absent)."""
    directory = _os.fspath(directory)
    if not _os.path.isdir(directory):
        raise InputError(directory + ": not a directory")
    names = sorted(n for n in _os.listdir(directory) if n.startswith("wall-") and n.endswith(".csv"))
    if not names:
        raise InputError(directory + ": no wall field CSV files (wall-*.csv)")
    order = {w: i for i, w in enumerate(_WALL_NAMES)}
    names.sort(key=lambda n: (order.get(n[5:-4], len(order)), n))
    walls = {n[5:-4]: read_field(_os.path.join(directory, n)) for n in names}
    summary = None
    path = _os.path.join(directory, "summary.json")
    if _os.path.exists(path):
        with open(path) as f:
            summary = _json.load(f)
    return {"walls": walls, "summary": summary}


def _files_in(directory):
    """The CLI's --from DIR: its wall-*.csv, or every *.csv when there is none, sorted."""
    csv = sorted(n for n in _os.listdir(directory) if n.endswith(".csv"))
    walls = [n for n in csv if n.startswith("wall-")]
    use = walls or csv
    if not use:
        raise InputError("--from " + directory + ": no wall field CSV files (wall-*.csv or *.csv)")
    return [_os.path.join(directory, n) for n in use]


def _walls_of(fields):
    """A packing dict (make_packing, read_packing) stands for its walls."""
    if isinstance(fields, dict) and "walls" in fields:
        return list(fields["walls"].values())
    return fields


def analyze(fields, *, r_min=1.0, r_max=10.0, r_step=0.25, alpha=0.0, cells="paper", max_cells_per_wall=0,
            bootstrap=200, n_min=5.0, null="", ensemble=99, seed=1, corr_bin=0.5, corr_max=20.0, threads=0):
    """Pressure-cell statistics, exponents with intervals and C(r) of pooled walls, as
    ``granforce analyze`` (same options and defaults). ``fields``: a field, a path, a DataFrame, a
    list of them, or a packing (make_packing, read_packing). Returns the content of the CLI's
    summary.json (without "outputs"); ``radii`` and ``correlation`` are dicts of numpy columns."""
    walls, names = _fields(_walls_of(fields))
    if not isinstance(null, str):
        null = ",".join(null)
    return _columns(_core.analyze(walls, names, float(r_min), float(r_max), float(r_step), float(alpha), cells,
                                  int(max_cells_per_wall), int(bootstrap), float(n_min), null, int(ensemble),
                                  int(seed), float(corr_bin), float(corr_max), int(threads)))


def design_cell(fields=None, *, model=None, params=None, lx=80.0, ly=80.0, radius_ratio=2.0, realisations=10,
                tolerance=0.05, confidence=0.95, r_min=1.0, r_max=10.0, r_step=0.25, cells="paper",
                max_cells_per_wall=0, bootstrap=200, n_min=5.0, max_wall_fraction=0.10, seed=1):
    """The pressure-cell size for a reading within +-tolerance of the mean pressure with the given
    confidence, as ``granforce design-cell``: from fields (a field, path, DataFrame, list, a packing
    or a packing directory: the CLI's --from DIR) or from a model on RSA walls (``model="qmodel",
    params={"C": 1.8}``). Returns the content of the CLI's summary.json."""
    walls, names = [], []
    if fields is not None:
        if isinstance(fields, (str, _os.PathLike)) and _os.path.isdir(_os.fspath(fields)):
            fields = _files_in(_os.fspath(fields))
        walls, names = _fields(_walls_of(fields))
    plist = ["%s=%s" % (k, _param_string(v)) for k, v in (params or {}).items()]
    return _columns(_core.design_cell(walls, names, model or "", plist, float(lx), float(ly), float(radius_ratio),
                                      int(realisations), float(tolerance), float(confidence), float(r_min),
                                      float(r_max), float(r_step), cells, int(max_cells_per_wall), int(bootstrap),
                                      float(n_min), float(max_wall_fraction), int(seed)))

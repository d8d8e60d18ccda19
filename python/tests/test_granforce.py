"""The Python module against the program: same inputs, same numbers (to 1e-12, most of them to the
bit), same error messages, same bytes under a seed.

Run by ctest (python_pytest), which sets PYTHONPATH=BUILD/python and GRANFORCE_BIN=BUILD/bin/granforce.
The agreement tolerance 1e-12 is relative: both sides run the same library code on the same
doubles, so they agree exactly unless a sum is reordered; 1e-12 is ~4500 ulp, far above any
reordering of the few hundred terms in these sums and far below any real discrepancy (a different
option, a different stream: those change results at 1e-3 or more).
"""

import json
import os
import subprocess
import threading
import time

import numpy as np
import pytest

import granforce as gf

HERE = os.path.dirname(os.path.abspath(__file__))
BIN = os.environ.get("GRANFORCE_BIN", os.path.join(HERE, "..", "..", "build", "bin", "granforce"))
REL = 1e-12


def cli(*args, check=True):
    """Runs the program; returns (exit code, stdout, stderr)."""
    p = subprocess.run([BIN, *map(str, args)], capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError("granforce %s failed (%d): %s" % (" ".join(map(str, args)), p.returncode, p.stderr))
    return p.returncode, p.stdout, p.stderr


def cli_error(*args):
    """The message the program prints for bad input (after 'granforce: error: ')."""
    code, _, err = cli(*args, check=False)
    assert code == 2, (code, err)
    line = err.strip().splitlines()[-1]
    prefix = "granforce: error: "
    assert line.startswith(prefix), line
    return line[len(prefix):]


def close(a, b, rel=REL):
    """Recursive comparison of JSON-like values; numpy columns against lists of rows."""
    if isinstance(a, dict) and isinstance(b, dict):
        assert list(a.keys()) == list(b.keys())
        for k in a:
            close(a[k], b[k], rel)
    elif isinstance(a, (list, tuple)) and isinstance(b, (list, tuple)):
        assert len(a) == len(b)
        for x, y in zip(a, b):
            close(x, y, rel)
    elif isinstance(a, bool) or isinstance(b, bool) or isinstance(a, str) or isinstance(b, str) or a is None or b is None:
        assert a == b
    else:
        assert a == pytest.approx(b, rel=rel, abs=0), (a, b)


def rows_as_columns(rows):
    """A CLI JSON per-R table (list of row dicts) as the module gives it (dict of numpy columns)."""
    return {k: np.array([np.nan if r[k] is None else r[k] for r in rows]) for k in rows[0]}


def assert_columns_equal(cols, rows):
    ref = rows_as_columns(rows)
    assert list(cols.keys()) == list(ref.keys())
    for k in ref:
        np.testing.assert_allclose(np.asarray(cols[k], dtype=float), ref[k], rtol=REL, atol=0, equal_nan=True)


@pytest.fixture(scope="module")
def fields(tmp_path_factory):
    """Three q-model walls (30 x 30 r_max, ~300 contacts each) written by the program."""
    d = tmp_path_factory.mktemp("fields")
    out = d / "q"
    cli("generate", "qmodel", "--C", "1.8", "--lx", 30, "--ly", 30, "--seed", 11, "--realisations", 3, "--out", out)
    return sorted(str(p) for p in out.glob("field-*.csv"))


def from_arrays(path):
    """A field built from numpy arrays (not by the reader): what a notebook user has."""
    meta, header = {}, 0
    with open(path) as f:
        for line in f:
            if not line.startswith("#"):
                break
            k, v = line[1:].split("=", 1)
            meta[k.strip()] = v.strip()
            header += 1
    table = np.loadtxt(path, delimiter=",", skiprows=header + 1, ndmin=2)
    return gf.WallForceField(x=table[:, 0], y=table[:, 1], radius=table[:, 2], force=table[:, 3],
                             lx=float(meta["lx"]), ly=float(meta["ly"]), r_max=float(meta["r_max"]))


# ---- fields: arrays in and out

def test_arrays_round_trip_without_copies(tmp_path):
    rng = np.random.default_rng(3)
    n = 500
    x, y = rng.uniform(0, 20, n), rng.uniform(0, 10, n)
    r, f = rng.uniform(0.5, 1, n), rng.exponential(1, n)
    field = gf.WallForceField(x=x, y=y, radius=r, force=f, lx=20, ly=10, r_max=1,
                              metadata={"source": "numpy", "seed": 3, "note": "test"})
    assert len(field) == n
    for got, want in ((field.x, x), (field.y, y), (field.radius, r), (field.force, f)):
        assert np.array_equal(got, want)
        assert got.base is not None and not got.flags.writeable
    # Views into the field's own storage: two reads share memory, no copy per access.
    assert np.shares_memory(field.force, field.force)
    assert np.shares_memory(field.x, field.y) is False or field.x.strides == (16,)
    with pytest.raises(ValueError):
        field.force[0] = 1.0
    assert field.metadata == {"source": "numpy", "seed": 3, "note": "test"}
    path = tmp_path / "f.csv"
    gf.write_field(path, field)
    back = gf.read_field(path)
    for a in ("x", "y", "radius", "force"):
        assert np.array_equal(getattr(back, a), getattr(field, a))  # 17 digits: exact
    assert (back.lx, back.ly, back.r_max) == (20, 10, 1)
    assert back.metadata["note"] == "test" and back.metadata["seed"] == 3
    # A view outlives the Python name of its field.
    v = gf.WallForceField(x=x, y=y, radius=r, force=f, lx=20, ly=10, r_max=1).force
    assert np.array_equal(v, f)


def test_periodic_keyword_survives_the_csv(tmp_path):
    field = gf.WallForceField(x=[1.0], y=[2.0], radius=[0.5], force=[1.0], lx=4, ly=4, r_max=1, periodic=True)
    assert field.periodic
    gf.write_field(tmp_path / "p.csv", field)
    assert "# periodic = true" in (tmp_path / "p.csv").read_text()
    assert gf.read_field(tmp_path / "p.csv").periodic


def test_cli_reads_what_python_writes(tmp_path, fields):
    field = from_arrays(fields[0])
    gf.write_field(tmp_path / "w.csv", field)
    code, out, _ = cli("analyze", tmp_path / "w.csv", "--r-max", 4, "--bootstrap", 100, "--no-figures",
                       "--out", tmp_path / "a")
    assert code == 0


# ---- agreement with the program

def test_generate_matches_cli_bytes(tmp_path):
    cli("generate", "qmodel", "--C", "2.5", "--lx", 25, "--ly", 20, "--seed", 5, "--out", tmp_path / "g.csv")
    field = gf.generate("qmodel", lx=25, ly=20, seed=5, C=2.5)
    assert gf._core.format_field(field) == (tmp_path / "g.csv").read_text()
    # --like a file: same layout, same forces, same metadata.
    cli("generate", "shuffle", "--like", tmp_path / "g.csv", "--seed", 9, "--out", tmp_path / "s.csv")
    shuffled = gf.generate("shuffle", like=str(tmp_path / "g.csv"), seed=9)
    assert gf._core.format_field(shuffled) == (tmp_path / "s.csv").read_text()
    # A geometry dict is the same as lx=, ly=.
    assert np.array_equal(gf.generate("qmodel", like={"lx": 25, "ly": 20}, seed=5, C=2.5).force, field.force)


def test_analyze_on_numpy_arrays_matches_cli(tmp_path, fields):
    cli("analyze", *fields, "--r-max", 5, "--r-step", 0.5, "--bootstrap", 200, "--seed", 4, "--no-figures",
        "--out", tmp_path / "a", "--json", tmp_path / "a.json")
    ref = json.loads((tmp_path / "a.json").read_text())
    res = gf.analyze([from_arrays(p) for p in fields], r_max=5, r_step=0.5, bootstrap=200, seed=4)
    for key in ("n_delta_exponent", "sigma_r_exponent"):
        close(res[key], ref[key])
    assert_columns_equal(res["radii"], ref["radii"])
    assert_columns_equal(res["correlation"], ref["correlation"])
    for key in ref:
        if key not in ("inputs", "outputs", "manifest", "radii", "correlation"):
            close(res[key], ref[key])
    # From the paths, even the inputs agree (file names included).
    res_paths = gf.analyze(fields, r_max=5, r_step=0.5, bootstrap=200, seed=4)
    close(res_paths["inputs"], ref["inputs"])


def test_analyze_capped_cells_matches_cli(tmp_path, fields):
    # --max-cells-per-wall: the same seeded subset of paper cells from Python as from the CLI.
    cli("analyze", *fields, "--r-max", 5, "--r-step", 0.5, "--max-cells-per-wall", 20, "--bootstrap", 100,
        "--no-figures", "--out", tmp_path / "a", "--json", tmp_path / "a.json")
    ref = json.loads((tmp_path / "a.json").read_text())
    res = gf.analyze(fields, r_max=5, r_step=0.5, max_cells_per_wall=20, bootstrap=100)
    assert ref["options"]["max_cells_per_wall"] == 20
    assert res["cells"]["used"] == ref["cells"]["used"] < ref["cells"]["centres"]
    close(res["n_delta_exponent"], ref["n_delta_exponent"])
    assert_columns_equal(res["radii"], ref["radii"])


def test_analyze_independent_alpha_matches_cli(tmp_path, fields):
    # R*_max = 3: one small wall holds enough non-overlapping cells (the analyser refuses fewer than 10).
    cli("analyze", fields[0], "--r-max", 3, "--cells", "independent", "--alpha", 0.1, "--bootstrap", 100,
        "--no-figures", "--out", tmp_path / "a", "--json", tmp_path / "a.json")
    ref = json.loads((tmp_path / "a.json").read_text())
    res = gf.analyze(gf.read_field(fields[0]), r_max=3, cells="independent", alpha=0.1, bootstrap=100)
    close(res["n_delta_exponent"], ref["n_delta_exponent"])
    close(res["sigma_r_exponent"], ref["sigma_r_exponent"])
    assert_columns_equal(res["radii"], ref["radii"])


def test_design_cell_matches_cli(tmp_path, fields):
    cli("design-cell", *fields, "--r-max", 5, "--bootstrap", 100, "--tolerance", 0.1, "--out", tmp_path / "d",
        "--json", tmp_path / "d.json")
    ref = json.loads((tmp_path / "d.json").read_text())
    res = gf.design_cell(fields, r_max=5, bootstrap=100, tolerance=0.1)
    for key in ref:
        if key not in ("granforce_version", "command", "inputs", "outputs", "manifest", "radii"):
            close(res[key], ref[key])
    cli("design-cell", "--model", "qmodel", "--param", "C=1.8", "--lx", 30, "--ly", 30, "--realisations", 3,
        "--r-max", 5, "--bootstrap", 100, "--out", tmp_path / "m", "--json", tmp_path / "m.json")
    ref = json.loads((tmp_path / "m.json").read_text())
    res = gf.design_cell(model="qmodel", params={"C": 1.8}, lx=30, ly=30, realisations=3, r_max=5, bootstrap=100)
    for key in ("direct", "power_law", "clt", "force_cv", "answer", "interval_method", "interval_realisations"):
        close(res[key], ref[key])


def test_fit_matches_cli(tmp_path, fields):
    cli("fit", *fields, "--model", "qmodel", "--restarts", 3, "--no-figures", "--allow-unstable",
        "--out", tmp_path / "f", "--json", tmp_path / "f.json")
    ref = json.loads((tmp_path / "f.json").read_text())
    res = gf.fit(fields, model="qmodel", restarts=3, allow_unstable=True)
    for key in ("normalise", "fit", "parameters", "qmodel"):
        close(res[key], ref[key])


def test_make_packing_matches_cli_and_read_packing(tmp_path):
    args = dict(particles=150, volume_fraction=0.64, seed=3)
    cli("dem", "--particles", 150, "--volume-fraction", 0.64, "--seed", 3, "--quiet", "--out", tmp_path / "p")
    packing = gf.make_packing(**args)
    assert list(packing["walls"]) == ["x0", "x1", "y0", "y1", "z0", "z1"]
    for name, field in packing["walls"].items():
        assert gf._core.format_field(field) == (tmp_path / "p" / ("wall-%s.csv" % name)).read_text()
    ref = json.loads((tmp_path / "p" / "summary.json").read_text())
    close(packing["summary"]["inputs"], ref["inputs"])
    skip = {"wall_seconds", "particle_steps_per_second", "compression_seconds", "relaxation_seconds"}
    for k, v in ref["results"].items():
        if k not in skip:
            close(packing["summary"]["results"][k], v)
    read = gf.read_packing(tmp_path / "p")
    assert list(read["walls"]) == list(packing["walls"])
    for name in read["walls"]:
        assert np.array_equal(read["walls"][name].force, packing["walls"][name].force)
    assert read["summary"]["inputs"] == ref["inputs"]
    # A packing stands for its walls.
    a = gf.analyze(packing, r_max=3, bootstrap=100)
    b = gf.analyze(list(read["walls"].values()), r_max=3, bootstrap=100)
    close(a["n_delta_exponent"], b["n_delta_exponent"])


# ---- bad input: Python exceptions with the program's messages

def test_bad_csv_raises_the_cli_message(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("# lx = 10\n# ly = 10\n# r_max = 1\nx,y,radius,force\n1,1,0.5,-2\n")
    msg = cli_error("analyze", bad, "--out", tmp_path / "a")
    with pytest.raises(gf.InputError) as e:
        gf.read_field(bad)
    assert str(e.value) == msg
    with pytest.raises(ValueError):  # InputError is a ValueError
        gf.analyze(str(bad))


def test_bad_options_raise_the_cli_messages(tmp_path, fields):
    msg = cli_error("analyze", fields[0], "--cells", "nonsense", "--out", tmp_path / "a")
    with pytest.raises(gf.InputError, match="^" + msg.replace("(", r"\(").replace(")", r"\)") + "$"):
        gf.analyze(fields[0], cells="nonsense")
    msg = cli_error("analyze", fields[0], "--r-max", -3, "--out", tmp_path / "a")
    with pytest.raises(gf.InputError) as e:
        gf.analyze(fields[0], r_max=-3)
    assert str(e.value) == msg
    msg = cli_error("generate", "shuffle", "--lx", 10, "--ly", 10, "--seed", 1, "--out", tmp_path / "g.csv")
    with pytest.raises(gf.InputError) as e:
        gf.generate("shuffle", lx=10, ly=10, seed=1)
    assert str(e.value) == msg
    msg = cli_error("fit", fields[0], "--method", "magic", "--out", tmp_path / "f")
    with pytest.raises(gf.InputError) as e:
        gf.fit(fields[0], method="magic")
    assert str(e.value) == msg
    msg = cli_error("dem", "--volume-fraction", 0.95, "--out", tmp_path / "p")
    with pytest.raises(gf.InputError) as e:
        gf.make_packing(volume_fraction=0.95)
    assert str(e.value) == msg


def test_bad_arrays_raise():
    with pytest.raises(gf.InputError, match="differ in length"):
        gf.WallForceField(x=[1.0, 2.0], y=[1.0], radius=[1.0], force=[1.0], lx=5, ly=5, r_max=1)
    with pytest.raises(gf.InputError, match="negative force or radius"):
        gf.WallForceField(x=[1.0], y=[1.0], radius=[1.0], force=[-1.0], lx=5, ly=5, r_max=1)
    with pytest.raises(gf.InputError, match="lies outside the wall"):
        gf.WallForceField(x=[6.0], y=[1.0], radius=[1.0], force=[1.0], lx=5, ly=5, r_max=1)
    with pytest.raises(gf.InputError, match="non-finite"):
        gf.WallForceField(x=[np.nan], y=[1.0], radius=[1.0], force=[1.0], lx=5, ly=5, r_max=1)
    with pytest.raises(gf.InputError, match="empty field"):
        gf.WallForceField(x=[], y=[], radius=[], force=[], lx=5, ly=5, r_max=1)
    with pytest.raises(gf.InputError, match="expected a WallForceField"):
        gf.analyze(42)
    with pytest.raises(gf.InputError, match="unknown option 'partcles'"):
        gf.make_packing(partcles=10)


# ---- reproducible under a seed

def test_same_seed_same_results(fields):
    # One wall: the interval comes from realisations of the interval model on its positions.
    a = gf.analyze(fields[0], r_max=4, bootstrap=100, seed=8)
    b = gf.analyze(fields[0], r_max=4, bootstrap=100, seed=8)
    c = gf.analyze(fields[0], r_max=4, bootstrap=100, seed=9)
    assert a["n_delta_exponent"] == b["n_delta_exponent"]
    assert all(np.array_equal(a["radii"][k], b["radii"][k]) for k in a["radii"])
    # Another seed draws other realisations: the point estimate stays, the interval moves.
    assert a["n_delta_exponent"]["value"] == c["n_delta_exponent"]["value"]
    assert a["n_delta_exponent"]["ci_low"] != c["n_delta_exponent"]["ci_low"]
    # The library's streams do not depend on the thread count (OpenMP runs inside the call).
    one = gf.analyze(fields, r_max=4, bootstrap=100, seed=8, threads=1)
    two = gf.analyze(fields, r_max=4, bootstrap=100, seed=8, threads=2)
    assert one["n_delta_exponent"] == two["n_delta_exponent"]
    assert one["sigma_r_exponent"] == two["sigma_r_exponent"]
    g1 = gf.generate("fitted", lx=20, ly=20, seed=2, preset="nu0.70")
    g2 = gf.generate("fitted", lx=20, ly=20, seed=2, preset="nu0.70")
    assert gf._core.format_field(g1) == gf._core.format_field(g2)
    assert not np.array_equal(g1.force, gf.generate("fitted", lx=20, ly=20, seed=3, preset="nu0.70").force)


# ---- pandas, where installed

def test_dataframe_is_a_field(tmp_path, fields):
    pd = pytest.importorskip("pandas")
    field = gf.read_field(fields[0])
    df = field.to_pandas()
    assert df.attrs["lx"] == field.lx and list(df.columns) == ["x", "y", "radius", "force"]
    a = gf.analyze(df, r_max=4, bootstrap=100)
    b = gf.analyze(field, r_max=4, bootstrap=100)
    assert a["n_delta_exponent"] == b["n_delta_exponent"]
    # The README's pandas route: read_csv with comment='#', the geometry given by hand.
    # float_precision="round_trip": pandas' default parser may be 1 ulp off the written digits.
    raw = pd.read_csv(fields[0], comment="#", float_precision="round_trip")
    with pytest.raises(gf.InputError, match="no lx"):
        gf.as_field(raw)
    again = gf.as_field(raw, lx=field.lx, ly=field.ly, r_max=field.r_max)
    assert np.array_equal(again.force, field.force)
    with pytest.raises(gf.InputError, match="missing column"):
        gf.as_field(raw.drop(columns=["force"]), lx=30, ly=30, r_max=1)


# ---- the GIL is released during long work

def test_gil_released_during_analyze(fields):
    """While analyze runs in a thread, this thread keeps running Python. The worker stamps the time
    just before and just after the call; with the GIL held for the whole call, this thread could
    run only in the microseconds of Python around the C++ call (a few ticks at most, each tick
    gives the GIL back), never through it. The call (10000 resamples, ~0.4 s here) takes > 0.1 s, in which a
    released GIL lets this loop tick thousands of times; more than 20 ticks inside the window is
    the test. A machine so loaded that this thread gets fewer than 20 turns in 0.1 s would fail
    it falsely; that has not happened in these runs."""
    window = []

    def work():
        t0 = time.perf_counter()
        gf.analyze(fields, r_max=5, r_step=0.25, bootstrap=10000)
        window.extend([t0, time.perf_counter()])

    t = threading.Thread(target=work)
    stamps = []
    t.start()
    while t.is_alive():
        stamps.append(time.perf_counter())
        time.sleep(0)
    t.join()
    t0, t1 = window
    inside = sum(1 for s in stamps if t0 < s < t1)
    assert t1 - t0 > 0.1, "the call was too short to test the GIL: %.3f s" % (t1 - t0)
    assert inside > 20, inside

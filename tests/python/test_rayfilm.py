"""The Python package: the one assembled in the build tree (`Python.Package`, make test) or the
one `pip install .` puts into a fresh virtual environment (tests/python/run.sh,
`Python.PipInstall`, make test-full). RAYFILM_CLI names the command-line program of the same
checkout, whose renders the package's must equal bit for bit (same device, seed and samples)."""

import os
import pathlib
import signal
import subprocess
import sys
import threading

import numpy as np
import pytest

import rayfilm

HERE = pathlib.Path(__file__).resolve().parent
SCENES = HERE.parent / "scenes"
CLI = os.environ.get("RAYFILM_CLI", "")
if not CLI:  # the comparisons with the command are tests, never skipped
    raise RuntimeError("RAYFILM_CLI names the rayfilm program these tests compare the package with")


def opencl_index():
    """The first OpenCL device's spec (PoCL here), or None."""
    for d in rayfilm.devices():
        if d["kind"] == "opencl":
            return d["spec"]
    return None


def cli_render(tmp_path, *args):
    out = tmp_path / "cli.exr"
    subprocess.run([CLI, "render", *args, "-q", "-o", str(out)], check=True, stdout=subprocess.DEVNULL)
    return rayfilm.read(out)


def test_the_package_has_its_extension_stubs_and_marker():
    # the package under test is a built one (the source tree's python/rayfilm has no extension)
    pkg = pathlib.Path(rayfilm.__file__).parent
    assert pathlib.Path(rayfilm._rayfilm.__file__).parent == pkg
    assert (pkg / "py.typed").exists()


def test_devices_lists_the_native_device():
    devs = rayfilm.devices()
    native = [d for d in devs if d["kind"] == "native"]
    assert len(native) == 1 and native[0]["spec"] == "cpu" and native[0]["compute_units"] >= 1
    assert sum(d["default"] for d in devs) == 1


@pytest.mark.parametrize(
    "integrator,device",
    [("pt", "cpu"), ("lt", "cpu"), ("ibpt", "cpu"), ("pt", "opencl"), ("ibpt", "opencl")],
)
def test_render_equals_the_cli_bit_for_bit(tmp_path, integrator, device):
    if device == "opencl":
        device = opencl_index()
        if device is None:
            pytest.fail("no OpenCL device: PoCL is installed by scripts/install-deps.sh")
    scene_file = SCENES / "textured.xml"  # a PNG texture: the image module is found from Python too
    scene = rayfilm.load_file(scene_file, res=48)
    img = rayfilm.render(scene, integrator=integrator, spp=3, seed=11, device=device)
    ref = cli_render(tmp_path, str(scene_file), "-D", "res=48", "--integrator", integrator, "--spp", "3",
                     "--seed", "11", "--device", device)
    assert img.shape == (48, 48, 3) and img.dtype == np.float32
    assert img.summary["samples"] == 3 * 48 * 48
    assert np.array_equal(np.asarray(img), ref), rayfilm.diff(img, ref)
    assert img.mean() > 0.01


def test_keyword_defaults_override_the_file(tmp_path):
    scene = rayfilm.load_file(SCENES / "cbox.xml", res=20, spp=2)
    assert (scene.width, scene.height) == (20, 20)
    assert scene.hints["spp"] == 2 and scene.hints["max_depth"] == 6
    img = rayfilm.render(scene, device="cpu")
    assert img.shape == (20, 20, 3)
    assert img.summary["samples"] == 2 * 20 * 20  # the file's spp, set from Python
    # a float, a bool and a string go in as Mitsuba writes them
    with pytest.raises(rayfilm.SceneError):
        rayfilm.load_file(SCENES / "cbox.xml", res="many")


def test_scene_errors_carry_file_and_line(tmp_path):
    bad = tmp_path / "bad.xml"
    bad.write_text('<scene version="3.0.0">\n  <shape type="sphere">\n    <float name="radius" value="x"/>\n'
                   "  </shape>\n</scene>\n")
    with pytest.raises(rayfilm.SceneError) as e:
        rayfilm.load_file(bad)
    assert e.value.file == str(bad)
    assert e.value.line == 3
    assert str(e.value).startswith(f"{bad}:3: ")
    assert isinstance(e.value, ValueError)
    with pytest.raises(ValueError, match="does not exist"):
        rayfilm.load_file(tmp_path / "missing.xml")


def test_bad_options_raise_with_python_names():
    scene = rayfilm.load_builtin("cornell-box")
    with pytest.raises(ValueError, match="^spp must be at least 1"):
        rayfilm.render(scene, spp=0, device="cpu")
    with pytest.raises(ValueError, match="integrator magic: unknown integrator"):
        rayfilm.render(scene, integrator="magic", device="cpu")
    with pytest.raises(ValueError, match="res=70000"):
        rayfilm.render(scene, res=(70000, 1), device="cpu")
    with pytest.raises(ValueError, match="max_depth must be at least 1"):
        rayfilm.render(scene, max_depth=0, device="cpu")
    with pytest.raises(ValueError, match="morton=False does not apply to integrator lt"):
        rayfilm.render(scene, integrator="lt", morton=False, device="cpu")
    with pytest.raises(ValueError, match="chains applies to integrator pssmlt and mmlt"):
        rayfilm.render(scene, chains=4, device="cpu")
    with pytest.raises(ValueError, match="spp=-1"):
        rayfilm.render(scene, spp=-1, device="cpu")
    with pytest.raises(TypeError):
        rayfilm.render(scene, spp=2.5, device="cpu")
    with pytest.raises(ValueError, match="^device no-such-gpu: no device name matches"):
        rayfilm.render(scene, device="no-such-gpu", spp=1)


def test_progress_is_called_and_can_cancel():
    scene = rayfilm.load_builtin("cornell-box")
    calls = []

    def progress(done, total):
        calls.append((done, total))

    img = rayfilm.render(scene, res=32, spp=4, device="cpu", progress=progress)
    assert calls and calls[-1] == (4 * 32 * 32, 4 * 32 * 32)  # once more at the end, complete
    assert all(a[0] <= b[0] for a, b in zip(calls, calls[1:]))
    assert not img.summary["stopped"]

    total = 4096 * 128 * 128
    img = rayfilm.render(scene, res=128, spp=4096, device="cpu", batch=16384, progress=lambda d, t: False)
    assert img.summary["stopped"]
    assert 0 < img.summary["samples"] < total
    assert img.summary["samples"] % 16384 == 0  # whole batches
    assert img.film.paths[0] == img.summary["samples"]

    def boom(done, total):
        raise RuntimeError("from the callback")

    with pytest.raises(RuntimeError, match="from the callback"):
        rayfilm.render(scene, res=128, spp=4096, device="cpu", progress=boom)


def test_ctrl_c_stops_the_render_and_keeps_what_was_done():
    scene = rayfilm.load_builtin("cornell-box")
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt) as e:
        rayfilm.render(scene, res=128, spp=100000, device="cpu", batch=16384)
    timer.cancel()
    film, image = e.value.film, e.value.image
    assert image.summary["stopped"] and image.summary["interrupted"]
    assert image.summary["samples"] == film.paths[0] < 100000 * 128 * 128
    assert image.shape == (128, 128, 3)


def test_film_views_share_the_render_sums_without_a_copy():
    scene = rayfilm.load_builtin("cornell-box")
    film = rayfilm.Film(40, 30)
    sums, paths = film.sums, film.paths
    assert sums.shape == (30, 40, 3) and sums.dtype == np.float32
    assert sums.ctypes.data == film.data_address
    assert not sums.flags.owndata and sums.base is not None
    assert sums.sum() == 0 and paths[0] == 0
    img = rayfilm.render(scene, spp=2, device="cpu", film=film)
    # the views taken before the render see its sums and counts
    assert sums.sum() > 0 and paths[0] == 2 * 40 * 30
    assert film.sums.ctypes.data == sums.ctypes.data
    assert img.film is film
    np.testing.assert_array_equal(np.asarray(img), film.image())
    # the image is the sums times W H / N, in float32 as the EXR writer computes it
    np.testing.assert_array_equal(film.image(), sums * np.float32(film.scale))
    del film
    assert np.isfinite(sums).all()  # the view keeps the film alive


@pytest.mark.parametrize("integrator", ["pt", "lt", "ibpt"])
def test_a_continued_film_equals_one_render_of_all_the_samples(integrator):
    scene = rayfilm.load_builtin("cornell-box")
    kw = dict(integrator=integrator, res=(32, 24), device="cpu", seed=3, batch=1536)
    film = rayfilm.Film(32, 24)
    rayfilm.render(scene, spp=2, film=film, **kw)
    second = rayfilm.render(scene, spp=3, film=film, **kw)
    assert second.summary["first_index"] == 2 * 32 * 24
    assert film.ranges == [(0, 5 * 32 * 24)]
    whole = rayfilm.render(scene, spp=5, **kw)
    # batches of the same boundaries: the same additions in the same order
    assert np.array_equal(np.asarray(second), np.asarray(whole))
    assert np.array_equal(film.paths, whole.film.paths)
    # another render's samples do not continue it
    with pytest.raises(ValueError, match="film: it holds another render: seed"):
        rayfilm.render(scene, spp=1, film=film, **{**kw, "seed": 4})


def test_films_add_and_merge_through_exr(tmp_path):
    scene = rayfilm.load_builtin("cornell-box")
    kw = dict(res=(32, 24), device="cpu", seed=1)
    a = rayfilm.render(scene, spp=2, **kw).film
    b = rayfilm.Film(32, 24)
    whole = rayfilm.render(scene, spp=4, **kw)
    # the second half of the samples into its own film, as a continuation of a copy of a
    c = rayfilm.Film(32, 24)
    c.add(a)
    rayfilm.render(scene, spp=2, film=c, **kw)
    assert c.ranges == [(0, 4 * 32 * 24)]
    # written as EXR with provenance, read back as a film that continues and merges
    rayfilm.write(c, tmp_path / "c.exr")
    info = rayfilm.info(tmp_path / "c.exr")
    assert info["metadata"]["rayfilm:index_ranges"]
    back = rayfilm.Film.read(str(tmp_path / "c.exr"))
    assert back.ranges == c.ranges and np.array_equal(back.paths, c.paths)
    np.testing.assert_allclose(back.image(), whole, rtol=1e-5, atol=1e-6)
    # films of other seeds add into an average of both
    b.add(rayfilm.render(scene, spp=2, res=(32, 24), device="cpu", seed=9).film)
    b.add(a)
    assert b.paths[0] == 4 * 32 * 24 and b.identity == []
    with pytest.raises(ValueError, match="no single render"):
        rayfilm.render(scene, spp=1, film=b, **kw)
    with pytest.raises(ValueError, match="sizes differ"):
        b.add(rayfilm.Film(8, 8))


def test_write_and_read_round_trip(tmp_path):
    rng = np.random.default_rng(5)
    img = rng.random((7, 13, 3), dtype=np.float32) * 4
    img[0, 0] = [-1.0, np.inf, 0.5]
    for ext in ("exr", "pfm"):
        rayfilm.write(img, tmp_path / f"x.{ext}", metadata={"note": "hi"})
        back = rayfilm.read(tmp_path / f"x.{ext}")
        assert np.array_equal(back, img), ext
    assert rayfilm.info(tmp_path / "x.exr")["metadata"]["note"] == "hi"
    with pytest.warns(RuntimeWarning, match="1 values of the image are not finite"):  # the inf
        rayfilm.write(img.astype(np.float64), tmp_path / "x.png", exposure=-1)
    png = rayfilm.read(tmp_path / "x.png")
    assert png.shape == (7, 13, 3) and 0 <= png.min() and png.max() <= 1
    with pytest.raises(ValueError, match="shape"):
        rayfilm.write(np.zeros((4, 4)), tmp_path / "y.exr")
    with pytest.raises(ValueError):
        rayfilm.write(img, tmp_path / "missing" / "y.exr")
    assert not (tmp_path / "missing").exists()


def test_diff_of_identical_and_constructed_images():
    a = np.full((4, 5, 3), 0.5, dtype=np.float32)
    d = rayfilm.diff(a, a.copy())
    assert d["rmse"] == 0 and d["relmse"] == 0 and d["max_abs"] == 0 and d["differing"] == 0
    b = a.copy()
    b[1, 2, 0] = 1.5  # one value off by 1
    d = rayfilm.diff(b, a)
    n = 4 * 5 * 3
    assert d["values"] == n and d["differing"] == 1
    assert d["mean_abs"] == pytest.approx(1.0 / n)
    assert d["rmse"] == pytest.approx(np.sqrt(1.0 / n))
    assert d["relmse"] == pytest.approx(1.0 / (0.25 + 0.01) / n)
    assert d["max_abs"] == pytest.approx(1.0) and d["max_at"] == (1, 2, 0)
    err = rayfilm.error_image(b, a)
    assert err.shape == (4, 5, 3) and np.allclose(err[1, 2], 1.0) and np.all(err[0, 0] == 0)


def test_markov_chains_from_python():
    scene = rayfilm.load_builtin("cornell-box")
    seen = []
    img = rayfilm.render(scene, integrator="pssmlt", res=24, spp=8, device="cpu", chains=256,
                         progress=lambda d, t: seen.append(d))
    ch = img.summary["chains"]
    assert ch["mutations"] == 8 * 24 * 24 and ch["b"] > 0
    assert 0 < ch["small_step_acceptance"] <= 1
    assert seen[-1] == 8 * 24 * 24
    with pytest.raises(ValueError, match="do not continue a film"):
        rayfilm.render(scene, integrator="pssmlt", res=24, spp=8, device="cpu", chains=256, film=img.film)

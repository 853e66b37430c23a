"""The hostile-input suite's Python class (tests/hostile/README.md): what the package refuses,
each with one line in a Python exception, and what it never does (write over a file a scene
was read from, wait on a FIFO, add films that are not renders of one thing)."""

import math
import os
import pathlib
import shutil
import signal
import subprocess
import sys

import numpy as np
import pytest

import rayfilm

HERE = pathlib.Path(__file__).resolve().parent
SCENES = HERE.parent / "scenes"


@pytest.fixture
def textured(tmp_path):
    for name in ("textured.xml", "checker.png"):
        shutil.copy(SCENES / name, tmp_path / name)
    return tmp_path


def one_line(e):
    text = str(e.value)
    assert "\n" not in text, text
    return text


def test_no_writer_replaces_a_file_the_scene_was_read_from(textured):
    texture = textured / "checker.png"
    before = texture.read_bytes()
    scene = rayfilm.load_file(textured / "textured.xml", spp=1, res=8)
    img = rayfilm.render(scene, device="cpu")
    for write in (lambda: rayfilm.write(img, texture), lambda: rayfilm.write(img.film, texture),
                  lambda: img.film.write(str(texture))):
        with pytest.raises(ValueError) as e:
            write()
        assert "that is a file this command reads" in one_line(e) and "a texture" in str(e.value)
    assert texture.read_bytes() == before
    rayfilm.write(img, textured / "out.png")  # elsewhere it writes
    assert (textured / "out.png").stat().st_size > 0


@pytest.mark.parametrize("value", [math.nan, math.inf, "1", 1e300])
def test_write_refuses_an_exposure_that_is_no_number(tmp_path, value):
    with pytest.raises((ValueError, TypeError)) as e:
        rayfilm.write(np.zeros((2, 2, 3), np.float32), tmp_path / "x.png", exposure=value)
    assert "exposure" in one_line(e)
    assert not (tmp_path / "x.png").exists()


@pytest.mark.parametrize("scale", [-1.0, math.nan])
def test_error_image_refuses_a_scale_that_is_no_scale(scale):
    a = np.zeros((2, 2, 3), np.float32)
    with pytest.raises(ValueError) as e:
        rayfilm.error_image(a, a, scale)
    assert "scale" in one_line(e)


def test_a_png_of_nan_values_is_written_with_a_warning(tmp_path):
    img = np.full((2, 3, 3), 0.5, np.float32)
    img[1, 2, 0] = np.nan
    with pytest.warns(RuntimeWarning, match=r"1 values of the image are not finite: black \(white for \+inf\) in"):
        rayfilm.write(img, tmp_path / "n.png")
    rayfilm.write(img, tmp_path / "n.exr")  # an EXR keeps it
    assert np.isnan(rayfilm.read(tmp_path / "n.exr")[1, 2, 0])


def test_films_of_two_scenes_do_not_add():
    a = rayfilm.render(rayfilm.load_builtin("cornell-box"), spp=1, res=8, device="cpu").film
    b = rayfilm.render(rayfilm.load_builtin("furnace"), spp=1, res=8, device="cpu").film
    with pytest.raises(ValueError) as e:
        a.add(b)
    assert "renders of different things (scene: this film has" in one_line(e)
    c = rayfilm.render(rayfilm.load_builtin("cornell-box"), spp=1, res=8, seed=5, device="cpu").film
    a.add(c)  # another seed of the same render: their average
    assert a.paths[0] == 2 * 64


def test_a_film_edited_through_its_views_does_not_add():
    scene = rayfilm.load_builtin("cornell-box")
    a = rayfilm.render(scene, spp=1, res=8, device="cpu").film
    b = rayfilm.render(scene, spp=1, res=8, seed=1, device="cpu").film
    b.sums[3, 4, 1] = -1.0
    with pytest.raises(ValueError) as e:
        a.add(b)
    assert "pixel (4, 3)" in one_line(e)
    b = rayfilm.render(scene, spp=1, res=8, seed=1, device="cpu").film
    b.paths[0] = 1  # a count edited: the image four times brighter, no longer its samples'
    with pytest.raises(ValueError) as e:
        a.add(b)
    assert "counts 1 camera" in one_line(e)


def test_no_reader_waits_on_a_fifo(tmp_path):
    fifo = tmp_path / "f.exr"
    os.mkfifo(fifo)
    signal.alarm(20)  # a reader that blocks fails the test instead of hanging it
    try:
        for read in (rayfilm.read, rayfilm.info, rayfilm.Film.read, lambda p: rayfilm.load_file(p)):
            with pytest.raises(ValueError) as e:
                read(str(fifo))
            assert "not a regular file" in one_line(e)
    finally:
        signal.alarm(0)


def test_threads_the_system_refuses_are_an_error_not_an_abort():
    # under an address-space limit, as batch systems set one: a one-line RuntimeError
    code = (
        "import resource, rayfilm\n"
        "scene = rayfilm.load_builtin('cornell-box')\n"
        "resource.setrlimit(resource.RLIMIT_AS, (3 << 30, 3 << 30))\n"
        "try:\n"
        "    rayfilm.render(scene, spp=1, res=8, device='cpu', threads=4000)\n"
        "except RuntimeError as e:\n"
        "    print('refused:', e)\n"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert "refused: cannot start thread" in r.stdout and "native device's workers" in r.stdout, r.stdout


@pytest.mark.parametrize(
    "call,words",
    [
        (lambda: rayfilm.Film("a", 2), "width='a': expected a whole number"),
        (lambda: rayfilm.Film(2, 2, threads=True), "threads=True: expected a whole number"),
        (lambda: rayfilm.Film(2, 2).add(3), "Film.add: other=3: expected a rayfilm.Film"),
        (lambda: rayfilm.Film(2, 2).write(5), "not int"),
        (lambda: rayfilm.Film(2, 2).write("x.png", exposure="bright"), "exposure='bright': expected a number"),
        (lambda: rayfilm.Film(2, 2).write("x.exr", compression=3), "compression=3: expected a string"),
        (lambda: rayfilm.Film(2, 2).write("x.exr", metadata=[1]), "metadata=[1]: expected a dict"),
        (lambda: rayfilm.Film.read(5), "not int"),
        (lambda: rayfilm.write(np.zeros((2, 2, 3)), "x.exr", compression=None), "compression=None"),
    ],
)
def test_wrong_types_are_one_line_type_errors(tmp_path, monkeypatch, call, words):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(TypeError) as e:
        call()
    assert words in one_line(e)


def test_a_film_past_the_memory_is_refused_not_killed_later():
    # a 65535^2 film is 64 GiB: in memory it would be touched page by page as records land, and
    # the kernel's OOM killer, not an exception, would end the interpreter
    code = (
        "import rayfilm\n"
        "try:\n"
        "    rayfilm.Film(65535, 65535)\n"
        "except ValueError as e:\n"
        "    print('refused:', e)\n"
    )
    env = dict(os.environ, RAYFILM_HOST_MEMORY="4G")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60, env=env)
    assert "refused: a 65535x65535 film takes 65534 MiB, more than the 4096 MiB" in r.stdout, r.stdout + r.stderr


def test_a_time_budget_shorter_than_a_batch_still_renders_one():
    img = rayfilm.render(rayfilm.load_builtin("cornell-box"), spp=4096, res=32, time=1e-300, device="cpu")
    assert img.summary["stopped"] and img.summary["samples"] > 0 and float(img.sum()) > 0


def test_the_equal_time_benchmark_never_writes_over_what_it_reads(tmp_path):
    # bench/equal_time.py --json naming its reference (through another spelling) is refused
    # before any render, the reference untouched
    root = pathlib.Path(__file__).resolve().parents[2]
    ref = tmp_path / "ref.exr"
    ref.write_bytes((root / "tests/data/mitsuba/door.exr").read_bytes())
    before = ref.read_bytes()
    r = subprocess.run([sys.executable, str(root / "bench/equal_time.py"), "--reference", str(ref),
                        "--json", str(tmp_path / "." / "ref.exr")], capture_output=True, text=True, timeout=60)
    assert r.returncode == 1 and "that the benchmark reads" in r.stderr, r.stdout + r.stderr
    assert ref.read_bytes() == before

"""rayfilm from Python: Mitsuba 3 scene files rendered on any OpenCL device or the native CPU
device, with the image in host memory, into numpy arrays.

    import rayfilm
    scene = rayfilm.load_file("scene.xml", spp=64)
    img = rayfilm.render(scene, integrator="ibpt")   # numpy float32 (H, W, 3), linear radiance

The same C++ core as the ``rayfilm`` command: the same scene subset, the same checks and
messages, the same image for the same seed and samples on the same device.
"""

from __future__ import annotations

import math
import os
from typing import Any, Callable, Dict, List, Mapping, Optional, Tuple, Union

import numpy as np

from . import _rayfilm
from ._rayfilm import DeviceError, Film, Scene, SceneError

__all__ = [
    "DeviceError",
    "Film",
    "Image",
    "Scene",
    "SceneError",
    "builtin_names",
    "devices",
    "diff",
    "error_image",
    "info",
    "integrators",
    "load_builtin",
    "load_file",
    "read",
    "render",
    "write",
]

__version__ = "0.1.0"

PathLike = Union[str, "os.PathLike[str]"]
ArrayLike = Any  # anything numpy.asarray takes


class Image(np.ndarray):
    """A rendered image: a numpy float32 array of shape (height, width, 3), linear radiance,
    with the render's ``summary`` (a dict: throughput, time split, memory, record counts) and
    the ``film`` it was read from (render into it again to continue the render)."""

    summary: Dict[str, Any]
    film: Optional[Film]

    def __new__(cls, array: np.ndarray, summary: Optional[Dict[str, Any]] = None, film: Optional[Film] = None):
        obj = np.asarray(array).view(cls)
        obj.summary = summary if summary is not None else {}
        obj.film = film
        return obj

    def __array_finalize__(self, obj: Any) -> None:
        if obj is None:
            return
        self.summary = getattr(obj, "summary", {})
        self.film = getattr(obj, "film", None)


def devices() -> List[Dict[str, Any]]:
    """The devices rayfilm can render on: the native CPU device and every OpenCL device, each a
    dict (``index``, ``name``, ``kind``, ``type``, ``compute_units``, ``memory_bytes``, ``details``,
    ``default``, and ``spec``: the value of ``render(device=...)`` that picks it)."""
    return _rayfilm.devices()


def builtin_names() -> List[str]:
    """The built-in scenes ``load_builtin`` knows."""
    return _rayfilm.builtin_names()


def integrators() -> str:
    """The integrators ``render(integrator=...)`` takes."""
    return _rayfilm.integrator_names()


def _define(name: str, value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        if not math.isfinite(float(value)):
            raise ValueError(f"{name}={value!r}: a scene value must be finite")
        return repr(float(value))
    if isinstance(value, str):
        return value
    if isinstance(value, (tuple, list)) and all(isinstance(v, (int, float)) for v in value):
        return ", ".join(_define(name, v) for v in value)
    raise TypeError(f"{name}={value!r}: a scene value is a bool, number, string or a tuple of numbers")


def load_file(path: PathLike, **defaults: Any) -> Scene:
    """Loads a scene file: Mitsuba 3 XML (the subset in rayfilm's docs/guide/scenes.md), or an OBJ or PLY mesh to
    look at. Keyword arguments set the file's ``<default>`` values, as ``mitsuba.load_file`` does::

        scene = rayfilm.load_file("cbox.xml", spp=64, res=256)

    Raises SceneError (with ``.file`` and ``.line``) for bad content, ValueError for a file that
    is missing or of an unknown format."""
    return _rayfilm.load_file(os.fspath(path), {k: _define(k, v) for k, v in defaults.items()})


def load_builtin(name: str = "cornell-teapot") -> Scene:
    """A built-in scene (``builtin_names()`` lists them)."""
    return _rayfilm.load_builtin(name)


def _finite(name: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise TypeError(f"{name}={value!r}: expected a number")
    if not math.isfinite(float(value)):
        raise ValueError(f"{name}={value!r}: expected a finite number")
    return float(value)


def _whole(name: str, value: Any, lo: int, hi: int) -> Optional[int]:
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise TypeError(f"{name}={value!r}: expected a whole number")
    if not lo <= int(value) <= hi:
        raise ValueError(f"{name}={value}: expected a whole number from {lo} to {hi}")
    return int(value)


def _res(res: Any) -> Optional[Tuple[int, int]]:
    if res is None:
        return None
    if isinstance(res, (int, np.integer)) and not isinstance(res, bool):
        w = h = _whole("res", res, 1, 65535)
    elif isinstance(res, (tuple, list)) and len(res) == 2:
        w = _whole("res", res[0], 1, 65535)
        h = _whole("res", res[1], 1, 65535)
    else:
        raise TypeError(f"res={res!r}: expected a size (square) or a (width, height) pair")
    return (w, h)


def render(
    scene: Scene,
    integrator: Optional[str] = None,
    spp: Optional[int] = None,
    samples: Optional[int] = None,
    seed: Optional[int] = None,
    device: Union[str, int, None] = None,
    *,
    res: Union[int, Tuple[int, int], None] = None,
    max_depth: Optional[int] = None,
    rr_depth: Optional[int] = None,
    film: Optional[Film] = None,
    progress: Union[Callable[[int, int], Optional[bool]], bool, None] = None,
    time: Optional[float] = None,
    threads: Optional[int] = None,
    hide_emitters: bool = False,
    filter: Optional[str] = None,
    large_step: Optional[float] = None,
    bootstrap_samples: Optional[int] = None,
    chains: Optional[int] = None,
    batch: Optional[int] = None,
    image_sampler: Optional[str] = None,
    morton: bool = True,
) -> Image:
    """Renders ``scene`` and returns the image: an ``Image`` (a numpy float32 array of shape
    (height, width, 3), linear radiance) whose ``.summary`` dict holds the render's statistics
    and ``.film`` the film it was read from.

    Every option left out takes the scene file's value (its ``<integrator>``, ``<sampler>``,
    ``<film>``) where it gives one, else rayfilm's default, as on the command line:

    - integrator: ``pt``, ``lt``, ``ibpt``, ``pssmlt`` or ``mmlt`` (default pt).
    - spp (samples per pixel, default 16) or samples (the total over the image).
    - seed (default 0); the same seed and samples give the same image on the same device.
    - device: ``"cpu"`` (the native CPU device), an index of ``devices()``, ``"all"``,
      or a list such as ``"0,cpu"``; default the first GPU, else the native device.
    - res: the film's size, an int (square) or (width, height); default the scene's.
    - max_depth (-1: unlimited), rr_depth (Russian roulette from this depth; default none).
    - film: a ``Film`` to add into. A film that holds samples of the same render (same scene,
      integrator, size, depths, seed) is continued with the next samples: two renders of 8 spp
      into one film are one render of 16 spp.
    - progress: ``progress(done, total)``, called on this thread about every 50 ms and once at
      the end; return False to stop the render (the image then holds the samples done, and
      ``summary["stopped"]`` is True). ``True`` prints the command line's progress line.
    - time: a time budget in seconds (the render stops at the next batch after it).
    - threads: the native device's threads (default every usable core).
    - hide_emitters, filter (box, tent, gaussian), image_sampler (sobol, random), morton,
      batch; large_step, bootstrap_samples, chains for pssmlt and mmlt: as the command line's
      options of those names.

    Ctrl-C stops the render at its next batch and raises KeyboardInterrupt, whose ``.film``
    (and ``.image``) hold what was done. Raises ValueError for options that cannot work,
    DeviceError when a device fails.
    """
    if not isinstance(scene, Scene):
        raise TypeError("render: scene must be a rayfilm.Scene (from load_file or load_builtin)")
    if film is not None and not isinstance(film, Film):
        raise TypeError("render: film must be a rayfilm.Film")
    callback = None
    if callable(progress):
        callback = progress
    elif progress not in (None, False, True):
        raise TypeError("progress: expected a callable progress(done, total), True or None")
    if time is not None:
        if isinstance(time, bool) or not isinstance(time, (int, float)) or not math.isfinite(time) or time <= 0:
            raise ValueError(f"time={time!r}: expected a duration in seconds, more than 0")
    if large_step is not None and (isinstance(large_step, bool) or not isinstance(large_step, (int, float))):
        raise TypeError(f"large_step={large_step!r}: expected a number")
    for name, value in (("integrator", integrator), ("filter", filter), ("image_sampler", image_sampler)):
        if value is not None and not isinstance(value, str):
            raise TypeError(f"{name}={value!r}: expected a string")
    dev = "" if device is None else str(_whole("device", device, 0, 2**31 - 1)) if not isinstance(device, str) else device
    out_film, summary = _rayfilm.render(
        scene,
        integrator=integrator,
        spp=_whole("spp", spp, 0, 2**64 - 1),
        samples=_whole("samples", samples, 0, 2**64 - 1),
        res=_res(res),
        max_depth=_whole("max_depth", max_depth, -1, 2**31 - 1),
        rr_depth=_whole("rr_depth", rr_depth, 0, 2**31 - 1),
        seed=_whole("seed", seed, 0, 2**32 - 1),
        device=dev,
        threads=_whole("threads", threads, 0, 4096),
        film=film,
        progress=callback,
        print_progress=progress is True,
        time=None if time is None else float(time),
        hide_emitters=bool(hide_emitters),
        filter=filter or "",
        large_step=None if large_step is None else float(large_step),
        bootstrap_samples=_whole("bootstrap_samples", bootstrap_samples, 0, 2**64 - 1),
        chains=_whole("chains", chains, 0, 2**32 - 1),
        batch=_whole("batch", batch, 0, 2**32 - 1),
        image_sampler=image_sampler,
        morton=bool(morton),
    )
    image = Image(out_film.image(), summary, out_film)
    if summary.get("interrupted"):
        stop = KeyboardInterrupt("rayfilm.render: interrupted; the exception's .film and .image hold what was done")
        stop.film = out_film  # type: ignore[attr-defined]
        stop.image = image  # type: ignore[attr-defined]
        raise stop
    return image


def _array(img: ArrayLike) -> np.ndarray:
    if isinstance(img, Film):
        return img.image()
    a = np.ascontiguousarray(img, dtype=np.float32)
    if a.ndim != 3 or a.shape[2] != 3:
        raise ValueError(f"an image is an array of shape (height, width, 3), not {a.shape}")
    return a


def write(
    image: Union[ArrayLike, Film],
    path: PathLike,
    exposure: float = 0.0,
    compression: str = "zip",
    half: bool = False,
    metadata: Optional[Mapping[str, str]] = None,
) -> None:
    """Writes an image (an array of shape (H, W, 3), linear) or a Film as .exr (float32, or half
    with ``half=True``; ``compression`` as the command line's --exr-compression), .pfm or .png
    (sRGB, scaled by 2**exposure), through the command line's writers: a partial file renamed
    into place, so ``path`` never holds half an image. A Film of one render writes an EXR that
    ``rayfilm merge`` and ``Film.read`` take."""
    meta = {str(k): str(v) for k, v in (metadata or {}).items()}
    exposure = _finite("exposure", exposure)
    if abs(exposure) > 64:
        raise ValueError(f"exposure={exposure!r}: at most 64 stops either way (beyond, every pixel is white or black)")
    if not isinstance(compression, str):
        raise TypeError(f"compression={compression!r}: expected a string such as 'zip'")
    if isinstance(image, Film):
        image.write(os.fspath(path), exposure, compression, bool(half), meta)
        return
    # an Image of a render keeps its film: never written over a file its scene was read from
    source = image.film if isinstance(image, Image) else None
    _rayfilm.write_image(_array(image), os.fspath(path), exposure, compression, bool(half), meta, source)


def read(path: PathLike) -> np.ndarray:
    """Reads an image as linear RGB, a numpy float32 array of shape (H, W, 3): an EXR or PFM as
    stored (negative and non-finite values kept), 8- and 16-bit formats decoded from sRGB."""
    return _rayfilm.read_image(os.fspath(path))


def info(path: PathLike) -> Dict[str, Any]:
    """What ``rayfilm info`` shows of an image file: size, format, channels and compression, and
    an EXR's string attributes (rayfilm's metadata among them)."""
    return _rayfilm.image_info(os.fspath(path))


def _image(x: Union[ArrayLike, PathLike, Film]) -> np.ndarray:
    if isinstance(x, (str, os.PathLike)):
        return read(x)
    return _array(x)


def diff(a: Union[ArrayLike, PathLike, Film], b: Union[ArrayLike, PathLike, Film]) -> Dict[str, Any]:
    """The differences of ``a`` from the reference ``b`` (arrays, films or image files), as
    ``rayfilm diff`` reports them: mean_a, mean_b, mean_abs, rmse, relmse (mean (a-b)^2 /
    (b^2 + 0.01)), max_abs and where (max_at: row, column, channel), values, differing."""
    return _rayfilm.diff(_image(a), _image(b))


def error_image(a: Union[ArrayLike, PathLike, Film], b: Union[ArrayLike, PathLike, Film], scale: float = 0.0) -> np.ndarray:
    """The false-colour error image of ``rayfilm diff --error-image``: each pixel's mean |a - b|
    over its channels divided by ``scale`` (0: by the largest), through a black-blue-red-yellow-
    white ramp, as linear RGB (write it as a PNG)."""
    scale = _finite("scale", scale)
    if scale < 0:
        raise ValueError(f"scale={scale!r}: expected 0 (the largest error) or a positive number")
    return _rayfilm.error_image(_image(a), _image(b), scale)

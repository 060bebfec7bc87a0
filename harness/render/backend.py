"""Choice of the offscreen OpenGL backend (``MUJOCO_GL``) before MuJoCo is imported.

MuJoCo reads ``MUJOCO_GL`` once, when ``mujoco`` is imported, so a process can use one backend
only. Each candidate is therefore probed in a subprocess (import MuJoCo with that backend,
render a 16×16 image, check it is not black); the first that works is written to
``os.environ["MUJOCO_GL"]`` of this process, which must not have imported ``mujoco`` yet.

This module never imports MuJoCo.
"""

from __future__ import annotations

import os
import subprocess
import sys

#: Offscreen backends that work without a display, in the order ``auto`` tries them.
BACKENDS = ("egl", "osmesa")

#: Debian packages that provide each backend's libraries.
DEBIAN_PACKAGES = {
    "egl": "libegl1 libegl-mesa0 libgl1-mesa-dri",
    "osmesa": "libosmesa6",
}

#: Time allowed for one probe subprocess [s] (importing MuJoCo and one tiny frame take ~1 s).
PROBE_TIMEOUT = 60.0

_PROBE = """
import mujoco
m = mujoco.MjModel.from_xml_string(
    "<mujoco><worldbody><light pos='0 0 3'/><geom type='sphere' size='1'/></worldbody></mujoco>"
)
d = mujoco.MjData(m)
mujoco.mj_forward(m, d)
with mujoco.Renderer(m, 16, 16) as r:
    r.update_scene(d)
    img = r.render()
if img.shape != (16, 16, 3) or int(img.max()) == 0:
    raise SystemExit(f"probe rendered a blank image (shape {img.shape}, max {int(img.max())})")
"""


class BackendError(RuntimeError):
    """No requested offscreen OpenGL backend can be used in this process."""


def probe(name: str, timeout: float = PROBE_TIMEOUT) -> str | None:
    """Try backend ``name`` in a subprocess: None if it renders, else its failure message."""
    env = dict(os.environ, MUJOCO_GL=name)
    try:
        proc = subprocess.run(
            [sys.executable, "-c", _PROBE],
            env=env,
            capture_output=True,
            text=True,
            timeout=timeout,
        )
    except subprocess.TimeoutExpired:
        return f"the probe did not finish within {timeout:g} s"
    if proc.returncode == 0:
        return None
    lines = [ln.strip() for ln in proc.stderr.splitlines() if ln.strip()]
    return lines[-1] if lines else f"the probe exited with status {proc.returncode}"


def loaded_backend() -> str | None:
    """The backend of the ``mujoco`` already imported in this process (None: not imported).

    Read from the module of MuJoCo's ``GLContext`` class (``mujoco.egl``, ``mujoco.osmesa``,
    ``mujoco.glfw``, ...); ``"unavailable"`` when MuJoCo found no usable backend at import.
    """
    if "mujoco" not in sys.modules:
        return None
    for mod_name in ("mujoco.rendering.classic.gl_context", "mujoco.gl_context"):
        gl = sys.modules.get(mod_name)
        if gl is None:
            continue
        cls = getattr(gl, "GLContext", None)
        if cls is None:
            return "disabled"
        parts = getattr(cls, "__module__", "").split(".")
        if len(parts) == 2 and parts[0] == "mujoco":
            return parts[1]
        return "unavailable"
    return "unknown"


def _failure_report(requested: str, failures: dict[str, str]) -> str:
    tried = ", ".join(failures)
    lines = [f"no offscreen OpenGL backend works (--backend {requested}; tried {tried}):"]
    for name, message in failures.items():
        lines.append(f"  {name}: {message}")
        lines.append(f"    on Debian install: apt-get install {DEBIAN_PACKAGES[name]}")
    platform = os.environ.get("PYOPENGL_PLATFORM")
    if platform:
        lines.append(
            f"  note: PYOPENGL_PLATFORM={platform!r} is set; it must be unset or equal to the "
            "backend's name"
        )
    return "\n".join(lines)


def use_backend(requested: str = "auto", timeout: float = PROBE_TIMEOUT) -> str:
    """Select the backend (``auto``, ``egl`` or ``osmesa``), probe it and set ``MUJOCO_GL``.

    ``auto`` tries :data:`BACKENDS` in order. Returns the backend used. Raises
    :class:`BackendError` naming every backend tried, its failure message and the Debian
    packages that provide it, or when ``mujoco`` was already imported with another backend.
    """
    if requested != "auto" and requested not in BACKENDS:
        raise BackendError(
            f"backend {requested!r}: expected one of {', '.join(('auto', *BACKENDS))}"
        )
    loaded = loaded_backend()
    if loaded is None:
        candidates = BACKENDS if requested == "auto" else (requested,)
    elif loaded == requested or (requested == "auto" and loaded in BACKENDS):
        candidates = (loaded,)
    else:
        raise BackendError(
            f"backend {requested!r}: mujoco was already imported in this process with the "
            f"{loaded!r} OpenGL backend, and MUJOCO_GL is read only at that import; choose the "
            "backend before anything imports mujoco (or set MUJOCO_GL before starting Python)"
        )
    failures: dict[str, str] = {}
    for name in candidates:
        message = probe(name, timeout)
        if message is None:
            os.environ["MUJOCO_GL"] = name
            return name
        failures[name] = message
    raise BackendError(_failure_report(requested, failures))

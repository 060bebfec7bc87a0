"""Offscreen rendering of the simulated push: videos, stills and stick figures.

Never import MuJoCo before the backend is chosen (MuJoCo reads ``MUJOCO_GL`` once, at import):

* pure, no MuJoCo: :mod:`~harness.render.backend` (chooses and probes EGL or OSMesa),
  :mod:`~harness.render.options` (checked rendering options), :mod:`~harness.render.timing`
  (video time against simulation time), :mod:`~harness.render.forces` (the drawn force vectors
  and their colours), :mod:`~harness.render.overlay` (text and legend);
* :mod:`~harness.render.stick` draws Fig. 2-like stick figures with matplotlib (it uses
  MuJoCo's kinematics of a replay that already exists, no OpenGL);
* :mod:`~harness.render.renderer` (the ``mujoco.Renderer`` context manager, scene arrows) and
  :mod:`~harness.render.video` (MP4, PNG, frames CSV) import MuJoCo: import them only after
  :func:`harness.render.backend.use_backend`.

This package imports nothing heavy at import time.
"""

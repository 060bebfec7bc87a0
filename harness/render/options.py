"""Rendering options and their checks (pure: usable before the OpenGL backend is chosen)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

#: Largest frame side accepted [px] (a common GL_MAX_RENDERBUFFER_SIZE floor is 8192).
MAX_SIZE = 8192
#: Smallest frame side accepted [px].
MIN_SIZE = 16
#: Arrow length per newton [m/N]: 100 N is drawn 0.4 m long (the rim radius is 0.28 m).
ARROW_SCALE = 0.004


class RenderError(ValueError):
    """A rendering option is out of range, or the scene cannot take another geom."""


def check_size(width: int, height: int) -> None:
    """Frame size rules: integers in [MIN_SIZE, MAX_SIZE], even (H.264 with 4:2:0 chroma)."""
    for name, value in (("width", width), ("height", height)):
        if isinstance(value, bool) or not isinstance(value, int | np.integer):
            raise RenderError(f"{name} = {value!r}: expected an integer number of pixels")
        if not MIN_SIZE <= value <= MAX_SIZE:
            raise RenderError(f"{name} = {value} px: must lie in [{MIN_SIZE}, {MAX_SIZE}] px")
        if value % 2:
            raise RenderError(
                f"{name} = {value} px: must be even (H.264 video with 4:2:0 chroma subsampling)"
            )


@dataclass(frozen=True)
class RenderOptions:
    """Frame size [px], frame rate [1/s], slow motion (None: default), camera, arrow scale [m/N]."""

    width: int = 640
    height: int = 480
    fps: float = 60.0
    slowmo: float | None = None
    camera: str = "side"
    arrow_scale: float = ARROW_SCALE
    shadows: bool = True

    def check(self) -> None:
        """RenderError naming the option, its value and the limit, for any bad value."""
        check_size(self.width, self.height)
        for name in ("fps", "arrow_scale"):
            value = getattr(self, name)
            if not (isinstance(value, int | float) and math.isfinite(value) and value > 0):
                raise RenderError(f"{name} = {value!r}: must be a finite number > 0")
        if self.slowmo is not None and not (math.isfinite(self.slowmo) and self.slowmo > 0):
            raise RenderError(f"slowmo = {self.slowmo!r}: must be a finite number > 0")

"""Text drawn into the video frames: the readout box (speed, φ, FEF, time) and the legend.

Drawn with Pillow (a dependency of matplotlib) in matplotlib's bundled DejaVu Sans, which has
the Greek letters. The legend is rendered once and blended into each frame with NumPy; the
readout box costs one ``ImageDraw.text`` call per line. Never imports MuJoCo.
"""

from __future__ import annotations

from collections.abc import Sequence
from functools import lru_cache
from pathlib import Path

import numpy as np
from numpy.typing import NDArray
from PIL import Image, ImageDraw, ImageFont

from harness.render.forces import ForceStyle

#: Darkening factor of the boxes behind the text (0: black, 1: transparent).
BOX_SHADE = 0.35


@lru_cache(maxsize=8)
def font(size: int) -> ImageFont.FreeTypeFont:
    """DejaVu Sans at ``size`` px from matplotlib's data directory."""
    import matplotlib

    path = Path(matplotlib.get_data_path()) / "fonts" / "ttf" / "DejaVuSans.ttf"
    return ImageFont.truetype(str(path), size)


def font_size(height: int) -> int:
    """Text height for a frame ``height`` px tall [px]: 1/30 of the frame, at least 7 px."""
    return max(7, round(height / 30))


def _text_size(f: ImageFont.FreeTypeFont, text: str) -> tuple[int, int]:
    left, top, right, bottom = f.getbbox(text)
    return right - left, bottom - top


class Overlay:
    """Readout box (top left) and legend (top right) for frames of ``width``×``height`` px."""

    def __init__(
        self,
        width: int,
        height: int,
        styles: Sequence[ForceStyle],
        footer: Sequence[str] = (),
    ) -> None:
        self.width = width
        self.height = height
        self.size = font_size(height)
        self.font = font(self.size)
        self.pad = max(2, self.size // 3)
        self.line = round(1.3 * self.size)
        self._legend_rgb, self._legend_alpha = self._legend(styles, footer)

    def _legend(
        self, styles: Sequence[ForceStyle], footer: Sequence[str]
    ) -> tuple[NDArray, NDArray]:
        swatch = self.size
        labels = [s.label for s in styles]
        text_w = max(_text_size(self.font, t)[0] for t in [*labels, *footer])
        w = min(self.width, 3 * self.pad + swatch + text_w)
        h = min(self.height, 2 * self.pad + self.line * (len(labels) + len(footer)))
        img = Image.new("RGBA", (w, h), (0, 0, 0, round(255 * (1 - BOX_SHADE))))
        draw = ImageDraw.Draw(img)
        y = self.pad
        for s in styles:
            draw.rectangle(
                [self.pad, y + 1, self.pad + swatch - 1, y + swatch - 1], fill=(*s.rgb255, 255)
            )
            draw.text(
                (2 * self.pad + swatch, y), s.label, font=self.font, fill=(255, 255, 255, 255)
            )
            y += self.line
        for t in footer:
            draw.text((self.pad, y), t, font=self.font, fill=(230, 230, 230, 255))
            y += self.line
        a = np.asarray(img, dtype=np.float32)
        return a[..., :3], a[..., 3:] / 255.0

    def draw(self, frame: NDArray[np.uint8], lines: Sequence[str]) -> NDArray[np.uint8]:
        """Frame (H, W, 3) uint8 with the readout ``lines`` and the legend drawn in."""
        out = np.array(frame, dtype=np.uint8, copy=True)
        lh, lw = self._legend_alpha.shape[:2]
        region = out[:lh, self.width - lw :].astype(np.float32)
        blended = region * (1 - self._legend_alpha) + self._legend_rgb * self._legend_alpha
        out[:lh, self.width - lw :] = blended.astype(np.uint8)
        if lines:
            text_w = max(_text_size(self.font, t)[0] for t in lines)
            w = min(self.width, 2 * self.pad + text_w)
            h = min(self.height, 2 * self.pad + self.line * len(lines))
            out[:h, :w] = (out[:h, :w] * BOX_SHADE).astype(np.uint8)
            img = Image.fromarray(out)
            draw = ImageDraw.Draw(img)
            for k, t in enumerate(lines):
                draw.text(
                    (self.pad, self.pad + k * self.line), t, font=self.font, fill=(255, 255, 255)
                )
            out = np.asarray(img)
        return out

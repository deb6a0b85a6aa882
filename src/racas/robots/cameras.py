"""Camera preprocessing declared in the profile: crop, then resize/upscale."""

from __future__ import annotations

from dataclasses import replace

from PIL import Image

from racas.config.profile import CameraDef
from racas.robots.base import Frame


def preprocess(frame: Frame, camera: CameraDef) -> Frame:
    """Apply the camera's crop and resize to a raw frame (returns a new Frame)."""
    image = frame.image.convert("RGB")
    if camera.crop is not None:
        c = camera.crop
        image = image.crop((c.x, c.y, c.x + c.width, c.y + c.height))
    if camera.resize is not None and tuple(camera.resize) != image.size:
        image = image.resize(tuple(camera.resize), Image.Resampling.LANCZOS)
    return replace(frame, image=image)

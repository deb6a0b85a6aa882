"""Offscreen camera rendering: RGB frames, segmentation, and ground truth from segmentation."""

from __future__ import annotations

from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from typing import Any, TypeVar

import numpy as np

from racas.config.profile import CameraDef
from racas.robots.mujoco._gl import mujoco
from racas.robots.mujoco.scene import Instance, Scene
from racas.robots.mujoco.settings import RenderSettings

T = TypeVar("T")
GEOM = int(mujoco.mjtObj.mjOBJ_GEOM)
FLAGS = mujoco.mjtRndFlag


@dataclass
class View:
    """One profile camera: its MJCF id, native size, crop box and segmentation scale."""

    name: str
    cam_id: int
    size: tuple[int, int]
    crop: tuple[int, int, int, int]  # x, y, width, height in native pixels
    seg_scale: float

    def seg_size(self, full: bool) -> tuple[int, int]:
        scale = 1.0 if full else self.seg_scale
        return max(1, round(self.size[0] * scale)), max(1, round(self.size[1] * scale))


class Cameras:
    """Renders the profile's cameras. All GL work runs on one private thread, because a GL
    context may be current in one thread only and the loop calls us from a thread pool."""

    def __init__(self, scene: Scene, cameras: list[CameraDef], render: RenderSettings):
        self.scene, self.render_settings = scene, render
        self.views = [self._view(i, c) for i, c in enumerate(cameras)]
        vis = scene.model.vis
        vis.global_.offwidth = max([vis.global_.offwidth] + [v.size[0] for v in self.views])
        vis.global_.offheight = max([vis.global_.offheight] + [v.size[1] for v in self.views])
        vis.quality.offsamples = 4 if render.antialias else 0
        self.option = mujoco.MjvOption()
        self.option.sitegroup[:] = 0  # sites are markers for physics, never seen by a camera
        self._renderers: dict[tuple[int, int], Any] = {}
        self._gl: ThreadPoolExecutor | None = ThreadPoolExecutor(1, thread_name_prefix="racas-gl")
        self.geom_instance = np.full(scene.model.ngeom + 1, -1, dtype=np.int32)
        for k, inst in enumerate(scene.instances):
            self.geom_instance[inst.geoms] = k

    def _view(self, index: int, camera: CameraDef) -> View:
        source = camera.source or camera.name
        cam_id = self.scene.id("camera", source, f"cameras[{index}].source")
        width, height = camera.resolution
        c = camera.crop
        crop = (c.x, c.y, c.width, c.height) if c else (0, 0, width, height)
        scale = min(1.0, self.render_settings.segmentation_max_side / max(crop[2], crop[3]))
        return View(camera.name, cam_id, (width, height), crop, scale)

    def view(self, name: str) -> View:
        return next(v for v in self.views if v.name == name)

    # -- GL thread --
    def _on_gl(self, fn: Callable[[], T]) -> T:
        if self._gl is None:
            raise RuntimeError("the cameras are closed")
        return self._gl.submit(fn).result()

    def _renderer(self, size: tuple[int, int]):
        if size not in self._renderers:
            renderer = mujoco.Renderer(self.scene.model, height=size[1], width=size[0])
            flags, rs = renderer.scene.flags, self.render_settings
            flags[FLAGS.mjRND_SHADOW] = rs.shadows
            flags[FLAGS.mjRND_REFLECTION] = rs.reflections
            flags[FLAGS.mjRND_SKYBOX] = rs.skybox
            flags[FLAGS.mjRND_FOG] = rs.fog
            flags[FLAGS.mjRND_HAZE] = False
            self._renderers[size] = renderer
        return self._renderers[size]

    def _draw(self, view: View, size: tuple[int, int], segment: bool) -> np.ndarray:
        renderer = self._renderer(size)
        if segment:
            renderer.enable_segmentation_rendering()
        else:
            renderer.disable_segmentation_rendering()
        renderer.update_scene(self.scene.data, camera=view.cam_id, scene_option=self.option)
        return renderer.render()

    # -- public --
    def rgb(self, name: str) -> np.ndarray:
        """The camera's image at its native resolution, (height, width, 3) uint8."""
        view = self.view(name)
        return self._on_gl(lambda: self._draw(view, view.size, segment=False))

    def geom_ids(self, name: str, full: bool = False) -> np.ndarray:
        """Per-pixel geom id (-1 for none) over the camera's crop, at the segmentation scale
        (or native when ``full``)."""
        view = self.view(name)
        size = view.seg_size(full)
        seg = self._on_gl(lambda: self._draw(view, size, segment=True))
        scale_x, scale_y = size[0] / view.size[0], size[1] / view.size[1]
        x, y, w, h = view.crop
        x0, y0 = round(x * scale_x), round(y * scale_y)
        x1, y1 = max(x0 + 1, round((x + w) * scale_x)), max(y0 + 1, round((y + h) * scale_y))
        seg = seg[y0:y1, x0:x1]
        return np.where(seg[..., 1] == GEOM, seg[..., 0], -1)

    def share(self, name: str, instances: list[Instance], full: bool = False) -> float:
        """Fraction of the (cropped) image covered by the instances' geoms."""
        ids = self.geom_ids(name, full)
        geoms = [g for inst in instances for g in inst.geoms]
        return float(np.isin(ids, geoms).sum()) / ids.size if geoms else 0.0

    def ground_truth(self, name: str) -> dict[str, Any]:
        """What the camera shows of the named objects: share, place in the image, distance."""
        ids = self.geom_ids(name)
        height, width = ids.shape
        inst = self.geom_instance[np.where(ids >= 0, ids, -1)]
        count = len(self.scene.instances)
        flat = inst.ravel()
        keep = flat >= 0
        ys, xs = np.divmod(np.flatnonzero(keep), width)
        labels = flat[keep]
        pixels = np.bincount(labels, minlength=count)
        sum_x = np.bincount(labels, weights=xs + 0.5, minlength=count)
        sum_y = np.bincount(labels, weights=ys + 0.5, minlength=count)
        cam_pos = self.scene.data.cam_xpos[self.view(name).cam_id]
        objects = []
        for k in np.argsort(-pixels):
            share = pixels[k] / ids.size
            if pixels[k] == 0 or share < self.render_settings.min_report_share:
                continue
            seen = set(np.unique(ids.ravel()[keep][labels == k]).tolist())
            objects.append(_describe(self.scene, self.scene.instances[k], share,
                                     sum_x[k] / pixels[k] / width, sum_y[k] / pixels[k] / height,
                                     cam_pos, seen))
        return {"objects": objects}

    def close(self) -> None:
        if self._gl is None:
            return
        gl, self._gl = self._gl, None

        def free() -> None:
            for renderer in self._renderers.values():
                renderer.close()
            self._renderers.clear()

        gl.submit(free).result()
        gl.shutdown(wait=True)


def _describe(scene: Scene, inst: Instance, share: float, cx: float, cy: float,
              cam_pos: np.ndarray, geoms: set[int]) -> dict[str, Any]:
    distance = min(float(np.linalg.norm(scene.data.geom_xpos[g] - cam_pos)) for g in geoms)
    return {
        "name": inst.name,
        "pixel_share": round(float(share), 5),
        "horizontal": "left" if cx < 1 / 3 else "right" if cx > 2 / 3 else "center",
        "vertical": "top" if cy < 1 / 3 else "bottom" if cy > 2 / 3 else "middle",
        "distance_m": round(distance, 2),
    }

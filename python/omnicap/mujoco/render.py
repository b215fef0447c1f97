"""Offscreen rendering of a push (``--render DIR``): a filmstrip PNG (a frame
every 50 ms, footprints and the ICP drawn on the ground) and an MP4.

Needs an OpenGL context: ``MUJOCO_GL=egl`` headless. The MP4 needs
``imageio-ffmpeg`` (PyPI); without it only the PNG is written.
"""

from __future__ import annotations

import struct
import zlib
from pathlib import Path
from typing import Optional

import mujoco
import numpy as np

FILMSTRIP_PERIOD_S = 0.05
VIDEO_FPS = 50


def write_png(path: Path, rgb: np.ndarray) -> None:
    """A minimal PNG encoder (8-bit RGB, no filtering)."""
    h, w, _ = rgb.shape
    raw = b"".join(b"\x00" + rgb[y].astype(np.uint8).tobytes() for y in range(h))

    def chunk(tag: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + tag + data + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF)

    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)) + chunk(b"IDAT", zlib.compress(raw, 6)) + chunk(b"IEND", b"")
    path.write_bytes(png)


class Recorder:
    """Renders frames of a ``Robot`` with footprints and the ICP marked on the floor."""

    def __init__(self, robot, out_dir: Path, width: int = 320, height: int = 240) -> None:
        self.robot = robot
        self.out = Path(out_dir)
        self.out.mkdir(parents=True, exist_ok=True)
        self.renderer = mujoco.Renderer(robot.model, height, width)
        self.cam = mujoco.MjvCamera()
        # framed for the in-house humanoid, scaled by leg length for another robot
        desc = getattr(robot, "desc", None)
        self.scale = 1.0 if desc is None else desc.leg_length_m / 0.255
        self.cam.distance = 1.1 * self.scale
        self.cam.azimuth = 150.0
        self.cam.elevation = -25.0
        self.strip: list[np.ndarray] = []
        self.video: list[np.ndarray] = []
        self.next_strip = 0.0
        self.next_video = 0.0

    def _marker(self, pos, size, rgba, kind=mujoco.mjtGeom.mjGEOM_CYLINDER) -> None:
        scn = self.renderer.scene
        if scn.ngeom >= scn.maxgeom:
            return
        g = scn.geoms[scn.ngeom]
        mujoco.mjv_initGeom(g, kind, np.asarray(size, dtype=float), np.asarray(pos, dtype=float), np.eye(3).flatten(), np.asarray(rgba, dtype=np.float32))
        scn.ngeom += 1

    def frame(self, t: float, icp_xy, landings) -> None:
        if t + 1e-9 < min(self.next_strip, self.next_video):
            return
        com = self.robot.com()
        self.cam.lookat[:] = [com[0], com[1], 0.2 * self.scale]
        self.renderer.update_scene(self.robot.data, self.cam)
        for lx, ly in landings:
            self._marker([lx, ly, 0.001], [0.04 * self.scale, 0.04 * self.scale, 0.001], [0.1, 0.6, 1.0, 0.6])
        self._marker([icp_xy[0], icp_xy[1], 0.003], [0.012, 0.012, 0.002], [1.0, 0.1, 0.1, 1.0])
        img = self.renderer.render()
        if t + 1e-9 >= self.next_strip:
            self.strip.append(img.copy())
            self.next_strip += FILMSTRIP_PERIOD_S
        if t + 1e-9 >= self.next_video:
            self.video.append(img.copy())
            self.next_video += 1.0 / VIDEO_FPS

    def finish(self, per_row: int = 10) -> dict:
        files: dict[str, Optional[str]] = {"filmstrip_png": None, "mp4": None}
        if self.strip:
            h, w, _ = self.strip[0].shape
            rows = (len(self.strip) + per_row - 1) // per_row
            sheet = np.full((rows * h, per_row * w, 3), 255, dtype=np.uint8)
            for i, img in enumerate(self.strip):
                r, c = divmod(i, per_row)
                sheet[r * h : (r + 1) * h, c * w : (c + 1) * w] = img
            p = self.out / "filmstrip.png"
            write_png(p, sheet)
            files["filmstrip_png"] = str(p)
        try:
            import imageio_ffmpeg
        except ImportError:
            files["mp4_skipped"] = "imageio-ffmpeg is not installed"
            return files
        if self.video:
            h, w, _ = self.video[0].shape
            p = self.out / "push.mp4"
            writer = imageio_ffmpeg.write_frames(str(p), (w, h), fps=VIDEO_FPS, macro_block_size=8)
            writer.send(None)
            for img in self.video:
                writer.send(np.ascontiguousarray(img))
            writer.close()
            files["mp4"] = str(p)
        return files

"""Render a PNG of RH-2 standing, with MuJoCo's offscreen renderer.

Usage: ``MUJOCO_GL=egl python scripts/render_robot.py [--out rh2_standing.png]``
(or ``MUJOCO_GL=osmesa`` for software rendering).

System packages (Debian/Ubuntu): ``libegl1`` plus a GPU or Mesa EGL driver
(``libegl-mesa0 libgl1-mesa-dri``) for EGL, or ``libosmesa6`` for OSMesa. The test suite
does not need any of them.
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "egl")

import mujoco  # noqa: E402  (MUJOCO_GL must be set before the import)
import numpy as np  # noqa: E402

from rh2_sim.robot import SCENE_PATH  # noqa: E402

WIDTH, HEIGHT = 960, 1080


def render(out: Path) -> Path:
    """Write the standing robot seen from the front-left to ``out``; returns ``out``."""
    model = mujoco.MjModel.from_xml_path(str(SCENE_PATH))
    model.vis.global_.offwidth, model.vis.global_.offheight = WIDTH, HEIGHT
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("stand").id)  # the walk's stance
    mujoco.mj_forward(model, data)
    camera = mujoco.MjvCamera()
    camera.lookat[:] = [0.0, 0.0, 0.55]
    camera.distance, camera.azimuth, camera.elevation = 2.2, 145.0, -24.0
    options = mujoco.MjvOption()
    options.geomgroup[:] = [1, 1, 0, 0, 0, 0]  # visuals only: no sole boxes, no sites
    with mujoco.Renderer(model, HEIGHT, WIDTH) as renderer:
        renderer.update_scene(data, camera, options)
        pixels = renderer.render()
    _write_png(out, pixels)
    return out


def _write_png(path: Path, rgb: np.ndarray) -> None:
    import zlib

    h, w, _ = rgb.shape
    raw = b"".join(b"\x00" + rgb[row].tobytes() for row in range(h))

    def chunk(tag: bytes, body: bytes) -> bytes:
        return (len(body).to_bytes(4, "big") + tag + body
                + zlib.crc32(tag + body).to_bytes(4, "big"))

    header = w.to_bytes(4, "big") + h.to_bytes(4, "big") + bytes([8, 2, 0, 0, 0])
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header)
                     + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("rh2_standing.png"))
    args = parser.parse_args(argv)
    print(f"wrote {render(args.out)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

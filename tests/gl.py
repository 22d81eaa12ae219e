"""A fixture for tests that render with MuJoCo: skips, with the reason, only where no offscreen
GL backend can start."""

from __future__ import annotations

import pytest


@pytest.fixture(scope="session")
def gl() -> None:
    from adverbnav.sim.mujoco import load_mujoco

    mujoco = load_mujoco()
    model = mujoco.MjModel.from_xml_string(
        "<mujoco><worldbody><geom size='1'/></worldbody></mujoco>"
    )
    try:
        renderer = mujoco.Renderer(model, 8, 8)
    except Exception as exc:  # the GL backend reports its own error type
        pytest.skip(f"MuJoCo cannot start an offscreen GL context here ({exc}); install Mesa EGL")
    renderer.close()

"""MuJoCo tests skip only where no offscreen GL backend can start."""

from tests.gl import gl  # noqa: F401

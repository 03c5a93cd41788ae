"""The course VM's desktop, installed by the set-up: course programs import tkinter and PIL.ImageTk for a
GUI (Debian's python3-tk, python3-pil.imagetk) and, by an editor's stray auto-import, defer (PyPI 1.0.4)."""

from importlib.metadata import version

import pytest

pytestmark = pytest.mark.setup


def test_a_course_programs_gui_imports():
    import tkinter  # noqa: F401

    from PIL import ImageTk  # noqa: F401


def test_defer_is_the_course_vms():
    from defer import return_value  # noqa: F401
    assert version("defer") == "1.0.4"

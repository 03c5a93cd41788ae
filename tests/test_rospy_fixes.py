"""ur10_catch.ros works around Debian 11's rospy (1.15.9), which calls Thread.isAlive (gone in Python 3.9) as
it shuts down; the fault checks (tests/ros_fault_checks.py) see the nodes end without a traceback there."""

import threading


def test_threads_have_is_alive_s_old_name_once_ur10_catch_ros_is_imported():
    import ur10_catch.ros  # noqa: F401
    thread = threading.Thread(target=lambda: None)
    assert thread.isAlive() is False and threading.Thread.isAlive is not None
    thread.start()
    thread.join()
    assert thread.isAlive() is thread.is_alive() is False

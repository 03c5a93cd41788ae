"""Grading a class of course programs (``python -m ur10_catch.grade``, docs/grading.md).

Above ``ros/``: it starts whole ROS graphs (each submission's master, the simulation and the program) in a
sandbox each (``sandbox``), on one dilated clock (``clock``), follows them from inside (``supervisor``)
through the simulation's ledger (``game.ledger``), and writes records and reports (``record``, ``report``).
It imports no rospy: everything ROS runs in the processes it starts.
"""

"""ThrottledLog: the first line at once, then at most one a period, each with the count left out before it."""

from ur10_catch.ros.throttle import ThrottledLog


class Clock:
    def __init__(self):
        self.now_s = 100.0

    def __call__(self) -> float:
        return self.now_s


def test_first_line_goes_out_at_once_and_lines_within_the_period_are_counted():
    lines, clock = [], Clock()
    log = ThrottledLog(lines.append, 1.0, clock)
    assert log("move 1 refused: unreachable")
    clock.now_s += 0.5
    assert not log("move 2 refused: unreachable")
    assert not log("move 3 refused: collides")
    assert lines == ["move 1 refused: unreachable"] and log.left_out == 2


def test_next_line_after_the_period_says_how_many_were_left_out():
    lines, clock = [], Clock()
    log = ThrottledLog(lines.append, 1.0, clock)
    for _ in range(4):
        log("move refused")
        clock.now_s += 0.1
    clock.now_s = 101.0
    assert log("move 5 refused: collides")
    assert lines[-1] == "move 5 refused: collides (3 more since the last logged)" and log.left_out == 0
    clock.now_s = 102.5   # a quiet period: the next line goes out alone
    log("move 6 refused")
    assert lines[-1] == "move 6 refused"


def test_a_burst_of_a_thousand_lines_in_a_second_logs_one():
    lines, clock = [], Clock()
    log = ThrottledLog(lines.append, 1.0, clock)
    for i in range(1000):
        log(f"move {i} refused")
        clock.now_s += 0.00099
    assert lines == ["move 0 refused"] and log.left_out == 999

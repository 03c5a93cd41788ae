"""The benchmark: catch strategies in-process over a seeded suite of throws, with a table, plots and a report.

``python -m ur10_catch.bench`` (``make bench``) draws the suite once (default 200 throws, seed 2026: the
throws a simulation seeded 2026 hands out, in order), then runs every strategy (``--strategies``; default
all registered) on every throw, each from the start joints in a fresh World, in worker processes
(``--workers``; default every core), and prints one row per strategy: catch rate, moves per throw
(median, p95, max), simulated time per throw (median), wall time per move and per throw, refused moves.
``--distance-noise`` / ``--angle-noise`` make the readings noisy (seeded per throw), ``--sweep`` runs a
grid of cells (profile, noise, move budget; module sweep) with a table per cell and a summary matrix;
``--json FILE`` keeps every record; ``--report DIR`` writes DIR/benchmarks.md with the plots in DIR/img/;
``--record FILE.gif`` renders one throw; ``--ros`` runs the first ``--ros-throws`` throws through the real
nodes and reports what ROS costs per move.

The JSON file (``ur10_catch.bench.results``, schema ``ur10_catch.bench/1``): top level ``schema``,
``command``, ``created``, ``suite`` {throws, seed, max_moves, gravity_mps2, profile, distance_noise_m,
angle_noise_deg}, ``workers``, ``wall_time_s``, ``strategies``, ``summary`` (the table's figures per strategy),
``records``, ``other_suites``, ``sweep`` (null, or {words, axes, cells}) and ``ros`` (null, or
{throws, records, comparison}). A record: ``index`` (in the suite), ``strategy``, ``caught``, ``moves``
(refused ones included), ``refused``, ``sim_time_s``, ``wall_time_s``, ``distance_error_m`` and
``angular_error_deg`` after the last move, ``throw`` [x0, y0, z0 m, vx, vy, vz m/s] (base, revealed
after the fact) and ``trace`` (after each move: distance m, angle deg, tool0 x, y, z m).

Modules: options (settings), suite (seeded throws), worker (runs), sweep (grids of settings), table,
results (JSON), plots, recording (GIF), report (docs/benchmarks.md), ros_bench (--ros, and the process
plumbing the tools share; rospy only in the child process ``ur10_catch.ros.bench_client``), cli. The
measuring instruments (the simulation's speed, latency tails, floors, scaling, the model's target cells) are a
checkout's tools/, not part of the package.
"""

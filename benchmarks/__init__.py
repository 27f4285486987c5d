# drake_manip's benchmarks: our controllers against Drake's C++ controllers, the open-loop floor, bdsim.
"""Speed benchmarks of drake_manip, measured as ratios within one run.

``python -m benchmarks.run`` (``make bench``) runs every section and writes
``benchmarks/RESULTS.md`` and ``benchmarks/results.json``:

- :mod:`benchmarks.tasks`: the tracking task (plant, gains, desired trajectory)
  and the closed loops of each controller variant, built alike for every variant.
- :mod:`benchmarks.timing`: interleaved repetitions, medians, spreads and paired ratios.
- :mod:`benchmarks.levers`: computed-torque implementations that differ by one
  speed lever each (issue 6, "How to get there").
- :mod:`benchmarks.bdsim_task`: the same task in bdsim with roboticstoolbox-python's
  dynamics blocks, and the physics cross-check against Drake.
- :mod:`benchmarks.accuracy`: the reference solution and the tolerance search at
  equal accuracy.
- :mod:`benchmarks.scaling`: controller cost per step against the number of joints.
- :mod:`benchmarks.report`: the Markdown report.
"""

__all__: list[str] = []

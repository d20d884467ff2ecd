"""The benchmarks: speed goals are measured here, by hand, not asserted by timed tests.

Run from the repository's root, in the virtual environment with the test extra:

    python -m tests.benchmarks.simulation   # the core: first run, one run, a batch; python-control
    python -m tests.benchmarks.service      # health latency while a 1,000-run batch executes
    python -m tests.benchmarks.page         # the page in Chromium: Run-to-motion, update rates
    python -m tests.benchmarks.tabs --tabs 1,25,50 [--idle N]   # a class of browserless tabs
    python -m tests.benchmarks.maps         # 100 × 100 map, Monte Carlo, cancel, LocalCluster
    python -m tests.benchmarks.tuner        # the tuner: 3,000 runs from the hand-tuned gains
    python -m tests.benchmarks.rig_table    # ip02: the finite-time law against LQR, the floor
    python -m tests.benchmarks.job_results  # health while four clients read a 129 MB result
    python -m tests.benchmarks.swing_up     # the IP02 swing-up presets, a 30 × 30 swing-up map

Each module's docstring says what it measures and against what goal; ``--help`` lists its
options (``arguments`` builds that command line for each). Their names do not start with
``test_``, so pytest does not collect them; what they share with the tests lives in
:mod:`tests.support`. The numbers depend on what else the machine runs: on a shared
machine they are noisy.
"""

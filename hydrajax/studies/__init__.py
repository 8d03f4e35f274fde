"""Studies built on the closed loop and the tuner: depth sweeps, the paper's comparison,
the speed benchmark.  The top floor of the library below the CLI: they import physics,
control, the closed loop, metrics, gains files and the tuner's public functions, and
nothing imports them except :mod:`hydrajax.cli`, the experiments and the tests.
"""

"""Frequency-domain analysis of the sampled closed loop (docs/margins.md).

* :mod:`hydrajax.analysis.loop`: the loop linearised at an operating point with
  ``jax.jacfwd`` (plant period map plus controller step), as named (A, B, C, D, Ts)
  blocks;
* :mod:`hydrajax.analysis.margins`: gain, phase, delay and disk margins at each loop
  break, peaks of |S| and |T|, closed-loop bandwidth (python-control);
* :mod:`hydrajax.analysis.plots`: Bode and Nyquist plots of the loop transfers.

python-control is the optional extra ``hydrajax[analysis]``; only ``margins`` and
``plots`` import it, so the linearisation itself runs without it.
"""

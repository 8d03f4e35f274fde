"""hydrajax: differentiable simulation and gradient tuning of a deep-sea hydraulic force joint.

Layers (imports only point downward):
fluid -> line -> valve / cylinder -> plant -> integrate -> simulate -> cli.
"""

__version__ = "0.1.0"

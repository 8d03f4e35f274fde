# `hydrajax verify --uncertainty` file: the default rig (model.md §15) but with the sensor noise
# and the displacement A/D step drawn from zero up to the default levels instead of fixed at them
# (rigs with better sensors than the tuning assumed: gains must not rely on the noise level).
uncertainty:
  noise_p_pa: [0.0, 10000.0]
  noise_x_p_m: [0.0, 5.0e-7]
  quant_x_p_m: [0.0, 1.0e-6]

"""Controller side of the rig: sensors, pipeline estimator, ESO and the three control laws."""

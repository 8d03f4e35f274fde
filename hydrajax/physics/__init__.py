"""Physics of the rig: oil properties, transmission lines, valve, cylinder, composed plant."""

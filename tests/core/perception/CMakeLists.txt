# Perception and sensor-data loader tests (label core).

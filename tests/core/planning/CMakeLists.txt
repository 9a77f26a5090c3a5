# Path function, planning, control and explorer tests (label core).

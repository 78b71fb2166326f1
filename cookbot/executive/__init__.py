"""The executive: a small state machine runtime, its clocks, the run journal and the safe stop."""

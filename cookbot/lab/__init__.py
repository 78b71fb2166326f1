"""The lab: work done with the simulator rather than by a run -- recording the paper's scenarios as
datasets and training the sim's encoder. It may use the sim and perception; nothing below imports it."""

"""medgest services: one sub-package per process (asr, gsd, mimic, sgen, motion)."""

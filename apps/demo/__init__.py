"""The sample consultation run on one machine: ``medgest demo``."""

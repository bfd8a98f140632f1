"""gsd: gesture sentence detection. Labels each utterance CONSENT, INSTRUCTION or NEITHER."""

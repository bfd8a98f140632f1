"""sgen: co-speech gestures for every sentence that is not consent or instruction (issue 6)."""

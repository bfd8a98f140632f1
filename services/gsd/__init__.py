"""gsd: gesture sentence detection. Labels each utterance CONSENT, INSTRUCTION or NEITHER."""

#: the backends by name -> "module:factory" (each factory takes Settings, returns a Backend);
#: the one list the settings, the CLI and services.gsd.factory.make_backend read
BACKENDS = {
    "embedded": "services.gsd.embedded:from_settings",
    "ollama": "services.gsd.llm:from_settings",
    "cascade": "services.gsd.cascade:from_settings",
}

"""The layer above the services: the ``medgest`` command, the bus tools, the demo and the
dataset pipeline. Apps import services and common/; nothing below imports an app."""

"""medgest shared layer: joints, messages, codec, keys, bus, settings, files."""

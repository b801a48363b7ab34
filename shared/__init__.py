"""Word2Wave shared definitions: the mission language (and, later, messages and the bus)."""

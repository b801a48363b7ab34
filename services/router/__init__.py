"""The Zenoh router: a Python session in router mode (no zenohd is installable here)."""

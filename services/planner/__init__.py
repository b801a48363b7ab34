"""Planner service: commands to waypoints, pre-upload checks, exports."""

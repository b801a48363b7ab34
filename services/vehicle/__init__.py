"""The vehicle service: one MAVLink link, its telemetry, mission progress and control."""

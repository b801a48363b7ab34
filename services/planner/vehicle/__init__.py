"""Talking to the vehicle: one interface, a MAVLink (ArduSub) implementation."""

from .base import UploadProgress, UploadResult, Vehicle, VehicleError, VehicleStatus
from .verify import compare_items

__all__ = ["UploadProgress", "UploadResult", "Vehicle", "VehicleError", "VehicleStatus", "compare_items"]

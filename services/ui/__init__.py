"""Operator UI service: the HTTP/WebSocket API bridging browsers and the bus."""

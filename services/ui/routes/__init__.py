"""The UI's HTTP and WebSocket routes, one router per resource; `services.ui.app` includes them."""

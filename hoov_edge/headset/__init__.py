"""Headset side: the WebSocket protocol (``protocol``), the runtime's server and an example client."""

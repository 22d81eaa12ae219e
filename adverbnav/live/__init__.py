"""Live views of a drive: Foxglove's websocket server on 127.0.0.1."""

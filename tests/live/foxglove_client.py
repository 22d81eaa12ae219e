"""A minimal Foxglove websocket client (protocol ``foxglove.sdk.v1``) for the tests."""

from __future__ import annotations

import json
import struct
import time
from typing import Any

SUBPROTOCOL = "foxglove.sdk.v1"


class FoxgloveClient:
    """Connects to ws://127.0.0.1:PORT, subscribes to topics, collects message payloads."""

    def __init__(self, port: int, timeout_s: float = 20.0) -> None:
        from websockets.sync.client import connect

        deadline = time.monotonic() + timeout_s
        while True:
            try:
                self.ws = connect(f"ws://127.0.0.1:{port}", subprotocols=[SUBPROTOCOL],
                                  open_timeout=2)  # fmt: skip
                break
            except OSError:
                if time.monotonic() > deadline:
                    raise
                time.sleep(0.2)
        self.channels: dict[str, dict[str, Any]] = {}
        self._subscriptions: dict[int, str] = {}
        self.received: dict[str, list[bytes]] = {}

    def subscribe(self, topics: list[str], timeout_s: float = 60.0) -> None:
        """Wait until every topic is advertised, then subscribe to them."""
        deadline = time.monotonic() + timeout_s
        while not all(t in self.channels for t in topics):
            self._receive_one(max(0.1, deadline - time.monotonic()))
            if time.monotonic() > deadline:
                raise TimeoutError(f"not advertised: {set(topics) - set(self.channels)}")
        subs = []
        for index, topic in enumerate(topics, start=1):
            self._subscriptions[index] = topic
            subs.append({"id": index, "channelId": self.channels[topic]["id"]})
        self.ws.send(json.dumps({"op": "subscribe", "subscriptions": subs}))

    def collect(self, counts: dict[str, int], timeout_s: float = 60.0) -> None:
        """Receive until each topic has at least its count of messages."""
        deadline = time.monotonic() + timeout_s
        while any(len(self.received.get(t, [])) < n for t, n in counts.items()):
            if time.monotonic() > deadline:
                raise TimeoutError(
                    f"received only { ({t: len(v) for t, v in self.received.items()}) }"
                )
            self._receive_one(max(0.1, deadline - time.monotonic()))

    def _receive_one(self, timeout: float) -> None:
        try:
            frame = self.ws.recv(timeout=timeout)
        except TimeoutError:
            return
        if isinstance(frame, str):
            msg = json.loads(frame)
            if msg.get("op") == "advertise":
                for channel in msg["channels"]:
                    self.channels[channel["topic"]] = channel
            return
        if frame[0] == 0x01:
            sub_id, _log_time = struct.unpack_from("<IQ", frame, 1)
            topic = self._subscriptions.get(sub_id)
            if topic is not None:
                self.received.setdefault(topic, []).append(bytes(frame[13:]))

    def close(self) -> None:
        self.ws.close()


def jpeg_in(payload: bytes) -> bytes:
    """The JPEG inside a serialised CompressedImage (from its start to its end marker)."""
    start = payload.index(b"\xff\xd8\xff")
    end = payload.rindex(b"\xff\xd9") + 2
    return payload[start:end]

"""A run shown where ROS users look (rqt, Foxglove, ``ros2 topic echo``), as smach_ros's introspection
server and py_trees_ros's snapshots show theirs.

Every journal event goes out as it happens:

- ``/cookbot/events`` (``std_msgs/String``): the event as the journal's JSON line;
- ``/cookbot/running`` (``std_msgs/String``, latched): a JSON list of the steps running now, outermost
  first (parallel branches side by side);
- ``/cookbot/recognizers/NAME/value``, ``.../average``, ``.../eta`` (``std_msgs/Float64``): each
  reading of a ``wait_until``'s recognizer (eta NaN while there is no estimate), to plot;
- ``/cookbot/outcome`` (``std_msgs/String``, latched): ``succeeded``, ``failed: REASON``, ... at the end.
"""

from __future__ import annotations

import json
import math


class Introspection:
    """Publishes a run's journal events on the node's topics; a journal listener (`observe`)."""

    def __init__(self, node):
        from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
        from std_msgs.msg import Float64, String

        latched = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL,
                             reliability=ReliabilityPolicy.RELIABLE)
        self.node, self._String, self._Float64 = node, String, Float64
        self._events = node.create_publisher(String, "/cookbot/events", 100)
        self._running_topic = node.create_publisher(String, "/cookbot/running", latched)
        self._outcome = node.create_publisher(String, "/cookbot/outcome", latched)
        self._readings: dict[str, tuple] = {}
        self._running: list[str] = []

    def observe(self, record: dict) -> None:
        """`cookbot.hal.RunObserver`: one journal event."""
        self._events.publish(self._String(data=json.dumps(record, default=str)))
        event = record["event"]
        if event == "step_started":
            self._running.append(record["step"])
        elif event in ("step_finished", "step_cancelled") and record["step"] in self._running:
            self._running.remove(record["step"])
        elif event == "reading":
            self._publish_reading(record)
        elif event == "run_finished":
            self._running.clear()
            reason = record.get("reason")
            self._outcome.publish(self._String(data=record["outcome"] + (f": {reason}" if reason else "")))
        if event in ("step_started", "step_finished", "step_cancelled", "run_finished"):
            self._running_topic.publish(self._String(data=json.dumps(self._running)))

    def _publish_reading(self, record: dict) -> None:
        name = record["recognizer"]
        if name not in self._readings:
            self._readings[name] = tuple(self.node.create_publisher(self._Float64, f"/cookbot/recognizers/{name}/{f}",
                                                                    10) for f in ("value", "average", "eta"))
        eta = record["eta"]
        for publisher, value in zip(self._readings[name], (record["value"], record["average"],
                                                           math.nan if eta is None else eta)):
            publisher.publish(self._Float64(data=float(value)))

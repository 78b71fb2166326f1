"""A ``confirm`` step's question put to the robot's operator over ROS 2 (`cookbot.hal.Operator`).

The question goes out on ``/cookbot/operator/question`` (``std_msgs/String``, latched; empty once it
is answered or withdrawn); the operator answers through the ``/cookbot/operator/answer`` service
(``std_srvs/SetBool``: true when it is done, false to decline), e.g.
``ros2 service call /cookbot/operator/answer std_srvs/srv/SetBool "{data: true}"``.
"""

from __future__ import annotations

import sys
import threading


class RosRequest:
    """One question, answered from the service's thread; polled by the run."""

    def __init__(self, operator: RosOperator, message: str):
        self.operator, self.message = operator, message
        self._answer: bool | None = None

    @property
    def answer(self) -> bool | None:
        return self._answer

    def withdraw(self) -> None:
        self.operator._close(self)


class RosOperator:
    """The person beside the robot, asked on a topic and answering through a service."""

    name = "ros2"

    def __init__(self, node):
        from rclpy.qos import DurabilityPolicy, QoSProfile
        from std_msgs.msg import String
        from std_srvs.srv import SetBool

        self._String, self._lock, self._pending = String, threading.Lock(), None
        self._question = node.create_publisher(String, "/cookbot/operator/question",
                                               QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL))
        node.create_service(SetBool, "/cookbot/operator/answer", self._answered)

    def ask(self, message: str) -> RosRequest:
        request = RosRequest(self, message)
        with self._lock:
            self._pending = request
        self._question.publish(self._String(data=message))
        try:  # whoever watches the run's terminal learns where the answer goes (Enter does nothing here)
            print(f"cookbot: {message}\ncookbot: answer through the /cookbot/operator/answer service "
                  f"(std_srvs/SetBool: true when it is done, false to decline)", file=sys.stderr, flush=True)
        except OSError:  # a closed stderr: the question can still be answered
            pass
        return request

    def _answered(self, call, response):
        with self._lock:
            request, self._pending = self._pending, None
            if request is not None:
                request._answer = bool(call.data)
        response.success = request is not None
        response.message = f"answered '{request.message}'" if request else "no question is waiting"
        if request is not None:
            self._question.publish(self._String(data=""))
        return response

    def _close(self, request: RosRequest) -> None:
        with self._lock:
            if self._pending is not request:
                return
            self._pending = None
        self._question.publish(self._String(data=""))

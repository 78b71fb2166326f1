"""ROS nodes spun by a `MultiThreadedExecutor` in a background thread, and stopped for good.

Stopping joins the spinning thread. Jazzy's ``Executor.shutdown`` returns
without waiting for it, and a thread still inside rclpy's C++ code when the
interpreter exits aborts the process ("terminate called without an active
exception", exit -6) after the run itself has ended well.
"""

from __future__ import annotations

import threading


class Spinner:
    """Spins the nodes (of one context) from construction until `stop`; the nodes stay the caller's to destroy."""

    def __init__(self, node, *more_nodes, threads: int | None = None):
        from rclpy.executors import MultiThreadedExecutor

        self._executor = MultiThreadedExecutor(num_threads=threads, context=node.context)
        for each in (node, *more_nodes):
            self._executor.add_node(each)
        self._thread = threading.Thread(target=self._executor.spin, daemon=True)
        self._thread.start()

    def stop(self, timeout: float = 2.0) -> None:
        """No callback runs after this returns (unless one is stuck for over ``timeout`` s)."""
        self._executor.shutdown(timeout_sec=timeout)
        self._thread.join(timeout)

#!/usr/bin/python3
"""Counts the messages on ROS topics until it is told to stop (SIGINT/SIGTERM), then writes
one line per topic, "TOPIC COUNT", to the file given by --output. The external subscriber of
benchmark/pipeline_benchmark.sh: it takes every message (rospy.AnyMsg, never deserialized, so
its own cost stays out of the way) and does nothing with it.

  count_messages.py --output FILE TOPIC [TOPIC ...]
"""
import argparse
import signal
import sys
import threading

import rospy


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--output", required=True)
    parser.add_argument("topics", nargs="+")
    args = parser.parse_args(rospy.myargv()[1:])

    counts = {topic: 0 for topic in args.topics}
    lock = threading.Lock()

    def counter(topic):
        def callback(_):
            with lock:
                counts[topic] += 1
        return callback

    rospy.init_node("count_messages", anonymous=True, disable_signals=True)
    subscribers = [rospy.Subscriber(t, rospy.AnyMsg, counter(t), queue_size=100, tcp_nodelay=True)
                   for t in args.topics]
    stop = threading.Event()
    signal.signal(signal.SIGINT, lambda *_: stop.set())
    signal.signal(signal.SIGTERM, lambda *_: stop.set())
    while not stop.wait(0.2):
        pass
    for s in subscribers:
        s.unregister()
    with lock, open(args.output, "w") as f:
        for topic in args.topics:
            f.write("%s %d\n" % (topic, counts[topic]))
    rospy.signal_shutdown("done")
    return 0


if __name__ == "__main__":
    sys.exit(main())

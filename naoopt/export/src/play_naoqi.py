#!/usr/bin/env python
"""Play a gait written by 'naoopt export naoqi' on a NAO robot (NAOqi Python SDK, Python 2.7 or 3).

    python play_naoqi.py GAIT.json --ip 192.168.1.12 [--port 9559]
    python play_naoqi.py GAIT.json --dry-run          # check the file; no robot, no SDK needed

The robot is woken up (stiff joints), moved to the gait's first posture over the file's lead-in
time, and the joint angles are played with ALMotion.angleInterpolation. The gait is open loop:
no balance feedback. Hold the robot (or use a harness) the first time; test on the ground
with the robot's fall manager on. This script is written beside the file by naoopt; it needs
nothing of naoopt, only the 'naoqi' module of Aldebaran's SDK where it plays.
"""

from __future__ import print_function

import argparse
import json
import sys


def check(data):
    """Raise ValueError unless the file holds angleInterpolation's arguments."""
    names, angles, times = data["names"], data["angleLists"], data["timeLists"]
    if not (len(names) == len(angles) == len(times)) or not names:
        raise ValueError("names, angleLists and timeLists differ in length")
    for name, a, t in zip(names, angles, times):
        if len(a) != len(t) or not t:
            raise ValueError("%s: %d angles for %d times" % (name, len(a), len(t)))
        if t[0] <= 0 or any(t1 <= t0 for t0, t1 in zip(t, t[1:])):
            raise ValueError("%s: times must be > 0 and strictly increasing" % name)
    return names, angles, times


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("file", help="the JSON file written by 'naoopt export naoqi'")
    p.add_argument("--ip", default=None, help="the robot's address")
    p.add_argument("--port", type=int, default=9559)
    p.add_argument("--dry-run", action="store_true", help="check the file and print what would be played")
    args = p.parse_args(argv)
    with open(args.file) as fh:
        data = json.load(fh)
    names, angles, times = check(data)
    # no time scaling: a gait played faster or slower is not the one whose limits were checked
    # (optimise it at the step time wanted instead)
    print(
        "%s: %d joints, %d keys, %.2f s (%d cycle(s) of %.3f s after a %.2f s lead-in)"
        % (
            args.file,
            len(names),
            len(times[0]),
            times[0][-1],
            data["cycles"],
            data["cycle_time"],
            data["lead_in"],
        )
    )
    if args.dry_run:
        return 0
    if not args.ip:
        p.error("--ip is needed to play on a robot (or --dry-run)")
    try:
        from naoqi import ALProxy
    except ImportError:
        print("the NAOqi Python SDK ('naoqi' module) is not installed here: install Aldebaran's SDK", file=sys.stderr)
        return 1
    motion = ALProxy("ALMotion", args.ip, args.port)
    motion.wakeUp()
    motion.angleInterpolation(names, angles, times, bool(data.get("isAbsolute", True)))
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""The match log survives kill -9: the server appends each finished round as one fsynced JSON
line. Killed at random moments mid-round, then restarted on the same log, every round the server
announced as ended is in the file, whole, and no line is half written."""

import json
import os
import random
import re
import signal
import tempfile
import time

from howl_testlib import Process, check, bound_port, parse_args

args = parse_args()
rng = random.Random(7)

with tempfile.TemporaryDirectory() as tmp:
    log_path = os.path.join(tmp, "matches.jsonl")
    announced = 0
    for attempt in range(3):
        server = Process([os.path.join(args.bin_dir, "howl-server"), "--port", "0",
                          "--match-log", log_path], "server")
        port = bound_port(server)
        server.wait_for_line(r" start ", timeout=10)
        bots = Process([os.path.join(args.bin_dir, "howl-bot"), "--connect", f"127.0.0.1:{port}",
                        "--count", "4", "--duration", "30", "--quiet",
                        "--bot-skill", "1"], "bots")
        try:
            server.wait_for_line(r" round 1 ended", timeout=20)
            time.sleep(rng.uniform(0.5, 6.0))  # somewhere in a later round or intermission
            server.proc.send_signal(signal.SIGKILL)
            server.wait(timeout=5)
        finally:
            bots.kill()
            server.kill()
        ended = len(re.findall(r" round \d+ ended", server.stdout()))
        announced += ended
        with open(log_path, "rb") as f:
            data = f.read()
        check(data.endswith(b"\n"), f"kill {attempt + 1}: the log ends with a whole line")
        lines = data.decode().splitlines()
        for line in lines:
            record = json.loads(line)
            check(len(record["players"]) == 4 and "round" in record and "time" in record,
                  f"round {record['round']} is a complete record")
        check(len(lines) == announced,
              f"kill {attempt + 1}: all {announced} announced rounds are in the log ({len(lines)})")

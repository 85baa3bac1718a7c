"""A client announcing another protocol version is refused with that reason; a full server
refuses with 'server is full'; an honest bot still plays."""

import os

from howl_testlib import check, parse_args, run_bots, start_server

args = parse_args()
server = start_server(args.bin_dir, "--max-players", "2")
port = server.port
try:
    rc, report, bots = run_bots(args.bin_dir, port, 1, 1.5, "--protocol-version", "999",
                                "--name", "old")
    check(rc != 0, f"version-mismatch bot exits non-zero (got {rc})")
    check(report is not None and not report["bots"][0]["connected"], "it is not connected")
    check(report["bots"][0].get("failure") == "protocol version mismatch",
          f"its reason is the version mismatch ({report['bots'][0].get('failure')})")
    # The log names both versions, so an operator knows which side is out of date.
    server.wait_for_line(r"refuse .*protocol version mismatch.*client version 999, server version \d+",
                         timeout=3)

    rc, report, bots = run_bots(args.bin_dir, port, 3, 3, "--name", "crowd")
    failures = [b.get("failure") for b in report["bots"] if not b["connected"]]
    check(rc != 0, "a bot that could not join makes howl-bot exit non-zero")
    check(sum(b["connected"] for b in report["bots"]) == 2, "two of three joined a 2-player server")
    check(failures == ["server is full"], f"the third was told the server is full ({failures})")
    server.wait_for_line(r"refuse .*server is full", timeout=3)

    rc, report, bots = run_bots(args.bin_dir, port, 1, 2, "--name", "honest")
    check(rc == 0 and report["bots"][0]["connected"], "an honest bot joins and plays afterwards")
finally:
    server.kill()

"""A stand-in for the Agones SDK sidecar, the process Agones runs beside the game server in each
GameServer pod, which serves the SDK's local HTTP REST API on localhost:AGONES_SDK_HTTP_PORT.

It implements what howl-server uses, as the Agones REST reference documents it:
  POST /ready, POST /health, POST /shutdown (body {}), PUT /metadata/label ({"key","value"}),
  GET /gameserver, GET and PATCH /<api>/counters/<name> ({"count"|"countDiff"|"capacity"}, int64s
  as strings or numbers) for one API prefix (v1beta1 by default, or v1alpha1).
Each request is recorded with its monotonic and wall-clock time. The GameServer's state moves as
Agones moves it: Scheduled, Ready after /ready, Shutdown after /shutdown, and Unhealthy when
health pings stop: after initial_delay_s, every period_s it checks that a ping came in the last
period; failure_threshold failed checks in a row mark the GameServer Unhealthy (Agones' health
settings periodSeconds and failureThreshold, 5 and 3 by default). Label values are checked as
Kubernetes checks them, and counters must be declared, so a bad request is refused as a real
sidecar refuses it.

Used by tests/integration/test_agones.py as a module (AgonesSidecar); run it directly to poke a
howl-server by hand: python3 agones_sidecar.py --port 9358
"""

import argparse
import json
import re
import threading
import time
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer

LABEL_VALUE = re.compile(r"^(([A-Za-z0-9][-A-Za-z0-9_.]*)?[A-Za-z0-9])?$")
LABEL_KEY = re.compile(r"^[A-Za-z0-9]([-A-Za-z0-9_.]*[A-Za-z0-9])?$")


class AgonesSidecar:
    def __init__(self, port=0, api="v1beta1", counters=None, period_s=5.0, failure_threshold=3,
                 initial_delay_s=5.0, name="howl-test-gs"):
        self.port = port
        self.api = api
        self.name = name
        self.period_s = period_s
        self.failure_threshold = failure_threshold
        self.initial_delay_s = initial_delay_s
        self.counters = {k: dict(v) for k, v in (counters or {"players": {"count": 0,
                                                                          "capacity": 16}}).items()}
        self.labels = {}
        self.state = "Scheduled"
        self.unhealthy_at = None  # monotonic time the GameServer went Unhealthy
        self.records = []
        self.lock = threading.Lock()
        self._last_ping = None
        self._failures = 0
        self._stop = threading.Event()
        self._server = None
        self._threads = []

    # -- lifecycle --------------------------------------------------------------------------
    def start(self):
        sidecar = self

        class Handler(BaseHTTPRequestHandler):
            def log_message(self, *args):
                pass

            def _handle(self):
                sidecar._serve(self)

            do_GET = do_POST = do_PUT = do_PATCH = do_DELETE = _handle

        self._server = ThreadingHTTPServer(("127.0.0.1", self.port), Handler)
        self._server.daemon_threads = True
        self.port = self._server.server_address[1]
        self.started_at = time.monotonic()
        self._threads = [threading.Thread(target=self._server.serve_forever, daemon=True),
                         threading.Thread(target=self._health_checks, daemon=True)]
        for t in self._threads:
            t.start()
        return self

    def stop(self):
        self._stop.set()
        if self._server is not None:
            self._server.shutdown()
            self._server.server_close()

    # -- queries for the test ---------------------------------------------------------------
    def requests(self, path=None):
        with self.lock:
            return [r for r in self.records if path is None or r["path"] == path]

    def wait_for(self, path, timeout, count=1):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            found = self.requests(path)
            if len(found) >= count:
                return found
            time.sleep(0.02)
        raise AssertionError(f"sidecar: fewer than {count} {path} within {timeout}s; "
                             f"got {[r['method'] + ' ' + r['path'] for r in self.requests()]}")

    # -- the API ----------------------------------------------------------------------------
    def _serve(self, h):
        length = int(h.headers.get("Content-Length") or 0)
        raw = h.rfile.read(length) if length > 0 else b""
        body = None
        if raw:
            try:
                body = json.loads(raw)
            except ValueError:
                body = None
        path = h.path.split("?", 1)[0]
        with self.lock:
            record = {"t": time.monotonic(), "wall": time.time(), "method": h.command,
                      "path": path, "body": body, "raw": raw.decode("utf-8", "replace")}
            status, reply = self._route(h.command, path, body, raw)
            record["status"] = status
            self.records.append(record)
        data = json.dumps(reply).encode()
        h.send_response(status)
        h.send_header("Content-Type", "application/json")
        h.send_header("Content-Length", str(len(data)))
        h.end_headers()
        h.wfile.write(data)

    def _error(self, status, code, message):
        return status, {"code": code, "message": message}

    def _route(self, method, path, body, raw):
        if raw and body is None:
            return self._error(400, 3, "request body is not JSON")
        if method == "POST" and path == "/ready":
            if self.state not in ("Unhealthy", "Shutdown"):
                self.state = "Ready"
            return 200, {}
        if method == "POST" and path == "/health":
            self._last_ping = time.monotonic()
            return 200, {}
        if method == "POST" and path == "/shutdown":
            self.state = "Shutdown"
            return 200, {}
        if method == "PUT" and path == "/metadata/label":
            if not isinstance(body, dict):
                return self._error(400, 3, "label body must be an object")
            key, value = body.get("key"), body.get("value")
            if not isinstance(key, str) or not LABEL_KEY.match(key) or len(key) > 63 - len("sdk-"):
                return self._error(400, 3, f"invalid label key {key!r}")
            if not isinstance(value, str) or len(value) > 63 or not LABEL_VALUE.match(value):
                return self._error(400, 3, f"invalid label value {value!r}")
            self.labels["agones.dev/sdk-" + key] = value
            return 200, {}
        if method == "GET" and path == "/gameserver":
            return 200, self._gameserver()
        m = re.match(r"^/(v1alpha1|v1beta1)/counters/([^/]+)$", path)
        if m:
            if m.group(1) != self.api:
                return self._error(404, 5, f"Not Found: this sidecar serves /{self.api}")
            return self._counter(method, m.group(2), body)
        return self._error(404, 5, "Not Found")

    def _counter(self, method, name, body):
        counter = self.counters.get(name)
        if counter is None:
            return self._error(404, 5, f"counter not found: {name}")
        if method == "GET":
            return 200, self._counter_json(name)
        if method != "PATCH" or not isinstance(body, dict):
            return self._error(400, 3, "counter update must be a PATCH with an object body")

        def int64(v):
            if isinstance(v, bool):
                raise ValueError
            if isinstance(v, int):
                return v
            if isinstance(v, str) and re.fullmatch(r"-?\d+", v):
                return int(v)
            raise ValueError

        try:
            count, capacity = counter["count"], counter["capacity"]
            if "capacity" in body:
                capacity = int64(body["capacity"])
            if "count" in body:
                count = int64(body["count"])
            if "countDiff" in body:
                count += int64(body["countDiff"])
        except ValueError:
            return self._error(400, 3, "count, countDiff and capacity must be int64")
        if capacity < 0 or count < 0 or count > capacity:
            return self._error(400, 11, f"out of range: count {count}, capacity {capacity}")
        counter["count"], counter["capacity"] = count, capacity
        return 200, self._counter_json(name)

    def _counter_json(self, name):
        c = self.counters[name]
        return {"name": name, "count": str(c["count"]), "capacity": str(c["capacity"])}

    def _gameserver(self):
        return {
            "object_meta": {"name": self.name, "namespace": "default", "labels": dict(self.labels)},
            "status": {
                "state": self.state,
                "address": "127.0.0.1",
                "ports": [{"name": "default", "port": 7777}],
                "counters": {k: {"count": str(v["count"]), "capacity": str(v["capacity"])}
                             for k, v in self.counters.items()},
            },
        }

    # -- health -----------------------------------------------------------------------------
    def _health_checks(self):
        if self._stop.wait(self.initial_delay_s):
            return
        last_check = time.monotonic()
        while not self._stop.wait(self.period_s):
            now = time.monotonic()
            with self.lock:
                pinged = self._last_ping is not None and self._last_ping >= last_check
                self._failures = 0 if pinged else self._failures + 1
                if (self._failures >= self.failure_threshold and
                        self.state not in ("Unhealthy", "Shutdown")):
                    self.state = "Unhealthy"
                    self.unhealthy_at = now
            last_check = now


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--port", type=int, default=9358)
    parser.add_argument("--api", choices=("v1beta1", "v1alpha1"), default="v1beta1")
    args = parser.parse_args()
    sidecar = AgonesSidecar(port=args.port, api=args.api).start()
    print(f"agones sidecar on 127.0.0.1:{sidecar.port} ({args.api}); Ctrl-C stops", flush=True)
    seen = 0
    try:
        while True:
            time.sleep(0.2)
            records = sidecar.requests()
            for r in records[seen:]:
                print(f"{r['t']:.3f} {r['method']} {r['path']} {r['raw']} state={sidecar.state}",
                      flush=True)
            seen = len(records)
    except KeyboardInterrupt:
        sidecar.stop()


if __name__ == "__main__":
    main()

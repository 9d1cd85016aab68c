"""Load test of ``POST /api/run`` on loopback (not a test; bounded in count and time).

Starts ``skidpc serve`` on 127.0.0.1 and a free port in a subprocess, sends N requests
(default 1,000) of the bundled example (``skidpc/web/static/example.json``) from C
concurrent clients (default 20), each on its own keep-alive connection, and prints the
p50/p99 latency seen by the clients, the median server time of the app (its
``Server-Timing: app;dur=`` header), the CPU time of the server and of this client, the
error count and the resident memory of the server with its worker processes (after the
warm-up, the peak during the run and at its end: growth over the run would be a leak).
Stops after ``--max-seconds`` whatever happens.

With ``--heavy N`` (issue 24: a fair queue), N clients each send one heavy request at
once (``--heavy-kind check``: ``POST /api/check`` of 10,000 invalid segments, about 6 s
of validation each; ``run``: ``POST /api/run`` of 10,000 segments) while one ordinary
client sends the bundled example to ``POST /api/run`` again and again, on one keep-alive
connection, until the heavy ones are answered; printed: the ordinary client's p50/p99
and slowest latency, and the heavy answers by status.

The default client (``--client raw``) writes one pre-encoded HTTP/1.1 request per call
on an asyncio stream and reads the response by its Content-Length: on a small machine the
load generator shares the CPUs with the server, and ``--client httpx`` spends several
times more CPU per request than the server it measures.

    python benchmarks/load_test.py [--requests 1000] [--clients 20] [--max-seconds 120]
                                   [--client raw|httpx] [--heavy 20 [--heavy-kind check|run]]
"""

from __future__ import annotations

import argparse
import asyncio
import contextlib
import json
import os
import socket
import statistics
import subprocess
import sys
import threading
import time
from collections.abc import Iterator
from importlib import resources
from pathlib import Path

import httpx

EXAMPLE = resources.files("skidpc.web") / "static" / "example.json"
PATH = "/api/run"


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def wait_until_up(url: str, deadline: float) -> None:
    while time.monotonic() < deadline:
        try:
            if httpx.get(url + "/api/schema", timeout=1).status_code == 200:
                return
        except httpx.HTTPError:
            time.sleep(0.1)
    raise SystemExit("server did not start")


def server_ms(headers: dict[str, str]) -> float | None:
    """The ``app;dur=`` of a ``Server-Timing`` header [ms], if any."""
    for metric in headers.get("server-timing", "").split(","):
        name, _, params = metric.strip().partition(";")
        if name == "app" and params.startswith("dur="):
            return float(params[4:])
    return None


class Tally:
    def __init__(self) -> None:
        self.latencies: list[float] = []
        self.server: list[float] = []
        self.failures = 0

    def add(self, seconds: float, ok: bool, headers: dict[str, str]) -> None:
        self.latencies.append(seconds)
        self.failures += not ok
        ms = server_ms(headers)
        if ms is not None:
            self.server.append(ms)


async def raw_client(
    port: int, request: bytes, queue: Iterator[int], tally: Tally, deadline: float
) -> None:
    """One keep-alive connection sending ``request`` until the queue is empty."""
    reader, writer = await asyncio.open_connection("127.0.0.1", port)
    try:
        for _ in queue:
            if time.monotonic() > deadline:
                return
            t0 = time.perf_counter()
            ok, headers = False, {}
            try:
                writer.write(request)
                head = await reader.readuntil(b"\r\n\r\n")
                status, *lines = head.decode("latin-1").split("\r\n")
                for line in lines:
                    key, sep, value = line.partition(":")
                    if sep:
                        headers[key.strip().lower()] = value.strip()
                await reader.readexactly(int(headers.get("content-length", "0")))
                ok = status.split(" ")[1] == "200"
            except (OSError, asyncio.IncompleteReadError, ValueError, IndexError):
                tally.add(time.perf_counter() - t0, False, {})
                return
            tally.add(time.perf_counter() - t0, ok, headers)
    finally:
        writer.close()


async def httpx_client(
    http: httpx.AsyncClient, body: bytes, queue: Iterator[int], tally: Tally, deadline: float
) -> None:
    for _ in queue:
        if time.monotonic() > deadline:
            return
        t0 = time.perf_counter()
        try:
            r = await http.post(PATH, content=body, headers={"content-type": "application/json"})
            ok, headers = r.status_code == 200, dict(r.headers)
        except httpx.HTTPError:
            ok, headers = False, {}
        tally.add(time.perf_counter() - t0, ok, headers)


async def drive(
    port: int, body: bytes, total: int, clients: int, deadline: float, kind: str
) -> Tally:
    """``clients`` concurrent connections sending ``total`` requests in all."""
    tally = Tally()
    queue = iter(range(total))
    timeout = max(1.0, deadline - time.monotonic())
    if kind == "raw":
        request = (
            f"POST {PATH} HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\n"
            f"Content-Type: application/json\r\nContent-Length: {len(body)}\r\n\r\n"
        ).encode() + body
        await asyncio.wait_for(
            asyncio.gather(
                *(raw_client(port, request, queue, tally, deadline) for _ in range(clients))
            ),
            timeout=timeout,
        )
        return tally
    limits = httpx.Limits(max_connections=clients)
    url = f"http://127.0.0.1:{port}"
    async with httpx.AsyncClient(base_url=url, timeout=10, limits=limits) as http:
        await asyncio.wait_for(
            asyncio.gather(
                *(httpx_client(http, body, queue, tally, deadline) for _ in range(clients))
            ),
            timeout=timeout,
        )
    return tally


def http_request(path: str, port: int, body: bytes) -> bytes:
    """One pre-encoded HTTP/1.1 POST of a JSON body."""
    head = (
        f"POST {path} HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\n"
        f"Content-Type: application/json\r\nContent-Length: {len(body)}\r\n\r\n"
    )
    return head.encode() + body


async def exchange(
    reader: asyncio.StreamReader, writer: asyncio.StreamWriter, request: bytes
) -> tuple[int, dict[str, str]]:
    """Send ``request`` and read its response: (status, headers)."""
    writer.write(request)
    head = await reader.readuntil(b"\r\n\r\n")
    status, *lines = head.decode("latin-1").split("\r\n")
    headers = {}
    for line in lines:
        key, sep, value = line.partition(":")
        if sep:
            headers[key.strip().lower()] = value.strip()
    await reader.readexactly(int(headers.get("content-length", "0")))
    return int(status.split(" ")[1]), headers


def heavy_body(kind: str) -> tuple[str, bytes]:
    """(path, body) of one heavy request: 10,000 invalid segments to check, or 10,000
    segments to run."""
    raw = json.loads(EXAMPLE.read_text(encoding="utf-8"))
    segs = raw["segment"]
    if kind == "check":
        bad = [dict(segs[i % len(segs)], cone_index=-1, slope=900) for i in range(10_000)]
        return "/api/check", json.dumps({**raw, "segment": bad}).encode()
    long = [dict(segs[i % len(segs)]) for i in range(10_000)]
    return "/api/run", json.dumps({**raw, "segment": long}).encode()


async def mixed(
    port: int, body: bytes, heavy: int, kind: str, deadline: float
) -> tuple[Tally, dict[int, int]]:
    """``heavy`` heavy requests at once and one ordinary client until they are answered:
    the ordinary client's tally and the heavy answers counted by status (0: no answer)."""
    path, big = heavy_body(kind)
    statuses: dict[int, int] = {}
    tally = Tally()

    async def one_heavy() -> None:
        status = 0
        try:
            reader, writer = await asyncio.open_connection("127.0.0.1", port)
            try:
                status, _ = await exchange(reader, writer, http_request(path, port, big))
            finally:
                writer.close()
        except (OSError, asyncio.IncompleteReadError, ValueError, IndexError):
            pass
        statuses[status] = statuses.get(status, 0) + 1

    heavies = [asyncio.create_task(one_heavy()) for _ in range(heavy)]
    await asyncio.sleep(0.5)  # every heavy request sent and queued
    reader, writer = await asyncio.open_connection("127.0.0.1", port)
    request = http_request(PATH, port, body)
    try:
        while not all(h.done() for h in heavies) and time.monotonic() < deadline:
            t0 = time.perf_counter()
            try:
                status, headers = await exchange(reader, writer, request)
            except (OSError, asyncio.IncompleteReadError, ValueError, IndexError):
                tally.add(time.perf_counter() - t0, False, {})
                break
            tally.add(time.perf_counter() - t0, status == 200, headers)
            await asyncio.sleep(0.05)
    finally:
        writer.close()
    await asyncio.wait(heavies, timeout=max(1.0, deadline - time.monotonic()))
    return tally, statuses


def report_mixed(tally: Tally, statuses: dict[int, int], heavy: int, kind: str) -> None:
    lat = sorted(tally.latencies)
    q = (
        statistics.quantiles(lat, n=100, method="inclusive")
        if len(lat) >= 2
        else [float("nan")] * 99
    )
    what = (
        "POST /api/check of 10,000 invalid segments"
        if kind == "check"
        else ("POST /api/run of 10,000 segments")
    )
    print(f"{heavy} heavy requests at once ({what}) and one ordinary client (POST {PATH}):")
    print(
        f"  ordinary client: {len(lat)} requests, p50 {q[49] * 1000:.1f} ms, "
        f"p99 {q[98] * 1000:.1f} ms, slowest {lat[-1] * 1000 if lat else float('nan'):.1f} ms, "
        f"errors {tally.failures}"
    )
    answers = ", ".join(f"{n} x {s or 'no answer'}" for s, n in sorted(statuses.items()))
    print(f"  heavy answers: {answers}")


def cpu_seconds(pid: int) -> float:
    """User + system CPU time of a process and its running children, the analysis
    workers [s] (Linux ``/proc``; NaN elsewhere)."""
    try:
        total = 0
        for p in _proc_family(pid):
            fields = Path(f"/proc/{p}/stat").read_text().rsplit(")", 1)[1].split()
            total += int(fields[11]) + int(fields[12])
        return total / os.sysconf("SC_CLK_TCK")
    except (OSError, IndexError, ValueError):
        return float("nan")


def rss_bytes(pid: int) -> int:
    """Resident bytes of a process and its children, the analysis workers (psutil, else
    Linux ``/proc``; 0 when neither answers)."""
    try:
        import psutil
    except ImportError:
        return _proc_rss(pid)
    try:
        procs = [psutil.Process(pid)]
        procs += procs[0].children(recursive=True)
    except psutil.Error:
        return 0
    total = 0
    for p in procs:
        with contextlib.suppress(psutil.Error):
            total += p.memory_info().rss
    return total


def _proc_family(pid: int) -> list[int]:
    """The process and its running children, from Linux ``/proc`` (raises OSError elsewhere)."""
    pids = [pid]
    for task in Path(f"/proc/{pid}/task").iterdir():
        pids += [int(c) for c in (task / "children").read_text().split()]
    return pids


def _proc_rss(pid: int) -> int:
    try:
        total = 0
        for p in _proc_family(pid):
            for line in Path(f"/proc/{p}/status").read_text().splitlines():
                if line.startswith("VmRSS:"):
                    total += int(line.split()[1]) * 1024
        return total
    except (OSError, ValueError):
        return 0


class Memory:
    """The peak resident memory of a process tree, sampled every 50 ms in a thread."""

    def __init__(self, pid: int) -> None:
        self.pid, self.peak = pid, 0
        self.stop = threading.Event()
        self.thread = threading.Thread(target=self._sample, daemon=True)

    def _sample(self) -> None:
        while not self.stop.wait(0.05):
            self.peak = max(self.peak, rss_bytes(self.pid))

    def __enter__(self) -> Memory:
        self.thread.start()
        return self

    def __exit__(self, *_: object) -> None:
        self.stop.set()
        self.thread.join(5)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--requests", type=int, default=1000)
    parser.add_argument("--clients", type=int, default=20)
    parser.add_argument("--max-seconds", type=float, default=120.0)
    parser.add_argument("--client", choices=("raw", "httpx"), default="raw")
    parser.add_argument("--heavy", type=int, default=0, help="heavy requests at once")
    parser.add_argument("--heavy-kind", choices=("check", "run"), default="check")
    args = parser.parse_args()
    body = json.dumps(json.loads(EXAMPLE.read_text(encoding="utf-8"))).encode()
    port = free_port()
    server = subprocess.Popen(
        [sys.executable, "-m", "skidpc.cli", "serve", "--host", "127.0.0.1", "--port", str(port)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    deadline = time.monotonic() + args.max_seconds
    tally = Tally()
    rss_start = rss_end = 0
    memory = Memory(server.pid)
    try:
        wait_until_up(f"http://127.0.0.1:{port}", time.monotonic() + 30)
        # Warm-up, not counted: the first requests pay for imports and caches.
        asyncio.run(drive(port, body, 5 * args.clients, args.clients, deadline, args.client))
        if args.heavy:
            report_mixed(
                *asyncio.run(mixed(port, body, args.heavy, args.heavy_kind, deadline)),
                args.heavy,
                args.heavy_kind,
            )
            return
        server_cpu, client_cpu = cpu_seconds(server.pid), time.process_time()
        rss_start = rss_bytes(server.pid)
        t0 = time.perf_counter()
        with Memory(server.pid) as memory:
            tally = asyncio.run(
                drive(port, body, args.requests, args.clients, deadline, args.client)
            )
        wall = time.perf_counter() - t0
        rss_end = rss_bytes(server.pid)
        server_cpu = cpu_seconds(server.pid) - server_cpu
        client_cpu = time.process_time() - client_cpu
    finally:
        server.terminate()
        try:
            server.wait(30)
        except subprocess.TimeoutExpired:
            server.kill()
            server.wait(10)
    done = len(tally.latencies)
    q = (
        statistics.quantiles(tally.latencies, n=100, method="inclusive")
        if done >= 2
        else [float("nan")] * 99
    )
    app = statistics.median(tally.server) if tally.server else float("nan")
    per = 1000 / max(done, 1)
    print(
        f"POST {PATH}: {done} requests from {args.clients} clients ({args.client}) in "
        f"{wall:.1f} s ({done / wall:,.0f} req/s)"
    )
    print(
        f"  p50 {q[49] * 1000:.1f} ms, p99 {q[98] * 1000:.1f} ms, "
        f"errors {tally.failures + args.requests - done}"
    )
    print(
        f"  server time (Server-Timing app) median {app:.2f} ms; CPU per request: "
        f"server with its workers {server_cpu * per:.2f} ms, client {client_cpu * per:.2f} ms"
    )
    print(
        f"  resident memory of the server and its workers: {rss_start / 1e6:.0f} MB after "
        f"the warm-up, peak {memory.peak / 1e6:.0f} MB, {rss_end / 1e6:.0f} MB at the end"
    )


if __name__ == "__main__":
    main()

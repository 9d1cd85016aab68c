"""``skidpc serve`` as a process (issue 24, item 4): heavy validation off the event loop
and behind a fair queue, slow clients timed out, a clean end on SIGTERM.

Each server runs on 127.0.0.1 and a free port and is always stopped (fixtures with
``finally``); the bounds on time are generous (seconds, not milliseconds).
"""

from __future__ import annotations

import contextlib
import json
import os
import signal
import socket
import subprocess
import sys
import threading
import time
from collections.abc import Iterator
from importlib import resources
from typing import Any

import httpx
import pytest

EXAMPLE = json.loads((resources.files("skidpc.web") / "static" / "example.json").read_text())
HEAVY = 20


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def _wait_until_up(url: str, proc: subprocess.Popen[bytes]) -> None:
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and proc.poll() is None:
        try:
            if httpx.get(url + "/api/vehicles", timeout=1).status_code == 200:
                return
        except httpx.HTTPError:
            time.sleep(0.2)
    pytest.fail("skidpc serve did not start")


def _stop(proc: subprocess.Popen[bytes]) -> None:
    if proc.poll() is None:
        proc.terminate()
        try:
            proc.wait(20)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait(10)


def _serve(port: int) -> subprocess.Popen[bytes]:
    return subprocess.Popen(
        [sys.executable, "-m", "skidpc.cli", "serve", "--port", str(port)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        env={**os.environ, "PYTHONUNBUFFERED": "1"},
    )


@pytest.fixture
def server() -> Iterator[tuple[str, subprocess.Popen[bytes]]]:
    port = _free_port()
    proc = _serve(port)
    try:
        url = f"http://127.0.0.1:{port}"
        _wait_until_up(url, proc)
        yield url, proc
    finally:
        _stop(proc)


#: Heavy uncertainty checks sent at once beside the ordinary client.
HEAVY_CHECKS = 12


def heavy_check() -> bytes:
    """/api/check of 10,000 invalid segments: about 1 s of validation (6 s before the
    refusal's lines were made once each in a dict)."""
    segs = EXAMPLE["segment"]
    bad = [dict(segs[i % 3], cone_index=-1, slope=900) for i in range(10_000)]
    return json.dumps({**EXAMPLE, "segment": bad}).encode()


def test_an_ordinary_request_is_answered_while_20_heavy_ones_run(
    server: tuple[str, subprocess.Popen[bytes]],
) -> None:
    url, _ = server
    body = heavy_check()
    answered: list[int] = []

    def send() -> None:
        try:
            with httpx.Client(base_url=url, timeout=60) as http:
                r = http.post(
                    "/api/check", content=body, headers={"content-type": "application/json"}
                )
                answered.append(r.status_code)
        except httpx.HTTPError:
            answered.append(0)  # the server stopped at the test's end

    threads = [threading.Thread(target=send, daemon=True) for _ in range(HEAVY)]
    for t in threads:
        t.start()
    time.sleep(2.0)  # all 20 sent; 2 validate, 18 wait in the heavy lane
    with httpx.Client(base_url=url, timeout=30) as http:
        times = []
        for _ in range(5):
            t0 = time.perf_counter()
            run = http.post("/api/run", json=EXAMPLE)
            check = http.post("/api/check", json=EXAMPLE)
            vehicles = http.get("/api/vehicles")
            times.append(time.perf_counter() - t0)
            assert run.status_code == 200 and run.json()["ok"] is True
            assert check.status_code == 200 and check.json()["ok"] is True
            assert vehicles.status_code == 200
    assert len(answered) < HEAVY, "the heavy requests were done before the ordinary ones"
    # three ordinary requests in a row, each in well under a second on a quiet machine,
    # while the heavy ones take about 1 s each two at a time. Behind them in one queue the
    # first three would wait for the 18 waiting ones, 9 s at least; 4 s tells the two
    # apart and leaves room for the ordinary ones' share of 2 CPUs that both heavy ones
    # keep busy (2.05 s were measured once on a loaded machine)
    assert max(times) < 4.0, times


def test_the_uncertainty_check_of_a_heavy_trail_stalls_no_other_request(
    server: tuple[str, subprocess.Popen[bytes]],
) -> None:
    url, _ = server
    scenario = json.loads(heavy_check())
    body = json.dumps({"scenario": scenario, "draws": 10}).encode()
    answered: list[int] = []

    def send() -> None:
        with contextlib.suppress(httpx.HTTPError), httpx.Client(base_url=url, timeout=60) as http:
            r = http.post(
                "/api/uncertainty/check", content=body, headers={"content-type": "application/json"}
            )
            answered.append(r.status_code)

    threads = [threading.Thread(target=send, daemon=True) for _ in range(HEAVY_CHECKS)]
    for t in threads:
        t.start()
    time.sleep(0.5)  # two are validating (about 1 s each), the others wait
    with httpx.Client(base_url=url, timeout=30) as http:
        t0 = time.perf_counter()
        assert http.get("/api/vehicles").status_code == 200
        dist = {"operation.turn_weight": {"dist": "normal", "mean": 4000, "sd": 200}}
        small = http.post(
            "/api/uncertainty/check",
            json={"scenario": EXAMPLE, "distributions": dist, "draws": 10},
        )
        took = time.perf_counter() - t0
    assert small.status_code == 200 and small.json() == {"ok": True, "problems": []}
    assert len(answered) < HEAVY_CHECKS
    # behind the heavy ones in one queue: 12 of about 1 s, two at a time, 6 s at least;
    # 4 s leaves room for the CPU share of a loaded 2-CPU machine, as above
    assert took < 4.0, took


def test_sigterm_ends_the_server_and_its_workers_cleanly() -> None:
    psutil = pytest.importorskip("psutil")
    port = _free_port()
    proc = _serve(port)
    try:
        url = f"http://127.0.0.1:{port}"
        _wait_until_up(url, proc)
        workers = [p.pid for p in psutil.Process(proc.pid).children(recursive=True)]
        assert len(workers) >= 3  # the analysis workers (and the resource tracker)
        body = heavy_check()  # one analysis in flight when the signal comes

        def send() -> None:
            with contextlib.suppress(httpx.HTTPError):
                httpx.post(
                    url + "/api/check",
                    content=body,
                    headers={"content-type": "application/json"},
                    timeout=60,
                )

        threading.Thread(target=send, daemon=True).start()
        time.sleep(0.3)  # the check (about 1 s) in flight
        t0 = time.monotonic()
        proc.send_signal(signal.SIGTERM)
        _, err = proc.communicate(timeout=30)
        elapsed = time.monotonic() - t0
    finally:
        _stop(proc)
    stderr = err.decode("utf-8", "replace")
    assert elapsed < 15, f"the server took {elapsed:.1f} s to stop"
    assert "leaked semaphore" not in stderr, stderr
    assert "Traceback" not in stderr, stderr
    assert proc.returncode in (0, -signal.SIGTERM), proc.returncode
    deadline = time.monotonic() + 10
    alive = workers
    while alive and time.monotonic() < deadline:
        time.sleep(0.2)
        alive = [
            p
            for p in workers
            if psutil.pid_exists(p) and psutil.Process(p).status() != psutil.STATUS_ZOMBIE
        ]
    assert alive == [], f"workers still running after SIGTERM: {alive}"


# ---------------------------------------------------------------------------- slow clients
@pytest.fixture(scope="module")
def quick_server() -> Iterator[int]:
    """The app under uvicorn in a thread with the deadlines of ``skidpc serve`` cut to
    1 s (headers) and 1 s (body)."""
    import uvicorn

    from skidpc.web.app import create_app
    from skidpc.web.limits import Analyses
    from skidpc.web.server import HeaderDeadline, config

    class Quick(HeaderDeadline):
        header_seconds = 1.0

    port = _free_port()
    app = create_app(analyses=Analyses(workers=1, light_workers=0), body_seconds=1.0)
    server = uvicorn.Server(config(app, "127.0.0.1", port, http=Quick, timeout_keep_alive=1))
    thread = threading.Thread(target=server.run, daemon=True)
    thread.start()
    try:
        deadline = time.monotonic() + 60
        while not server.started:
            assert time.monotonic() < deadline and thread.is_alive(), "no server"
            time.sleep(0.05)
        yield port
    finally:
        server.should_exit = True
        thread.join(timeout=20)


def _read_all(sock: socket.socket, limit: float = 10.0) -> bytes:
    sock.settimeout(limit)
    out = b""
    try:
        while chunk := sock.recv(4096):
            out += chunk
    except TimeoutError:
        pass
    return out


def test_a_connection_that_sends_nothing_is_closed(quick_server: int) -> None:
    with socket.create_connection(("127.0.0.1", quick_server)) as sock:
        t0 = time.monotonic()
        data = _read_all(sock)
        assert time.monotonic() - t0 < 8
    assert data.startswith(b"HTTP/1.1 408")


def test_trickled_headers_time_out(quick_server: int) -> None:
    with socket.create_connection(("127.0.0.1", quick_server)) as sock:
        t0 = time.monotonic()
        sock.sendall(b"GET /api/vehicles HTTP/1.1\r\n")
        closed = False
        for _ in range(40):  # a header byte every 0.2 s: never done in 1 s
            try:
                sock.sendall(b"X")
            except OSError:
                closed = True
                break
            time.sleep(0.2)
            if time.monotonic() - t0 > 3:
                break
        data = _read_all(sock, 5)
    assert closed or data.startswith(b"HTTP/1.1 408"), data[:100]


def test_a_trickled_body_is_408(quick_server: int) -> None:
    head = (
        b"POST /api/run HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
        b"Content-Length: 1000\r\n\r\n{"
    )
    with socket.create_connection(("127.0.0.1", quick_server)) as sock:
        sock.sendall(head)
        data = _read_all(sock)
    assert data.startswith(b"HTTP/1.1 408"), data[:200]
    assert b"did not arrive within 1 s" in data


def test_headers_over_the_limit_are_431(quick_server: int) -> None:
    from skidpc.web.server import MAX_HEADER_BYTES

    with socket.create_connection(("127.0.0.1", quick_server)) as sock:
        sock.sendall(b"GET /api/vehicles HTTP/1.1\r\nHost: 127.0.0.1\r\n")
        try:
            for _ in range(MAX_HEADER_BYTES // 1000 + 2):
                sock.sendall(b"X-Pad: " + b"a" * 1000 + b"\r\n")
        except OSError:
            pass
        data = _read_all(sock, 5)
    assert data.startswith(b"HTTP/1.1 431"), data[:100]


def test_an_ordinary_keep_alive_client_is_answered(quick_server: int) -> None:
    with httpx.Client(base_url=f"http://127.0.0.1:{quick_server}", timeout=30) as http:
        for _ in range(3):
            assert http.get("/api/vehicles").status_code == 200
        r: Any = http.post("/api/run", json=EXAMPLE)
        assert r.status_code == 200


def test_a_port_in_use_or_a_foreign_address_is_one_line_before_anything_starts() -> None:
    """The socket is bound before the app, its workers and the "serving on" line: a port
    already listened on, or an address of another machine, is a refusal (exit 2) that
    says which option to change (uvicorn's own error came after "serving on")."""
    from typer.testing import CliRunner

    from skidpc.cli import app

    with socket.socket() as busy:
        busy.bind(("127.0.0.1", 0))
        busy.listen()
        port = busy.getsockname()[1]
        r = CliRunner().invoke(app, ["serve", "--port", str(port)])
    assert r.exit_code == 2
    assert f"--port {port}: the port is in use on 127.0.0.1" in r.output
    assert "serving on" not in r.output and "Traceback" not in r.output
    r = CliRunner().invoke(app, ["serve", "--host", "192.0.2.1", "--port", str(_free_port())])
    assert r.exit_code == 2  # 192.0.2.1: TEST-NET-1 (RFC 5737), no machine's address
    assert r.output.strip() == "--host 192.0.2.1: not an address of this machine"
